"""kerf: the Python side of the kerf wire-sawing simulation service.

The client of kerf-server (kerf.client), parametric sweeps (kerf.sweep), fits (kerf.fit) and
plots (kerf.plots). The generated messages (kerf.v1) are found in the build (kerf._proto);
plotting alone needs no build, so their absence is only an error where they are used.

`import kerf` loads neither grpc, numpy nor matplotlib: the client's names (kerf.Client,
kerf.Job, the events) are loaded on first use; the errors, kerf.sweep, kerf.fit and
kerf.plots.service (standard library only until a function is called) at once.
"""
from kerf import _proto

try:
    _proto.install(__path__)
except ImportError:
    pass  # kerf.client raises the explanation when it is imported

from kerf import fit  # noqa: E402
from kerf.errors import (FailedPrecondition, InvalidArgument, JobCancelled, JobFailed,  # noqa: E402
                         JobNotFinished, KerfError, NotFound, ResourceExhausted, SceneError, Unavailable)
# The function shadows its module's name on the package: kerf.sweep(client, ...) is the call.
from kerf.sweep import SweepTable, sweep  # noqa: E402
# So that kerf.plots.service.against_speed(...) works after a bare `import kerf` (stdlib only).
from kerf.plots import service as _plots_service  # noqa: E402

del _plots_service

_FROM_CLIENT = ("Client", "Job", "StateEvent", "ProgressEvent", "SnapshotEvent", "ResultEvent")


def __getattr__(name):
    """kerf.Client and the event classes, importing grpc only when asked for."""
    if name in _FROM_CLIENT:
        from kerf import client

        return getattr(client, name)
    raise AttributeError(f"module 'kerf' has no attribute {name!r}")


__all__ = ["fit", "plots", "sweep", "SweepTable", "KerfError", "InvalidArgument", "SceneError", "NotFound",
           "ResourceExhausted", "FailedPrecondition", "JobNotFinished", "Unavailable", "JobFailed",
           "JobCancelled", *_FROM_CLIENT]
