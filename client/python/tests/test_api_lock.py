"""scripts/api_lock.py, the check that keeps wheelwear.v1 compatible, catches each kind of
incompatible change made to a copy of the API's real descriptors, and lets compatible ones by."""

import os
import sys
import unittest

from google.protobuf import descriptor_pb2

from daemon import SOURCE_DIR

sys.path.insert(0, str(SOURCE_DIR / "scripts"))
import api_lock  # noqa: E402


def load():
    s = descriptor_pb2.FileDescriptorSet()
    with open(os.environ["WHEELWEAR_DESCRIPTOR_SET"], "rb") as f:
        s.ParseFromString(f.read())
    return s


def message(s, name):
    for file in s.file:
        for m in file.message_type:
            if m.name == name:
                return m
    raise KeyError(name)


def field(m, name):
    return next(f for f in m.field if f.name == name)


class ApiLockTest(unittest.TestCase):
    def setUp(self):
        self.released = api_lock.read_lock(SOURCE_DIR / "proto" / "wheelwear-v1.api.txt")

    def check(self, s):
        now, reserved = api_lock.entries(s)
        return api_lock.compare(now, reserved, self.released)

    def test_the_api_as_built_is_the_released_one(self):
        problems, added = self.check(load())
        self.assertEqual((problems, added), ([], []))
        self.assertIn("rpc wheelwear.v1.Wheelwear.WatchJob", self.released)

    def test_a_renamed_field_is_caught(self):
        s = load()
        field(message(s, "Job"), "job_id").name = "id"
        problems, _ = self.check(s)
        self.assertEqual(len(problems), 1)
        self.assertIn("changed: field wheelwear.v1.Job 1", problems[0])

    def test_a_renumbered_field_is_caught(self):
        s = load()
        field(message(s, "Progress"), "fraction").number = 30
        problems, added = self.check(s)
        self.assertEqual(len(problems), 1)
        self.assertIn("removed: field wheelwear.v1.Progress 3", problems[0])
        self.assertEqual(len(added), 1)

    def test_a_retyped_field_is_caught(self):
        s = load()
        field(message(s, "JobSpec"), "speed_m_per_s").type = descriptor_pb2.FieldDescriptorProto.TYPE_FLOAT
        problems, _ = self.check(s)
        self.assertIn("float speed_m_per_s", problems[0])

    def test_a_field_may_go_only_with_its_number_reserved(self):
        s = load()
        m = message(s, "Job")
        m.field.remove(field(m, "error"))
        problems, _ = self.check(s)
        self.assertEqual(len(problems), 1)
        self.assertIn("reserve its number", problems[0])
        m.reserved_range.add(start=8, end=9)
        self.assertEqual(self.check(s), ([], []))

    def test_a_stream_made_unary_is_caught(self):
        s = load()
        for file in s.file:
            for service in file.service:
                for method in service.method:
                    if method.name == "WatchJob":
                        method.server_streaming = False
        problems, _ = self.check(s)
        self.assertEqual(len(problems), 1)
        self.assertIn("WatchJob", problems[0])

    def test_an_addition_is_compatible_but_must_be_recorded(self):
        s = load()
        message(s, "Job").field.add(name="owner", number=99,
                                    type=descriptor_pb2.FieldDescriptorProto.TYPE_STRING,
                                    label=descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL)
        problems, added = self.check(s)
        self.assertEqual(problems, [])
        self.assertEqual(added, ["field wheelwear.v1.Job 99 = string owner"])


if __name__ == "__main__":
    unittest.main()
