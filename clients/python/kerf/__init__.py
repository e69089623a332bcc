"""kerf: the Python side of the kerf wire-sawing simulation service.

So far: plots of the engine's reports (kerf.plots). The service client comes later.
"""
