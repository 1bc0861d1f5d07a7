"""The Python client against a real wheelweard on loopback: jobs, watching through a daemon
killed and restarted, results equal to the CLI's, histories, sweeps, profiles, bad input."""

import csv
import json
import math
import signal
import threading
import unittest

import numpy as np

import wheelwear
from daemon import QUICKSTART, DaemonTestCase, cli


def quickstart(**changes):
    case = json.loads(QUICKSTART.read_text())
    case.update(changes)
    return case


class ClientTest(DaemonTestCase):
    def setUp(self):
        super().setUp()
        self.d = self.daemon()
        self.client = wheelwear.Client(self.d.address)
        self.addCleanup(self.client.close)

    def test_a_submitted_case_runs_and_its_result_is_the_clis(self):
        job = self.client.submit(QUICKSTART, labels={"fleet": "ore"})
        self.assertRegex(job.id, r"^j-[0-9a-f]+$")
        events = list(job.watch())
        seqs = [e.seq for e in events]
        self.assertEqual(seqs, list(range(1, len(seqs) + 1)))  # from 1, no gap, no repeat
        kinds = {e.kind for e in events}
        self.assertTrue({"progress", "snapshot", "history", "state", "result"} <= kinds, kinds)
        self.assertEqual([e.state for e in events if e.kind == "state"][-1], "SUCCEEDED")
        self.assertEqual(job.refresh().state, "SUCCEEDED")
        self.assertEqual(job.labels["fleet"], "ore")
        # Snapshots come without points unless asked for.
        self.assertTrue(all(len(e.payload.y_m) == 0 for e in events if e.kind == "snapshot"))

        # The same job through the CLI: the same id, the same numbers to the bit.
        listed = json.loads(cli(self.d, "jobs", "--label", "fleet=ore", "--json").stdout)
        self.assertEqual([j["job_id"] for j in listed], [job.id])
        shown = cli(self.d, "result", job.id, "--json")
        self.assertEqual(shown.returncode, 0, shown.stderr)
        expected = json.loads(shown.stdout)
        result = job.result()
        for key in ("status", "reason", "simulated_time_s", "distance_m", "steps", "dynamics", "wheels"):
            self.assertEqual(result[key], expected[key], key)
        self.assertEqual(sorted(result["wheels"]), ["LF", "LR", "RF", "RR"])
        self.assertGreater(result["wheels"]["LF"]["volume_m3"], 0.0)
        # What it stored, as `show` says; deleting it removes it for both.
        shown = json.loads(cli(self.d, "show", job.id, "--json").stdout)
        self.assertGreater(job.stored_bytes, 10000)
        self.assertEqual(job.stored_bytes, shown["stored_bytes"])
        job.delete()
        self.assertEqual(cli(self.d, "show", job.id).returncode, 2)

    def test_wheelset_contact_is_the_clis(self):
        args = ["--shift-m", "0.008", "--yaw-rad", "0.004", "--vertical-load-n", "60000"]
        shown = cli(self.d, "wheelset-contact", *args, "--speed-m-per-s", "20", "--format", "json")
        self.assertEqual(shown.returncode, 0, shown.stderr)
        got = self.client.wheelset_contact(
            shift_m=0.008, yaw_rad=0.004, vertical_load_n=60000, speed_m_per_s=20
        )
        self.assertEqual(got, json.loads(shown.stdout))
        self.assertAlmostEqual(got["left"]["vertical_force_n"], 60000.0, delta=1e-3)
        with self.assertRaises(wheelwear.WheelwearError) as e:
            self.client.wheelset_contact(shift_m=0, vertical_load_n=-1, speed_m_per_s=20)
        self.assertIn("vertical_load_n", str(e.exception))
        with self.assertRaises(ValueError):
            self.client.wheelset_contact(shift_m=0, vertical_load_n=1, speed_m_per_s=20, sped=1)
        # The non-Hertzian model, alike through both.
        shown = cli(self.d, "wheelset-contact", *args, "--speed-m-per-s", "20", "--format", "json",
                    "--contact-model", "kik-piotrowski")
        self.assertEqual(shown.returncode, 0, shown.stderr)
        got = self.client.wheelset_contact(
            shift_m=0.008, yaw_rad=0.004, vertical_load_n=60000, speed_m_per_s=20,
            contact_model="kik-piotrowski",
        )
        self.assertEqual(got, json.loads(shown.stdout))
        self.assertEqual(got["left"]["patches"][0]["model"], "KIK_PIOTROWSKI")
        with self.assertRaises(ValueError) as e:
            self.client.wheelset_contact(
                shift_m=0, vertical_load_n=1, speed_m_per_s=20, contact_model="stripes"
            )
        self.assertIn("contact_model", str(e.exception))

    def test_a_watch_survives_the_daemon_killed_and_restarted(self):
        job = self.client.submit(quickstart(simulated_time_s=8))
        seen = []
        killed = False
        for e in job.watch(reconnect_timeout_s=60):
            seen.append(e.seq)
            if not killed and e.kind == "progress" and e.payload.fraction > 0.1:
                self.d.kill()  # kill -9 in the middle of the run and of the stream
                self.d.restart()
                killed = True
        self.assertTrue(killed)
        self.assertEqual(job.refresh().state, "SUCCEEDED")
        # No loss, no repeat: exactly the events stored, in order.
        stored = [e.seq for e in job.watch()]
        self.assertEqual(seen, stored)
        self.assertEqual(stored, list(range(1, len(stored) + 1)))

    def test_a_slow_daemon_is_waited_for_within_the_timeout(self):
        # Stopped here, loaded in practice: with min_reconnect_backoff_ms at 100 (gRPC 1.51's
        # limit on the wait for the server's SETTINGS frame) this call failed at once.
        client = wheelwear.Client(self.d.address, timeout_s=20)
        self.addCleanup(client.close)
        self.d.process.send_signal(signal.SIGSTOP)
        resume = threading.Timer(1.5, self.d.process.send_signal, args=(signal.SIGCONT,))
        resume.start()
        try:
            status = client.status()
        finally:
            resume.join()
        self.assertEqual(status["executor"], "local")

    def test_a_watch_goes_on_from_a_seq(self):
        job = self.client.submit(quickstart(simulated_time_s=1))
        first = []
        for e in job.watch():
            first.append(e.seq)
            if len(first) == 5:
                break  # the stream is cut here
        rest = [e.seq for e in job.watch(from_seq=first[-1])]
        self.assertEqual(first + rest, [e.seq for e in job.watch()])
        self.assertEqual(rest[0], 6)

    def test_histories_are_the_stored_ones(self):
        job = self.client.submit(QUICKSTART)
        self.assertEqual(job.wait(timeout_s=300), "SUCCEEDED")
        result = job.result()

        history = job.time_history()
        t = history["t_s"]
        self.assertIsInstance(t, np.ndarray)
        self.assertTrue(all(len(v) == len(t) for v in history.values()))
        self.assertTrue(np.allclose(np.diff(t), 0.01, atol=1e-9))  # the case's history interval
        self.assertIn("y_front_m", history)

        lf = job.wear_history("LF")
        self.assertEqual([s.sequence for s in lf], list(range(result["wheels"]["LF"]["profile_changes"] + 1)))
        by_cli = json.loads(cli(self.d, "history", job.id, "--wheel", "LF", "--format", "json").stdout)
        self.assertEqual(len(by_cli), len(lf))
        for ours, theirs in zip(lf, by_cli):
            np.testing.assert_array_equal(ours.y_m, theirs["y_m"])
            np.testing.assert_array_equal(ours.z_m, theirs["z_m"])

        out = job.fetch(self.dir / "fetched")
        self.assertEqual(json.loads((out / "result.json").read_text()), result)
        with open(out / "history.csv") as f:
            rows = list(csv.reader(f))
        self.assertEqual(rows[0], list(history))
        self.assertEqual(len(rows) - 1, len(t))
        self.assertEqual(float(rows[-1][0]), t[-1])
        n_profiles = sum(w["profile_changes"] + 1 for w in result["wheels"].values())
        self.assertEqual(len(list((out / "profiles").glob("*.csv"))), n_profiles)

        # Each law's depth along each wheel's profile; its largest is the result's.
        depth = job.wear_depth()
        self.assertEqual(sorted(depth), sorted(result["wheels"]))
        for wheel, columns in depth.items():
            self.assertEqual(sorted(columns), ["archard", "usfd", "work", "y_m"])
            self.assertTrue(all(len(v) == len(columns["y_m"]) for v in columns.values()))
            self.assertTrue(np.all(np.diff(columns["y_m"]) > 0))
            for law, stats in result["wheels"][wheel]["laws"].items():
                self.assertAlmostEqual(columns[law].max(), stats["max_depth_mm_per_10000km"], places=12)
        with open(out / "wear_depth.csv") as f:
            rows = list(csv.reader(f))
        self.assertEqual(rows[0], ["wheel", "y_m", "work_mm_per_10000km", "archard_mm_per_10000km",
                                   "usfd_mm_per_10000km"])
        self.assertEqual(len(rows) - 1, sum(len(c["y_m"]) for c in depth.values()))
        # A dynamics-only run has none.
        dynamics = self.client.submit(quickstart(simulated_time_s=0.2, dynamics_only=True))
        dynamics.wait(timeout_s=300)
        with self.assertRaises(wheelwear.WheelwearError) as refused:
            dynamics.wear_depth()
        self.assertEqual(refused.exception.code.name, "FAILED_PRECONDITION")

    def test_a_sweep_makes_one_job_per_value(self):
        sweep = self.client.sweep(
            base=quickstart(simulated_time_s=0.5, dynamics_only=True),
            parameters={"speed_m_per_s": [15.0, 20.0]},
            labels={"study": "speeds"},
        )
        rows = sweep.wait(timeout_s=300).results()
        self.assertEqual([r["values"]["speed_m_per_s"] for r in rows], ["15", "20"])
        self.assertEqual([r["state"] for r in rows], ["SUCCEEDED", "SUCCEEDED"])
        jobs = self.client.jobs(labels={"study": "speeds"})
        self.assertEqual(sorted(j.id for j in jobs), sorted(r["job_id"] for r in rows))
        self.assertEqual(sorted(j.id for j in sweep.jobs()), sorted(j.id for j in jobs))

    def test_an_uploaded_profile_can_be_named_by_a_case(self):
        done = self.client.submit(quickstart(simulated_time_s=0.2))
        done.wait(timeout_s=300)
        new = done.wear_history("LF")[0]
        self.client.upload_profile("my-wheel", "wheel", new.y_m, new.z_m)
        self.assertIn("my-wheel", [p["name"] for p in self.client.profiles()])
        job = self.client.submit(quickstart(simulated_time_s=0.2, wheel_profile={"name": "my-wheel"}))
        self.assertEqual(job.wait(timeout_s=300), "SUCCEEDED")
        # On one wheel only, with its own radius: that wheel's history starts from it.
        job = self.client.submit(quickstart(simulated_time_s=0.2,
                                            wheel_profiles={"rr": {"name": "my-wheel"}},
                                            wheel_radii_m={"rr": 0.4188}))
        self.assertEqual(job.wait(timeout_s=300), "SUCCEEDED")
        self.assertEqual(list(job.wear_history("RR")[0].y_m), list(new.y_m))
        # A profile file next to the case cannot travel: the field is named.
        self.file("rr.txt", "0 0\n")
        case = self.file("case.json", json.dumps(quickstart(wheel_profiles={"rr": {"name": "rr.txt"}})))
        with self.assertRaisesRegex(ValueError, r"wheel_profiles\.rr\.name: 'rr.txt' is a file next to"):
            self.client.submit(case)

    def test_a_route_case_reads_its_route_file_and_reports_segments(self):
        route = {"segments": [{"length_m": 20},
                              {"length_m": 40, "radius_m": 500, "direction": "CURVE_DIRECTION_LEFT",
                               "cant_m": 0.05, "transition_m": 20}]}
        self.file("line.json", json.dumps(route))
        self.file("rec.csv", "distance_m,lateral_mm\n" +
                  "".join(f"{0.5 * i},{2 * math.sin(0.1 * i)}\n" for i in range(200)))
        case = quickstart(route={"file": "line.json"}, dynamics_only=True,
                          track={"measured": {"file": "rec.csv"}})
        del case["simulated_time_s"]  # the route's time
        job = self.client.submit(self.file("case.json", json.dumps(case)))
        self.assertEqual(job.spec.route.name, "line.json")
        self.assertEqual(len(job.spec.route.segments), 2)
        self.assertEqual(job.wait(timeout_s=300), "SUCCEEDED")
        history = job.time_history()
        self.assertAlmostEqual(history["curvature_per_m"][-1], 1 / 500)
        self.assertAlmostEqual(history["distance_m"][-1], 60, delta=0.5)
        self.assertEqual(job.spec.track.measured.name, "rec.csv")  # its text went with the case
        self.assertGreater(max(abs(history["alignment_front_m"])), 1e-3)
        with self.assertRaisesRegex(ValueError, "route.file: a case given as a dict"):
            self.client.submit(case)
        # The daemon itself reads no client files: a raw spec naming one is refused.
        raw = wheelwear.client.load_case(quickstart())
        raw.route.file = "line.json"
        with self.assertRaises(Exception) as e:
            self.client._stub.SubmitJob(wheelwear.client.job_pb2.SubmitJobRequest(spec=raw))
        self.assertEqual(e.exception.code().name, "INVALID_ARGUMENT")
        self.assertIn("route.file: 'line.json' is a file the daemon cannot read", e.exception.details())
        bad = dict(route, segments=[{"length_m": 20, "radius_m": 10, "direction": "CURVE_DIRECTION_LEFT"}])
        with self.assertRaises(wheelwear.WheelwearError) as e:
            self.client.submit(quickstart(route=bad))
        self.assertIn("route.segments[0].radius_m", e.exception.message)
        # A life's operating case may name its own route file, read the same way.
        life = quickstart(wear={"physical": {"wear_index_m2_per_n": 1.74e-13}},
                          life={"operating_cases": [{"share": 1}, {"share": 2, "route": {"file": "line.json"}}]})
        spec = wheelwear.client.load_case(self.file("life.json", json.dumps(life)))
        self.assertEqual(len(spec.life.operating_cases[1].route.segments), 2)
        self.assertEqual(spec.life.operating_cases[1].route.name, "line.json")
        with self.assertRaisesRegex(ValueError, r"life\.operating_cases\[1\]\.route\.file: a case given"):
            wheelwear.client.load_case(life)

    def test_bad_input_raises_with_the_field_named(self):
        with self.assertRaises(wheelwear.WheelwearError) as e:
            self.client.submit(quickstart(speed_m_per_s=-1))
        self.assertEqual(e.exception.code.name, "INVALID_ARGUMENT")
        self.assertIn("speed_m_per_s", e.exception.message)
        with self.assertRaisesRegex(ValueError, "sped_m_per_s"):
            self.client.submit({"sped_m_per_s": 1})
        with self.assertRaises(wheelwear.WheelwearError) as e:
            self.client.job("j-000000000000").result()
        self.assertEqual(e.exception.code.name, "NOT_FOUND")
        job = self.client.submit(quickstart(simulated_time_s=0.1, dynamics_only=True))
        with self.assertRaisesRegex(ValueError, "wheel: must be LF, RF, LR or RR"):
            job.wear_history("front")
        with self.assertRaisesRegex(ValueError, "kind: must be wheel or rail"):
            self.client.upload_profile("x", "axle", [0.0, 1.0], [0.0, 0.0])
        # Nothing of that broke the daemon.
        self.assertEqual(job.wait(timeout_s=300), "SUCCEEDED")


if __name__ == "__main__":
    unittest.main()
