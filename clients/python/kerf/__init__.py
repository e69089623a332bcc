"""kerf: the Python side of the kerf wire-sawing simulation service.

The client of kerf-server (kerf.client), parametric sweeps (kerf.sweep), fits (kerf.fit) and
plots (kerf.plots). The generated messages (kerf.v1) are found in the build (kerf._proto);
plotting alone needs no build, so their absence is only an error where they are used.
"""
from kerf import _proto

try:
    _proto.install(__path__)
except ImportError:
    pass  # kerf.client raises the explanation when it is imported
