"""Client, Job and Sweep: a small typed face over the generated gRPC stubs (docs/api.md).

Every call that fails raises WheelwearError with the gRPC status code and the server's message;
bad input is INVALID_ARGUMENT with the field path named, as in the CLI.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import pathlib
import time
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Union

import grpc
import numpy as np
from google.protobuf import json_format

from wheelwear.errors import WheelwearError

try:
    from wheelwear.v1 import contact_pb2, job_pb2, profile_pb2, service_pb2, service_pb2_grpc
except ImportError as e:  # pragma: no cover - depends on the installation
    raise ImportError(
        "wheelwear: the generated modules wheelwear.v1.*_pb2 are missing: build the project "
        "(they land in <build>/client/python; put that folder on PYTHONPATH) or "
        "`pip install ./client/python`"
    ) from e

DEFAULT_ADDRESS = "127.0.0.1:50651"
WHEELS = ("LF", "RF", "LR", "RR")
TERMINAL_STATES = ("SUCCEEDED", "FAILED", "CANCELLED", "STOPPED")

# A daemon that stops ends its streams with UNAVAILABLE, or CANCELLED when the stop cuts the
# call short: both are drops a watch resumes from (the client never cancels a watch itself).
_DROPS = (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED)

CaseLike = Union[Mapping[str, Any], str, "os.PathLike[str]", job_pb2.JobSpec]


def _state_name(state: int) -> str:
    return job_pb2.JobState.Name(state).removeprefix("JOB_STATE_")


def _wheel_value(wheel: str) -> int:
    if wheel not in WHEELS:
        raise ValueError(f"wheel: must be LF, RF, LR or RR (got {wheel!r})")
    return job_pb2.Wheel.Value("WHEEL_" + wheel)


def _read_text(option: str, path: Union[str, "os.PathLike[str]"]) -> str:
    try:
        return pathlib.Path(path).read_text()
    except OSError as e:
        raise ValueError(f"{option}: cannot read {path}: {e.strerror}") from None


def _parse_json(message, data: Mapping[str, Any], what: str):
    try:
        json_format.ParseDict(data, message)
    except json_format.ParseError as e:
        raise ValueError(f"{what}: {e}") from None
    return message


def _load_json_file(path: pathlib.Path) -> Dict[str, Any]:
    text = _read_text("case", path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not JSON: {e}") from None


def _profile_refs(spec: job_pb2.JobSpec):
    """Every profile reference the spec sets, with its field path (api::SpecProfiles)."""
    refs = [("wheel_profile", spec.wheel_profile), ("rail_profile", spec.rail_profile)]
    for wheel in ("lf", "rf", "lr", "rr"):
        if spec.wheel_profiles.HasField(wheel):
            refs.append((f"wheel_profiles.{wheel}", getattr(spec.wheel_profiles, wheel)))
    if spec.HasField("right_rail_profile"):
        refs.append(("right_rail_profile", spec.right_rail_profile))
    return refs


def load_case(case: CaseLike) -> job_pb2.JobSpec:
    """A case (a dict in the JSON form of docs/cases.md, a path to a case file, or a JobSpec)
    as a JobSpec. Unknown fields are errors, as in the CLI."""
    if isinstance(case, job_pb2.JobSpec):
        spec = job_pb2.JobSpec()
        spec.CopyFrom(case)
        return spec
    case_dir = None
    if isinstance(case, (str, os.PathLike)):
        path = pathlib.Path(case)
        data: Mapping[str, Any] = _load_json_file(path)
        case_dir = path.parent
        what = str(path)
    else:
        data, what = case, "case"
    spec = _parse_json(job_pb2.JobSpec(), data, what)
    if spec.HasField("route") and spec.route.file:
        _inline_route_file(spec.route, "route", case_dir)
    for i, operating in enumerate(spec.life.operating_cases):
        if operating.HasField("route") and operating.route.file:
            _inline_route_file(operating.route, f"life.operating_cases[{i}].route", case_dir)
    measured = spec.track.measured
    if spec.track.HasField("measured") and measured.file:
        if case_dir is None:
            raise ValueError("track.measured.file: a case given as a dict or JobSpec names no "
                             f"folder to read {measured.file!r} from: give its csv")
        measured.csv = _read_text("track.measured.file", case_dir / measured.file)
        measured.name = measured.name or measured.file
        measured.ClearField("file")
    if case_dir is not None:
        for field, ref in _profile_refs(spec):
            if ref.WhichOneof("ref") == "name" and (case_dir / ref.name).is_file():
                # The CLI reads the file and sends its points; this client leaves parsing the
                # profile formats to the daemon's side of the API.
                raise ValueError(
                    f"{field}.name: {ref.name!r} is a file next to the case, which the daemon "
                    "cannot read: upload it (`wheelwear profiles upload`, or "
                    "Client.upload_profile) and name it"
                )
    return spec


def _inline_route_file(target, field: str, case_dir: Optional[pathlib.Path]) -> None:
    """A route file named by the case (`field`.file, beside the case file) read into the route's
    segments, as the CLI does: the daemon reads no client files. The route's own settings stay
    over the file's."""
    if case_dir is None:
        raise ValueError(f"{field}.file: a case given as a dict or JobSpec names no folder to read "
                         f"{target.file!r} from: give the route's segments or the case's path")
    path = case_dir / target.file
    route = _parse_json(job_pb2.Route(), _load_json_file(path), f"{field}.file: {path}")
    own = job_pb2.Route()
    own.CopyFrom(target)
    own.ClearField("file")
    if own.segments:
        raise ValueError(f"{field}: give segments or a file, not both")
    name = target.file
    route.MergeFrom(own)
    if not route.name:
        route.name = name
    target.CopyFrom(route)


def _message_dict(message) -> Dict[str, Any]:
    return json_format.MessageToDict(
        message, preserving_proto_field_name=True, including_default_value_fields=True
    )


def _wheels_dict(wheels) -> Dict[str, Dict[str, Any]]:
    out = {}
    for w in wheels:
        entry = _message_dict(w)
        entry.pop("wheel", None)
        for key in ("measures", "new_measures"):
            if w.HasField(key):
                entry[key] = _measures_dict(getattr(w, key))
        entry.pop("wear_grid_y_m", None)
        entry.pop("laws", None)
        if w.laws:
            entry["laws"] = {
                job_pb2.WearLaw.Name(law.law).removeprefix("WEAR_LAW_").lower(): {
                    "volume_m3": law.volume_m3,
                    "volume_mm3_per_km": law.volume_mm3_per_km,
                    "max_depth_mm_per_10000km": law.max_depth_mm_per_10000km,
                }
                for law in w.laws
            }
        out[_wheel_name(w.wheel)] = entry
    return out


def _wheel_name(wheel) -> str:
    return job_pb2.Wheel.Name(wheel).removeprefix("WHEEL_")


def _measures_dict(m) -> Dict[str, float]:
    """The wheel measures under the keys of summary.json (docs/cases.md)."""
    return {
        "sh_m": m.flange_height_m,
        "sd_m": m.flange_thickness_m,
        "qr_m": m.flange_slope_m,
        "hollow_m": m.hollow_m,
        "vertical_flange_m": m.vertical_flange_m,
    }


def _life_dict(life) -> Dict[str, Any]:
    """A LifeResult as summary.json's `life` has it."""
    steps = []
    for s in life.steps:
        wheels = {}
        for w in s.wheels:
            entry = _measures_dict(w.measures) if w.HasField("measures") else {}
            entry["volume_m3"] = w.volume_m3
            for key, field in (("p10", "p10_measures"), ("p90", "p90_measures")):
                if w.HasField(field):
                    entry[key] = _measures_dict(getattr(w, field))
            wheels[_wheel_name(w.wheel)] = entry
        steps.append({"distance_km": s.distance_km, "wear_step_m": s.wear_step_m,
                      "error_estimate_m": s.error_estimate_m, "wheels": wheels})
    km = {}
    for k in life.km_to_limit:
        km[_wheel_name(k.wheel)] = {
            "p10": k.p10 if k.HasField("p10") else None,
            "p50": k.p50 if k.HasField("p50") else None,
            "p90": k.p90 if k.HasField("p90") else None,
            "governing": k.governing,
            "reached": k.reached,
            "error_km": k.error_km,
        }
    return {"steps": steps, "km_to_limit": km, "samples": life.samples, "runs": life.runs}


def result_dict(r) -> Dict[str, Any]:
    """A Result as the CLI's summary.json has it (without its `case` and `wear`)."""
    return {
        "status": r.status,
        "reason": r.reason,
        "simulated_time_s": r.simulated_time_s,
        "distance_m": r.distance_m,
        "steps": r.steps,
        "dynamics": {
            "max_abs_lateral_m": {
                "front": r.max_abs_lateral_front_m,
                "rear": r.max_abs_lateral_rear_m,
            },
            "flange_contact_time_fraction": {
                "front": r.flange_contact_time_fraction_front,
                "rear": r.flange_contact_time_fraction_rear,
            },
            "dropped_patch_steps": r.dropped_patch_steps,
            "beyond_validity_steps": r.beyond_validity_steps,
        },
        "wheels": _wheels_dict(r.wheels),
        **({"life": _life_dict(r.life)} if r.HasField("life") else {}),
    }


@dataclasses.dataclass(frozen=True)
class Event:
    """One event of a job: `kind` is "progress", "snapshot", "history", "wear_depth", "state" or
    "result"; `payload` the message of that kind (job_pb2.Progress, ...); `raw` the whole
    JobEvent."""

    seq: int
    kind: str
    payload: Any
    raw: Any

    @property
    def state(self) -> Optional[str]:
        """The new state of a "state" event ("RUNNING", "SUCCEEDED", ...), else None."""
        return _state_name(self.payload.state) if self.kind == "state" else None

    def as_dict(self) -> Dict[str, Any]:
        return _message_dict(self.payload)


@dataclasses.dataclass(frozen=True)
class Snapshot:
    """One stored profile of a wheel: points in metres (docs/model.md, "Profiles")."""

    wheel: str
    sequence: int  # 0: the new profile, then one per profile change
    simulated_time_s: float
    distance_m: float
    wear_volume_m3: float
    y_m: np.ndarray
    z_m: np.ndarray


class Job:
    """A job on the daemon. `id` is the id the CLI shows."""

    def __init__(self, client: "Client", message):
        self._client = client
        self._message = message

    def __repr__(self) -> str:
        return f"Job({self.id!r}, {self.state})"

    @property
    def id(self) -> str:
        return self._message.job_id

    @property
    def state(self) -> str:
        """The state when last read ("QUEUED", "RUNNING", "SUCCEEDED", ...); see refresh()."""
        return _state_name(self._message.state)

    @property
    def progress(self) -> float:
        return self._message.progress

    @property
    def error(self) -> str:
        return self._message.error

    @property
    def stored_bytes(self) -> int:
        """What its events and profiles take in the daemon's database (the --max-job-bytes
        quota counts it), when last read."""
        return self._message.stored_bytes

    @property
    def labels(self) -> Dict[str, str]:
        return dict(self._message.labels)

    @property
    def spec(self):
        """The job's JobSpec (a copy)."""
        spec = job_pb2.JobSpec()
        spec.CopyFrom(self._message.spec)
        return spec

    @property
    def message(self):
        return self._message

    def refresh(self) -> "Job":
        self._message = self._client._unary("GetJob", job_pb2.GetJobRequest(job_id=self.id))
        return self

    def watch(
        self,
        from_seq: int = 0,
        *,
        points: bool = False,
        reconnect_timeout_s: float = 60.0,
        timeout_s: Optional[float] = None,
    ) -> Iterator[Event]:
        """The job's events after seq `from_seq` (0: from the first), until it ends.

        A dropped stream (a daemon restart, a network cut) is resumed from the last seq seen,
        retrying for up to `reconnect_timeout_s` after each drop: no event is lost or repeated.
        Snapshots carry their points only with `points=True`. `timeout_s` bounds the whole watch
        (TimeoutError)."""
        after = from_seq
        give_up_at = None
        pause = 0.1
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while True:
            request = job_pb2.WatchJobRequest(
                job_id=self.id, after_seq=after, omit_profile_points=not points
            )
            remaining = None if deadline is None else max(0.0, deadline - time.monotonic())
            stream = self._client._stub.WatchJob(
                request, timeout=remaining, metadata=self._client._metadata
            )
            try:
                for e in stream:
                    after = e.seq
                    give_up_at, pause = None, 0.1
                    kind = e.WhichOneof("event")
                    yield Event(e.seq, kind, getattr(e, kind), e)
                return
            except grpc.RpcError as error:
                code = error.code()
                if code == grpc.StatusCode.DEADLINE_EXCEEDED and deadline is not None:
                    raise TimeoutError(f"watch {self.id}: not ended within {timeout_s} s") from None
                if code not in _DROPS:
                    raise WheelwearError.from_rpc_error(error, "WatchJob") from None
                now = time.monotonic()
                if give_up_at is None:
                    give_up_at = now + reconnect_timeout_s
                if now >= give_up_at:
                    raise WheelwearError(
                        code,
                        f"the server {self._client.address} went away while watching and did "
                        f"not come back within {reconnect_timeout_s} s: {error.details()}",
                        "WatchJob",
                    ) from None
                time.sleep(min(pause, give_up_at - now))
                pause = min(pause * 2, 2.0)
            finally:
                stream.cancel()

    def wait(self, timeout_s: Optional[float] = None) -> str:
        """Blocks until the job ends; returns its final state."""
        for _ in self.watch(timeout_s=timeout_s):
            pass
        return self.refresh().state

    def cancel(self) -> "Job":
        self._message = self._client._unary("CancelJob", job_pb2.CancelJobRequest(job_id=self.id))
        return self

    def delete(self) -> None:
        """Removes the ended job with its events, profiles and result, freeing their space (as
        `wheelwear delete`); a queued or running one raises (cancel it first)."""
        self._client._unary("DeleteJob", job_pb2.DeleteJobRequest(job_id=self.id))

    def result(self) -> Dict[str, Any]:
        """The ended job's result: status, distance, dynamics and per-wheel wear (keyed LF, RF,
        LR, RR), with the keys of the CLI's `wheelwear result --json`."""
        return result_dict(self._client._unary("GetResult", job_pb2.GetResultRequest(job_id=self.id)))

    def result_frame(self):
        """The per-wheel results as a pandas DataFrame indexed by wheel (needs pandas)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("Job.result_frame needs pandas (Debian: python3-pandas)") from None
        return pd.DataFrame.from_dict(self.result()["wheels"], orient="index")

    def wear_history(
        self, wheel: str, min_distance_m: float = 0.0, max_distance_m: float = 0.0
    ) -> List[Snapshot]:
        """The stored consecutive profiles of one wheel ("LF", ...), new to worn, streamed in
        chunks (any size); `max_distance_m` 0 means no upper bound."""
        request = job_pb2.GetWearHistoryRequest(
            job_id=self.id,
            wheel=_wheel_value(wheel),
            min_distance_m=min_distance_m,
            max_distance_m=max_distance_m,
        )
        out = []
        for chunk in self._client._stream("StreamWearHistory", request):
            for s in chunk.snapshots:
                out.append(
                    Snapshot(
                        wheel,
                        s.sequence,
                        s.simulated_time_s,
                        s.distance_m,
                        s.wear_volume_m3,
                        np.array(s.y_m, dtype=float),
                        np.array(s.z_m, dtype=float),
                    )
                )
        return out

    def time_history(self) -> Dict[str, np.ndarray]:
        """The decimated time history: column name (with its unit, e.g. "t_s", "y_front_m") ->
        values, one per history interval."""
        columns: List[str] = []
        values: List[float] = []
        request = job_pb2.GetTimeHistoryRequest(job_id=self.id)
        for chunk in self._client._stream("GetTimeHistory", request):
            if chunk.columns:
                columns = list(chunk.columns)
            values.extend(chunk.values)
        if not columns:
            return {}
        table = np.array(values, dtype=float).reshape(-1, len(columns))
        return {name: table[:, i].copy() for i, name in enumerate(columns)}

    def wear_depth(self) -> Dict[str, Dict[str, np.ndarray]]:
        """A wear run's depth along each wheel's profile: wheel ("LF", ...) -> "y_m" (the profile
        elements) and each law's depth in mm per 10^4 km run ("work", "archard", "usfd"), numpy
        arrays of one length. Raises WheelwearError (FAILED_PRECONDITION) for a run without one
        (dynamics only, a life job, or stored by an older daemon)."""
        parts: Dict[str, Dict[str, List[float]]] = {}
        request = job_pb2.GetWearDepthRequest(job_id=self.id)
        for d in self._client._stream("GetWearDepth", request):
            wheel = _wheel_name(d.wheel)
            columns = parts.setdefault(wheel, {"y_m": []})
            if d.first_element != len(columns["y_m"]):
                raise ValueError(f"{wheel}: first_element {d.first_element} does not follow "
                                 f"the {len(columns['y_m'])} elements before it")
            columns["y_m"].extend(d.y_m)
            for law in d.laws:
                name = job_pb2.WearLaw.Name(law.law).removeprefix("WEAR_LAW_").lower()
                columns.setdefault(name, []).extend(law.depth_mm_per_10000km)
        return {
            wheel: {name: np.array(v, dtype=float) for name, v in columns.items()}
            for wheel, columns in parts.items()
        }

    def fetch(self, folder: Union[str, "os.PathLike[str]"]) -> pathlib.Path:
        """Writes the ended job's data to `folder`: result.json (as result()), history.csv (the
        time history) and, for wear runs, profiles/LF_0000.csv ... (y_m,z_m of every stored
        profile) and wear_depth.csv (wheel, y_m and each law's depth, as `wheelwear run` writes
        it; left out for a run stored by an older daemon). The CLI's `wheelwear fetch` also
        draws the plots."""
        out = pathlib.Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        result = self.result()
        (out / "result.json").write_text(json.dumps(result, indent=2) + "\n")
        history = self.time_history()
        with open(out / "history.csv", "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(history.keys())
            writer.writerows(zip(*(v.tolist() for v in history.values())))
        if result["wheels"]:
            (out / "profiles").mkdir(exist_ok=True)
            for wheel in WHEELS:
                for s in self.wear_history(wheel):
                    with open(out / "profiles" / f"{wheel}_{s.sequence:04d}.csv", "w", newline="") as f:
                        writer = csv.writer(f)
                        writer.writerow(["y_m", "z_m"])
                        writer.writerows(zip(s.y_m.tolist(), s.z_m.tolist()))
            try:
                depth = self.wear_depth()
            except WheelwearError as e:
                if e.code != grpc.StatusCode.FAILED_PRECONDITION:
                    raise
                depth = {}
            if depth:
                with open(out / "wear_depth.csv", "w", newline="") as f:
                    writer = csv.writer(f)
                    laws = [k for k in next(iter(depth.values())) if k != "y_m"]
                    writer.writerow(["wheel", "y_m"] + [f"{k}_mm_per_10000km" for k in laws])
                    for wheel, columns in depth.items():
                        for row in zip(*(columns[k].tolist() for k in ["y_m"] + laws)):
                            writer.writerow([wheel, *row])
        return out


class Sweep:
    """A sweep on the daemon: one job per combination of the parameters' values."""

    def __init__(self, client: "Client", message):
        self._client = client
        self._message = message

    def __repr__(self) -> str:
        return f"Sweep({self.id!r}, {len(self._message.job_ids)} jobs, {self.progress:.0%})"

    @property
    def id(self) -> str:
        return self._message.sweep_id

    @property
    def progress(self) -> float:
        return self._message.progress

    @property
    def state_counts(self) -> Dict[str, int]:
        return dict(self._message.state_counts)

    @property
    def done(self) -> bool:
        return all(_state_name(j.state) in TERMINAL_STATES for j in self._message.jobs)

    def refresh(self) -> "Sweep":
        self._message = self._client._unary(
            "GetSweep", job_pb2.GetSweepRequest(sweep_id=self.id)
        )
        return self

    def jobs(self) -> List[Job]:
        return [self._client.job(job_id) for job_id in self._message.job_ids]

    def wait(self, timeout_s: Optional[float] = None, poll_s: float = 0.5) -> "Sweep":
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while not self.refresh().done:
            if deadline is not None and time.monotonic() >= deadline:
                raise TimeoutError(f"sweep {self.id}: not ended within {timeout_s} s")
            time.sleep(poll_s)
        return self

    def results(self) -> List[Dict[str, Any]]:
        """One row per job, in combination order: job_id, the parameter values, state, error
        and the per-wheel results (keyed LF, ...; empty until the job has a result)."""
        return [
            {
                "job_id": j.job_id,
                "values": dict(j.values),
                "state": _state_name(j.state),
                "error": j.error,
                "wheels": _wheels_dict(j.wheels),
            }
            for j in self._message.jobs
        ]


class Client:
    """A connection to a wheelweard.

    `address` defaults to $WHEELWEAR_SERVER or 127.0.0.1:50651; `token_file` ($WHEELWEAR_TOKEN_FILE)
    holds one bearer token; `tls_ca` ($WHEELWEAR_TLS_CA) turns TLS on, trusting that CA, with
    `tls_cert` and `tls_key` for a client certificate. `timeout_s` bounds each unary call."""

    def __init__(
        self,
        address: Optional[str] = None,
        token_file: Optional[Union[str, "os.PathLike[str]"]] = None,
        tls_ca: Optional[Union[str, "os.PathLike[str]"]] = None,
        tls_cert: Optional[Union[str, "os.PathLike[str]"]] = None,
        tls_key: Optional[Union[str, "os.PathLike[str]"]] = None,
        timeout_s: float = 30.0,
    ):
        self.address = address or os.environ.get("WHEELWEAR_SERVER") or DEFAULT_ADDRESS
        self.timeout_s = timeout_s
        token_file = token_file or os.environ.get("WHEELWEAR_TOKEN_FILE")
        tls_ca = tls_ca or os.environ.get("WHEELWEAR_TLS_CA")
        self._metadata: Sequence = ()
        if token_file:
            token = _read_text("token_file", token_file).strip()
            if not token or any(c.isspace() for c in token):
                raise ValueError(f"token_file: {token_file} must hold one token")
            self._metadata = (("authorization", "Bearer " + token),)
        options = [
            ("grpc.max_receive_message_length", 64 << 20),
            # Reconnect soon after a daemon restarts (gRPC's default backoff grows to 120 s).
            ("grpc.initial_reconnect_backoff_ms", 100),
            ("grpc.max_reconnect_backoff_ms", 1000),
            # gRPC 1.51 reads this as the time one connection attempt may wait for the
            # server's SETTINGS frame: a loaded daemon may take seconds, so gRPC's 20 s or the
            # call's timeout, whichever is longer (at 100 ms, calls failed under load).
            ("grpc.min_reconnect_backoff_ms", int(min(max(timeout_s * 1000, 20000), 3.6e6))),
        ]
        if (tls_cert is None) != (tls_key is None):
            raise ValueError("tls_cert and tls_key: give both or neither")
        if tls_ca:
            credentials = grpc.ssl_channel_credentials(
                root_certificates=_read_text("tls_ca", tls_ca).encode(),
                private_key=_read_text("tls_key", tls_key).encode() if tls_key else None,
                certificate_chain=_read_text("tls_cert", tls_cert).encode() if tls_cert else None,
            )
            self._channel = grpc.secure_channel(self.address, credentials, options)
        else:
            if tls_cert is not None:
                raise ValueError("tls_cert: needs tls_ca")
            self._channel = grpc.insecure_channel(self.address, options)
        self._stub = service_pb2_grpc.WheelwearStub(self._channel)

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _unary(self, method: str, request, timeout_s: Optional[float] = None):
        try:
            return getattr(self._stub, method)(
                request, timeout=timeout_s or self.timeout_s, metadata=self._metadata
            )
        except grpc.RpcError as e:
            raise WheelwearError.from_rpc_error(e, method) from None

    def _stream(self, method: str, request):
        try:
            yield from getattr(self._stub, method)(request, metadata=self._metadata)
        except grpc.RpcError as e:
            raise WheelwearError.from_rpc_error(e, method) from None

    # The daemon.
    def server_info(self) -> Dict[str, Any]:
        return _message_dict(self._unary("GetServerInfo", service_pb2.GetServerInfoRequest()))

    def status(self) -> Dict[str, Any]:
        return _message_dict(self._unary("GetStatus", service_pb2.GetStatusRequest()))

    # Jobs.
    def submit(
        self,
        case: CaseLike,
        labels: Optional[Mapping[str, str]] = None,
        request_id: str = "",
    ) -> Job:
        """Submits a case (a dict, a path to a case file or a JobSpec). With `request_id`, a
        retried submit returns the job already made instead of a second one."""
        request = job_pb2.SubmitJobRequest(
            spec=load_case(case), labels=dict(labels or {}), client_request_id=request_id
        )
        return Job(self, self._unary("SubmitJob", request))

    def job(self, job_id: str) -> Job:
        return Job(self, self._unary("GetJob", job_pb2.GetJobRequest(job_id=job_id)))

    def jobs(
        self, labels: Optional[Mapping[str, str]] = None, sweep_id: str = "", page_size: int = 100
    ) -> List[Job]:
        """Every job whose labels include all of `labels` (and of `sweep_id`), newest first."""
        out: List[Job] = []
        token = ""
        while True:
            request = job_pb2.ListJobsRequest(
                labels=dict(labels or {}), sweep_id=sweep_id, page_size=page_size, page_token=token
            )
            response = self._unary("ListJobs", request)
            out.extend(Job(self, j) for j in response.jobs)
            token = response.next_page_token
            if not token:
                return out

    # Sweeps.
    def sweep(
        self,
        sweep: Optional[Union[Mapping[str, Any], str, "os.PathLike[str]"]] = None,
        *,
        base: Optional[CaseLike] = None,
        parameters: Optional[Mapping[str, Sequence[Any]]] = None,
        labels: Optional[Mapping[str, str]] = None,
        max_jobs: int = 0,
        request_id: str = "",
    ) -> Sweep:
        """Submits a sweep: a sweep file or its dict (docs/cases.md, "Sweeps"), or a base case
        and `parameters` as {field path: [values]}."""
        if sweep is not None:
            if isinstance(sweep, (str, os.PathLike)):
                data: Mapping[str, Any] = _load_json_file(pathlib.Path(sweep))
                what = str(sweep)
            else:
                data, what = sweep, "sweep"
            request = _parse_json(job_pb2.SubmitSweepRequest(), data, what)
        else:
            if base is None or not parameters:
                raise ValueError("sweep: give a sweep file or dict, or base= and parameters=")
            request = job_pb2.SubmitSweepRequest(base=load_case(base))
            for path, values in parameters.items():
                p = request.parameters.add(path=path)
                p.values.extend(list(values))
        for k, v in (labels or {}).items():
            request.labels[k] = v
        if max_jobs:
            request.max_jobs = max_jobs
        if request_id:
            request.client_request_id = request_id
        return Sweep(self, self._unary("SubmitSweep", request))

    def get_sweep(self, sweep_id: str) -> Sweep:
        return Sweep(self, self._unary("GetSweep", job_pb2.GetSweepRequest(sweep_id=sweep_id)))

    # Profiles.
    def upload_profile(
        self,
        name: str,
        kind: str,
        y_m: Sequence[float],
        z_m: Sequence[float],
        source: str = "python",
        overwrite: bool = False,
    ) -> Dict[str, Any]:
        """Stores a profile ("wheel" or "rail"; points in metres, docs/model.md "Profiles") for
        cases to name."""
        if kind not in ("wheel", "rail"):
            raise ValueError(f"kind: must be wheel or rail (got {kind!r})")
        profile = profile_pb2.Profile(
            name=name,
            kind=profile_pb2.ProfileKind.Value("PROFILE_KIND_" + kind.upper()),
            y_m=list(map(float, y_m)),
            z_m=list(map(float, z_m)),
            source=source,
        )
        request = profile_pb2.UploadProfileRequest(profile=profile, overwrite=overwrite)
        return _message_dict(self._unary("UploadProfile", request))

    # Tools.
    def wheelset_contact(
        self,
        *,
        shift_m: float,
        vertical_load_n: float,
        speed_m_per_s: float,
        yaw_rad: float = 0.0,
        wheel: str = "aar-1in20",
        rail: str = "rail-132re",
        right_wheel: Optional[str] = None,
        right_rail: Optional[str] = None,
        contact_model: str = "hertz",
        **options: Any,
    ) -> Dict[str, Any]:
        """Both wheels of a wheelset at a prescribed position (EvaluateWheelsetContact, as
        `wheelwear wheelset-contact --format json`): the roll and height found, and each wheel's
        patches with their loads, creepages and creep forces. Profiles are names the daemon knows
        (built-in or stored); `contact_model` is "hertz" or "kik-piotrowski"; `options` are the
        request's other fields (track, flange_back_y_m, profile_smoothing_m, pitch_rate_rad_per_s,
        friction_coefficient, shear_modulus_pa, poisson_ratio, creep_force_model)."""
        models = {
            "hertz": contact_pb2.CONTACT_MODEL_HERTZ,
            "kik-piotrowski": contact_pb2.CONTACT_MODEL_KIK_PIOTROWSKI,
        }
        if contact_model not in models:
            raise ValueError(
                f"contact_model: must be one of {', '.join(models)} (got {contact_model!r})"
            )
        request = contact_pb2.EvaluateWheelsetContactRequest(
            shift_m=shift_m,
            yaw_rad=yaw_rad,
            vertical_load_n=vertical_load_n,
            speed_m_per_s=speed_m_per_s,
            contact_model=models[contact_model],
        )
        request.left_wheel.name = wheel
        request.right_wheel.name = right_wheel or wheel
        request.left_rail.name = rail
        request.right_rail.name = right_rail or rail
        try:
            json_format.ParseDict(options, request, ignore_unknown_fields=False)
        except json_format.ParseError as e:
            raise ValueError(str(e)) from None
        return _message_dict(self._unary("EvaluateWheelsetContact", request))

    def profiles(self) -> List[Dict[str, Any]]:
        """The stored profiles (without points)."""
        out: List[Dict[str, Any]] = []
        token = ""
        while True:
            response = self._unary("ListProfiles", profile_pb2.ListProfilesRequest(page_token=token))
            out.extend(_message_dict(p) for p in response.profiles)
            token = response.next_page_token
            if not token:
                return out
