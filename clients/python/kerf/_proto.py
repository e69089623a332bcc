"""Where the generated messages and gRPC stubs are: the build writes them to <build>/python
(proto/CMakeLists.txt), never into the source tree. This module adds that folder to the
package path, so that `from kerf.v1 import service_pb2` works.

It looks, in order, at $KERF_PROTO_PYTHON (a folder holding kerf/v1/*_pb2.py), then beside
the package itself (where `cmake --install` puts them), then at build/release/python and
build/ci/python of this checkout, then any build/*/python.
"""
import glob
import os

_REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def _candidates():
    given = os.environ.get("KERF_PROTO_PYTHON")
    if given:
        yield given
    yield os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))  # installed: kerf/v1 inside
    for preset in ("release", "ci"):
        yield os.path.join(_REPO, "build", preset, "python")
    yield from sorted(glob.glob(os.path.join(_REPO, "build", "*", "python")))


def generated_dir():
    for folder in _candidates():
        if os.path.exists(os.path.join(folder, "kerf", "v1", "service_pb2.py")):
            return folder
    raise ImportError(
        "kerf: the generated gRPC stubs were not found; build the project "
        "(cmake --preset release && cmake --build --preset release) or set KERF_PROTO_PYTHON "
        "to the build's python folder")


def install(package_path):
    """Adds <generated>/kerf to the kerf package's __path__."""
    folder = os.path.join(generated_dir(), "kerf")
    if folder not in package_path:
        package_path.append(folder)
