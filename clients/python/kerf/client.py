"""The client of kerf-server: submit scenes, follow jobs, fetch results and run records.

    import kerf
    client = kerf.Client("127.0.0.1:50051")
    job = client.submit("engine/scenes/reference.json", wire__speed_m_per_s=20)
    for event in job.watch():
        print(event)
    print(job.result()["removal_rate_m_per_s"])

A thin layer over the generated stubs (kerf.v1, found in the build by kerf._proto): scenes go
in as dicts, JSON files or Scene messages; what comes back is plain Python (dicts, dataclasses,
numpy arrays for geometry), and every failed call is a kerf.errors.KerfError subclass. numpy is
imported only when a snapshot arrives.
"""
import base64
import collections
import dataclasses
import json
import math
import os
import pathlib
import tempfile
from typing import Any

import grpc
from google.protobuf import json_format

from kerf import errors
from kerf.v1 import scene_pb2, service_pb2, service_pb2_grpc

DEFAULT_ADDRESS = "127.0.0.1:50051"
FINISHED = ("SUCCEEDED", "FAILED", "CANCELLED")


def default_address():
    """$KERF_SERVER, else the loopback default: the C++ CLI's rule."""
    return os.environ.get("KERF_SERVER") or DEFAULT_ADDRESS


def default_token(token_file=None):
    """The token to send: the first line of `token_file`, else $KERF_TOKEN, else the first line
    of the file $KERF_TOKEN_FILE; None when there is none (a server without tokens). The C++
    CLI's rule."""
    path = token_file or (None if os.environ.get("KERF_TOKEN") else os.environ.get("KERF_TOKEN_FILE"))
    if path:
        with open(path) as f:
            token = f.readline().strip()
        if not token:
            raise ValueError(f"token file {path}: its first line is empty")
        return token
    return os.environ.get("KERF_TOKEN") or None


def default_ca(ca_file=None):
    """The PEM bytes of the CA to check a TLS server against: `ca_file`, else $KERF_CA; None
    for plain TCP."""
    path = ca_file or os.environ.get("KERF_CA")
    if not path:
        return None
    with open(path, "rb") as f:
        return f.read()


class _BearerToken(grpc.UnaryUnaryClientInterceptor, grpc.UnaryStreamClientInterceptor):
    """Adds `authorization: Bearer TOKEN` to every call, so that no call can forget it."""

    def __init__(self, token):
        self._header = ("authorization", f"Bearer {token}")

    def _with_token(self, details):
        return _CallDetails(details.method, details.timeout, list(details.metadata or ()) + [self._header],
                            details.credentials, getattr(details, "wait_for_ready", None),
                            getattr(details, "compression", None))

    def intercept_unary_unary(self, continuation, details, request):
        return continuation(self._with_token(details), request)

    def intercept_unary_stream(self, continuation, details, request):
        return continuation(self._with_token(details), request)


class _CallDetails(collections.namedtuple(
        "_CallDetails", ("method", "timeout", "metadata", "credentials", "wait_for_ready", "compression")),
        grpc.ClientCallDetails):
    pass


def open_channel(address, token=None, ca=None):
    """A channel to kerf-server: TLS checked against the CA `ca` (PEM bytes) when given, and
    `token` sent with every call."""
    channel = grpc.secure_channel(address, grpc.ssl_channel_credentials(root_certificates=ca)) if ca \
        else grpc.insecure_channel(address)
    return grpc.intercept_channel(channel, _BearerToken(token)) if token else channel


# --- scenes and overrides -------------------------------------------------------------------

def refused_choice(value, descriptor, prefix=""):
    """The refusal of the first choice (an enum field) in a scene's JSON value that is not one of
    its names, or None. protobuf's JSON reading would also take the value's number, and names a
    bad one without the names allowed; the scene takes its names alone, as kerf-sim does."""
    if not isinstance(value, dict):
        return None
    for key, item in value.items():
        field = descriptor.fields_by_name.get(key) or next(
            (f for f in descriptor.fields if f.json_name == key), None)
        if field is None or item is None:
            continue  # an unknown key is protobuf's to refuse
        path = prefix + field.name
        if field.message_type is not None:
            refusal = refused_choice(item, field.message_type, path + ".")
            if refusal:
                return refusal
        elif field.enum_type is not None and not (isinstance(item, str) and item in field.enum_type.values_by_name):
            shown = f"'{item}'" if isinstance(item, str) else json.dumps(item)
            names = ", ".join(v.name for v in field.enum_type.values)
            return f"{path} = {shown} is not known; allowed: {names}"
    return None


def scene_message(scene):
    """A kerf.v1.Scene from a dict, a JSON file (str or Path) or a Scene. Unknown keys are a
    SceneError naming the key, found here rather than as a less specific server error."""
    if isinstance(scene, scene_pb2.Scene):
        return scene
    if isinstance(scene, dict):
        where, parse = "scene", lambda: json_format.ParseDict(scene, scene_pb2.Scene())
    elif isinstance(scene, (str, os.PathLike)):
        path = pathlib.Path(scene)
        try:
            text = path.read_text()
        except OSError as e:
            raise errors.SceneError(f"scene {path}: {e.strerror or e}") from None
        where, parse = f"scene {path}", lambda: json_format.Parse(text, scene_pb2.Scene())
    else:
        raise TypeError(f"a scene is a dict, a JSON file path or a kerf.v1.Scene, not {type(scene).__name__}")
    try:
        refusal = refused_choice(scene if isinstance(scene, dict) else json.loads(text), scene_pb2.Scene.DESCRIPTOR)
    except ValueError:
        refusal = None  # not JSON: protobuf's reading says so below
    if refusal:
        raise errors.SceneError(f"{where}: {refusal}")
    try:
        return parse()
    except json_format.ParseError as e:
        # protobuf's text names the key and the message it is not in; its list of the fields
        # there follows on a second line, kept out of the one-line message.
        raise errors.SceneError(f"{where}: {str(e).splitlines()[0]}") from None


def override_value(value):
    """The text the server's --set parser reads for a Python value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)  # the shortest spelling that reads back to the same double
    return str(value)


def override_strings(overrides=None, **keyword):
    """["dotted.path=value", ...] from a {dotted.path: value} dict and keyword arguments with
    double underscores for dots (wire__speed_m_per_s=20); keywords win on a clash."""
    merged = dict(overrides or {})
    merged.update({key.replace("__", "."): value for key, value in keyword.items()})
    return [f"{key}={override_value(value)}" for key, value in merged.items()]


def flatten(message, prefix=""):
    """{dotted.path: value} of a message's fields, numbers kept as numbers (protobuf's JSON
    mapping would turn uint64 and int64 into strings). A field with presence (the scene's
    optional fields) appears only when set; a plain proto3 scalar always, zero included."""
    out = {}
    for field in message.DESCRIPTOR.fields:
        key = prefix + field.name
        value = getattr(message, field.name)
        if field.label == field.LABEL_REPEATED:
            is_map = field.message_type is not None and field.message_type.GetOptions().map_entry
            out[key] = dict(value) if is_map else list(value)
        elif field.has_presence and not message.HasField(field.name):
            continue
        elif field.type == field.TYPE_MESSAGE:
            out.update(flatten(value, key + "."))
        elif field.type == field.TYPE_ENUM:
            out[key] = field.enum_type.values_by_number[value].name
        else:
            out[key] = value
    return out


def state_name(value):
    return service_pb2.JobState.Value.Name(value)


# --- events of a watched job ----------------------------------------------------------------

@dataclasses.dataclass
class StateEvent:
    """The job changed state (also the first event of a live job): its fields as now."""
    job_id: str
    state: str
    cached: bool
    error: str
    attempts: int
    job: dict  # every field of the Job message, proto names, scene flattened out


@dataclasses.dataclass
class ProgressEvent:
    sim_time_s: float
    target_sim_time_s: float
    steps: int
    removal_events: int
    removal_rate_m_per_s: float
    removal_rate_stderr_m_per_s: float
    energy_relative_residual: float
    wall_s: float
    integrator_max_position_correction: float = 0.0


@dataclasses.dataclass
class SnapshotEvent:
    """The kerf at simulated time t: polygons as numpy (n, 2) arrays of x, y in m."""
    t: float
    surface: list
    grains: list
    wire: Any
    window_length_m: float


@dataclasses.dataclass
class ResultEvent:
    """The succeeded job's result: the kerf-sim run --json object, the stream's last event."""
    result: dict


def progress_event(p):
    return ProgressEvent(**{f.name: getattr(p, f.name) for f in dataclasses.fields(ProgressEvent)})


def _ring(polygon):
    import numpy as np

    return np.column_stack([np.asarray(polygon.x, dtype=float), np.asarray(polygon.y, dtype=float)])


def snapshot_event(s):
    return SnapshotEvent(t=s.t, surface=[_ring(p) for p in s.surface], grains=[_ring(p) for p in s.grains],
                         wire=_ring(s.wire), window_length_m=s.window_length_m)


def message_dict(message):
    """A message as kerf prints it everywhere (kerf-sim run --json, the kerf CLI, the HTTP
    gateway; proto/kerf/json/message_json.h): proto field names in the .proto's order, every
    field, 64-bit counts as numbers, enums by name, None for an unset field with presence and
    for a double that is not finite."""
    out = {}
    for field in message.DESCRIPTOR.fields:
        value = getattr(message, field.name)
        if field.message_type is not None and field.message_type.GetOptions().map_entry:
            value_field = field.message_type.fields_by_name["value"]
            out[field.name] = {str(k): _field_value(value_field, v) for k, v in value.items()}
        elif field.label == field.LABEL_REPEATED:
            out[field.name] = [_field_value(field, v) for v in value]
        elif field.has_presence and not message.HasField(field.name):
            out[field.name] = None
        else:
            out[field.name] = _field_value(field, value)
    return out


def _field_value(field, value):
    if field.type == field.TYPE_MESSAGE:
        return message_dict(value)
    if field.type == field.TYPE_ENUM:
        named = field.enum_type.values_by_number.get(value)
        return named.name if named is not None else value
    if field.type == field.TYPE_BYTES:
        return base64.b64encode(value).decode("ascii")
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def result_dict(result):
    """A RunResult as kerf-sim run --json prints it."""
    return message_dict(result)


def job_dict(job):
    return flatten(job)  # the state by name, the scene by dotted path (scene.wire.speed_m_per_s)


def event_of(message):
    kind = message.WhichOneof("event")
    if kind == "job":
        j = message.job
        return StateEvent(job_id=j.job_id, state=state_name(j.state), cached=j.cached, error=j.error,
                          attempts=j.attempts, job=job_dict(j))
    if kind == "progress":
        return progress_event(message.progress)
    if kind == "snapshot":
        return snapshot_event(message.snapshot)
    if kind == "result":
        return ResultEvent(result=result_dict(message.result))
    return None  # a kind this client does not know yet: skipped


# --- jobs -----------------------------------------------------------------------------------

class Job:
    """A job on the server, as last seen. `watch()`, `result()` and `refresh()` update it."""

    def __init__(self, client, message):
        self._client = client
        # Submit's answer only: this submit joined identical work already queued or running
        # (the job keeps its labels; a waiting one takes the higher priority). A later Get does
        # not repeat it.
        self.attached = message.attached
        self._update(message)

    def _update(self, message):
        self.message = message  # the kerf.v1.Job as last received
        self.id = message.job_id
        self.hash = message.hash
        self.cached = message.cached
        self.state = state_name(message.state)
        self.error = message.error
        self.model_version = message.model_version
        self.labels = dict(message.labels)
        self.owner = message.owner  # the submitting token's name ("" on a server without tokens)
        self.worker = message.worker
        self.progress = progress_event(message.progress) if message.HasField("progress") else None

    @property
    def done(self):
        return self.state in FINISHED

    def __repr__(self):
        return f"Job({self.id!r}, state={self.state}, cached={self.cached}, hash={self.hash[:12]})"

    def refresh(self):
        self._update(self._client._call("Get", service_pb2.GetRequest(job_id=self.id)))
        return self

    def watch(self, snapshots=True):
        """Events until the job ends: StateEvent, ProgressEvent, SnapshotEvent, ResultEvent.
        A live job starts with its state; the server sends the latest progress and snapshot, not
        a backlog. A finished job answers at once (progress, its final state, the result).
        snapshots=False asks the server to leave the snapshots out (a watcher that only wants
        the end), where the server's protocol has that option."""
        request = service_pb2.WatchRequest(job_id=self.id)
        if not snapshots and "skip_snapshots" in request.DESCRIPTOR.fields_by_name:
            request.skip_snapshots = True
        for message in self._client._stream("Watch", request):
            event = event_of(message)
            if isinstance(event, StateEvent):
                self._update(message.job)
            if event is not None:
                yield event

    def wait(self):
        """Follows the stream to the job's end; returns self in its final state."""
        for _ in self.watch(snapshots=False):
            pass
        if not self.done:  # a stream that ended early (it should not): ask
            self.refresh()
        return self

    def result(self, wait=True):
        """The kerf-sim run --json object of the succeeded job. JobFailed or JobCancelled for
        those ends; JobNotFinished when wait=False and it is still queued or running."""
        if wait and not self.done:
            self.wait()
        response = self._client._call("GetResult", service_pb2.GetResultRequest(job_id=self.id))
        self._update(response.job)
        if self.state == "SUCCEEDED":
            return result_dict(response.result)
        if self.state == "FAILED":
            raise errors.JobFailed(self)
        if self.state == "CANCELLED":
            raise errors.JobCancelled(self)
        raise errors.JobNotFinished(f"job {self.id} is {self.state}, not finished")

    def cancel(self):
        self._update(self._client._call("Cancel", service_pb2.CancelRequest(job_id=self.id)))
        return self

    def download(self, path=None):
        """The job's HDF5 run record, written to path (default JOB.h5 here) through a temporary
        file beside it, renamed once every byte has arrived: never a partial file."""
        target = pathlib.Path(path if path is not None else f"{self.id}.h5")
        fd, temp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".part")
        try:
            received, total = 0, None
            with os.fdopen(fd, "wb") as f:
                for chunk in self._client._stream("DownloadArtifact",
                                                  service_pb2.DownloadArtifactRequest(job_id=self.id)):
                    if chunk.offset != received:
                        raise errors.KerfError(f"download of {self.id}: chunk at byte {chunk.offset}, expected {received}")
                    f.write(chunk.data)
                    received += len(chunk.data)
                    total = chunk.total_bytes
            if total is not None and received != total:
                raise errors.KerfError(f"download of {self.id}: {received} of {total} bytes arrived")
            os.chmod(temp, 0o644)  # mkstemp's 0600 is for the partial file, not the record
            os.replace(temp, target)
        except BaseException:
            pathlib.Path(temp).unlink(missing_ok=True)
            raise
        return target


# --- the client -----------------------------------------------------------------------------

class Client:
    """A connection to one kerf-server. `timeout` (s) bounds each unary call; the streams
    (watch, download) have none, since a run or a large record may take long. `token_file`
    and `ca_file` as default_token and default_ca take them (the environment otherwise)."""

    def __init__(self, address=None, timeout=30, *, token_file=None, ca_file=None):
        self.address = address or default_address()
        self.timeout = timeout
        self._channel = open_channel(self.address, default_token(token_file), default_ca(ca_file))
        self._stub = service_pb2_grpc.JobServiceStub(self._channel)

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return f"Client({self.address!r})"

    def _call(self, method, request):
        try:
            return getattr(self._stub, method)(request, timeout=self.timeout)
        except grpc.RpcError as e:
            raise errors.from_rpc_error(e) from None

    def _stream(self, method, request):
        """The messages of a server stream; a caller that stops early (break) cancels the call,
        so that the server is not left streaming to nobody."""
        call = getattr(self._stub, method)(request)
        try:
            yield from call
        except grpc.RpcError as e:
            raise errors.from_rpc_error(e) from None
        finally:
            call.cancel()  # a no-op once the stream has ended

    def submit(self, scene, overrides=None, *, priority=0, labels=None, snapshot_interval_s=0.0,
               skip_cache=False, **keyword_overrides):
        """Submits a scene (dict, JSON file or Scene) with overrides by dotted path, as a dict
        (overrides={"wire.speed_m_per_s": 20}) or keywords (wire__speed_m_per_s=20), applied and
        validated by the server. A cache hit comes back SUCCEEDED with cached=True; a scene
        already queued or running gives that job, with attached=True."""
        request = service_pb2.SubmitRequest(
            scene=scene_message(scene), overrides=override_strings(overrides, **keyword_overrides),
            priority=priority, labels={str(k): str(v) for k, v in (labels or {}).items()},
            snapshot_interval_s=snapshot_interval_s, skip_cache=skip_cache)
        return Job(self, self._call("Submit", request))

    def download(self, job, path=None):
        """The run record of a job (a Job or its id): see Job.download."""
        return (job if isinstance(job, Job) else Job(self, service_pb2.Job(job_id=job))).download(path)

    def job(self, job_id):
        """The job with this id, as it is now (NotFound if the server does not know it)."""
        return Job(self, self._call("Get", service_pb2.GetRequest(job_id=job_id)))

    def jobs(self, states=(), labels=None, limit=100, page_size=0):
        """Jobs newest first: any of `states` (names), all of `labels`; the newest `limit`
        (0: every job); page_size: jobs asked a request (0: the server's 100)."""
        request = service_pb2.ListRequest(states=[service_pb2.JobState.Value.Value(s) for s in states],
                                          labels=labels or {})
        return [Job(self, j) for j in self._pages("List", request, "jobs", limit, page_size)]

    def _pages(self, method, request, field, limit, page_size):
        """The items of a paged call (QueryResults, List), page after page: the server answers
        at most its --max-query-rows a request. limit 0: to the end."""
        items = []
        while True:
            wanted = [n for n in (limit - len(items) if limit else 0, page_size) if n > 0]
            request.limit = min(wanted) if wanted else 0
            page = self._call(method, request)
            items.extend(getattr(page, field))
            request.page_token = page.next_page_token
            if not request.page_token or (limit and len(items) >= limit):
                return items

    def query_messages(self, ranges=None, grits=(), model_version=None, limit=0, page_size=0):
        """The QueryResults rows as kerf.v1.ResultRow messages (see query)."""
        request = service_pb2.QueryResultsRequest(grits=list(grits or ()), model_version=model_version or "")
        for field, bounds in (ranges or {}).items():
            low, high = bounds
            r = request.ranges.add(field=field)
            if low is not None:
                r.min = float(low)
            if high is not None:
                r.max = float(high)
        return self._pages("QueryResults", request, "rows", limit, page_size)

    def query(self, ranges=None, grits=(), model_version=None, limit=0, page_size=0):
        """Rows of the lab's result database, newest first. ranges: {field: (min, max)} on a
        scene path or a result metric, either bound None for open; grits: any of these;
        model_version None is the server's own, "*" every one; limit: the newest N rows only
        (0: every row); page_size: rows asked a request (0: the server's page size). Each row
        is a flat dict: the resolved scene by dotted path, the result's metrics, hash,
        model_version, job_id, host, finished_unix_s, artifact_bytes."""
        return [row_dict(r) for r in self.query_messages(ranges, grits, model_version, limit, page_size)]


def row_dict(row):
    """One ResultRow as a flat dict: the scene by dotted path, then the run's scalar results
    (every field of kerf-sim's JSON but the nested scene and lists), then the row's own."""
    out = flatten(row.scene)
    for key, value in result_dict(row.result).items():
        if value is None or isinstance(value, (int, float, str, bool)):
            out[key] = value
    out.update(hash=row.hash, model_version=row.model_version, job_id=row.job_id, host=row.host,
               finished_unix_s=row.finished_unix_s, artifact_bytes=row.artifact_bytes)
    return out
