"""The exceptions of kerf's client: one class per gRPC status a caller acts on differently.

Every grpc.RpcError from kerf-server comes out as a KerfError subclass carrying the status
(`.code`, a grpc.StatusCode) and the server's own text (`.message`, which names the field, its
value and the allowed range), so that a caller catches `kerf.InvalidArgument` rather than
unpicking an RpcError. This module does not import grpc at load time: kerf must stay importable
for plotting on a machine without it.
"""


class KerfError(Exception):
    """Anything kerf's client reports. `.code` is the grpc.StatusCode (None for the outcome of
    a job, which is not a failed call), `.message` the text without the code."""

    code_name = None  # the grpc.StatusCode name of the class; None: taken from the error

    def __init__(self, message, code=None):
        super().__init__(message)
        self.message = message
        if code is None and self.code_name is not None:
            import grpc

            code = getattr(grpc.StatusCode, self.code_name)
        self.code = code

    def __str__(self):
        return f"{self.code.name}: {self.message}" if self.code is not None else self.message


class InvalidArgument(KerfError):
    """A scene, override or option the server (or the client, for a scene file) refuses."""

    code_name = "INVALID_ARGUMENT"


class SceneError(InvalidArgument):
    """A scene that is not a kerf.v1.Scene (an unknown key, a wrong type, a choice that is not one of
    its names), found before sending."""


class NotFound(KerfError):
    """No such job, or no run record for it."""

    code_name = "NOT_FOUND"


class ResourceExhausted(KerfError):
    """Over one of the server's limits (grains, simulated time, snapshot rate) or its queue is full.

    `.refusal` tells which, from the server's `kerf-refusal` trailer: "queue-full" (the same
    submit passes once jobs finish: `.queue_full` is True) or "over-limit" (it never will);
    None from a server that does not say."""

    code_name = "RESOURCE_EXHAUSTED"

    def __init__(self, message, code=None, refusal=None):
        super().__init__(message, code)
        self.refusal = refusal

    @property
    def queue_full(self):
        return self.refusal == "queue-full"


class FailedPrecondition(KerfError):
    """The job is not in a state for this call: a download (or result) of an unfinished job."""

    code_name = "FAILED_PRECONDITION"


class JobNotFinished(FailedPrecondition):
    """Job.result(wait=False) of a job still queued or running (the client's check)."""


class Unavailable(KerfError):
    """No server at the address, one shutting down, or one that did not answer in time
    (DEADLINE_EXCEEDED is reported as this class too, with its own `.code`)."""

    code_name = "UNAVAILABLE"


class JobFailed(KerfError):
    """The job ended FAILED: `.job` is the final kerf.Job, `.message` its error."""

    def __init__(self, job, message=None):
        super().__init__(message or job.error or f"job {job.id} failed")
        self.job = job


class JobCancelled(KerfError):
    """The job ended CANCELLED."""

    def __init__(self, job):
        super().__init__(f"job {job.id} was cancelled")
        self.job = job


class NotAllowed(KerfError):
    """UNAUTHENTICATED (no token, or one the server does not know) or PERMISSION_DENIED (the
    token's role, or the job's owner, does not allow the call); `.code` says which."""

    code_name = "UNAUTHENTICATED"


_BY_CODE = {
    "UNAUTHENTICATED": NotAllowed,
    "PERMISSION_DENIED": NotAllowed,
    "INVALID_ARGUMENT": InvalidArgument,
    "OUT_OF_RANGE": InvalidArgument,
    "NOT_FOUND": NotFound,
    "RESOURCE_EXHAUSTED": ResourceExhausted,
    "FAILED_PRECONDITION": FailedPrecondition,
    "UNAVAILABLE": Unavailable,
    "DEADLINE_EXCEEDED": Unavailable,
}


REFUSAL_TRAILER = "kerf-refusal"


def _trailer(error, key):
    """The value of one trailing-metadata key of a failed call, or None."""
    trailing = error.trailing_metadata() if hasattr(error, "trailing_metadata") else None
    for item in trailing or ():
        if item[0] == key:
            return item[1]
    return None


def from_rpc_error(error):
    """The KerfError for a grpc.RpcError (a generic KerfError for codes without a class)."""
    code = error.code() if hasattr(error, "code") else None
    message = error.details() if hasattr(error, "details") else None
    cls = _BY_CODE.get(code.name if code is not None else "", KerfError)
    if cls is ResourceExhausted:
        return cls(message or str(error), code=code, refusal=_trailer(error, REFUSAL_TRAILER))
    return cls(message or str(error), code=code)
