"""Figures of service results, as PNG files: what a researcher looks at after a sweep or a run.

- rate_and_roughness / against_speed / against_pressure: removal rate and Rz against a grid
  axis from a SweepTable (or its CSV), with 95 % error bars, one line per value of any other
  varying grid key;
- surface_position: the mean surface position against time, from run records (HDF5);
- snapshot: the kerf itself (surface pieces, grains, wire) from a record's /snapshots/<k> or
  from a live kerf.SnapshotEvent.

Each writes exactly size x dpi pixels (no tight bounding box, so that the size is the
caller's) and returns the PNG's path. matplotlib (Agg), numpy and h5py are imported inside
the functions, so that importing this module costs nothing.
"""
import json
import math
import pathlib

RATE = ("removal_rate_m_per_s", "removal_rate_ci95_m_per_s", 1e9, "removal rate [nm/s]")
ROUGHNESS = ("rz_m", "rz_ci95_m", 1e6, "Rz [um]")
AXIS_LABELS = {"wire.speed_m_per_s": "wire speed [m/s]", "wire.pressure_pa": "lapping pressure [Pa]",
               "grains.count": "grains", "window.length_um": "window length [um]"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, png, dpi):
    png = pathlib.Path(png)
    fig.savefig(png, dpi=dpi)
    _pyplot().close(fig)
    return png


def _rows(table):
    """A SweepTable, a list of row dicts, or the path of a SweepTable CSV."""
    if isinstance(table, (str, pathlib.Path)):
        from kerf.sweep import SweepTable

        table = SweepTable.from_csv(table)
    return list(table)


def _number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _label(v):
    return f"{v:g}" if isinstance(v, float) else str(v)


def _groups(rows, x):
    """Rows split by the values of the other columns that vary (a second grid axis)."""
    from kerf.sweep import STATS

    others = [k for k in rows[0] if k not in STATS and k != x and k != "seed"
              and len({repr(r.get(k)) for r in rows}) > 1]
    groups = {}
    for r in rows:
        label = ", ".join(f"{k}={_label(r.get(k))}" for k in others)
        groups.setdefault(label, []).append(r)
    return groups


def rate_and_roughness(table, x, png, size=(8.0, 3.5), dpi=100):
    """Two panels, removal rate and Rz against column x, mean +- 95 % interval (a point with
    one replica has no interval and is drawn without a bar)."""
    rows = _rows(table)
    if not rows:
        raise ValueError("rate_and_roughness: the table has no rows")
    if x not in rows[0]:
        raise ValueError(f"rate_and_roughness: no column {x!r}; the table has {', '.join(rows[0])}")
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=size)
    groups = _groups(rows, x)
    for ax, (key, half, scale, ylabel) in zip(axes, (RATE, ROUGHNESS)):
        for label, here in groups.items():
            here = sorted(here, key=lambda r: _number(r[x]))
            xs = [_number(r[x]) for r in here]
            ys = [_number(r.get(key)) * scale for r in here]
            err = [_number(r.get(half)) * scale for r in here]
            ax.errorbar(xs, ys, yerr=[0.0 if math.isnan(e) else e for e in err], marker="o", capsize=3,
                        label=label or None)
        ax.set_xlabel(AXIS_LABELS.get(x, x))
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if len(groups) > 1:
            ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, png, dpi)


def against_speed(table, png, **kw):
    return rate_and_roughness(table, "wire.speed_m_per_s", png, **kw)


def against_pressure(table, png, **kw):
    return rate_and_roughness(table, "wire.pressure_pa", png, **kw)


def surface_position(records, png, labels=None, size=(6.4, 4.0), dpi=100):
    """The mean surface position against simulated time, relative to where it started (the
    cut deepens downwards), one line per record; records: one HDF5 path or several."""
    import h5py

    if isinstance(records, (str, pathlib.Path)):
        records = [records]
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=size)
    for i, record in enumerate(records):
        with h5py.File(record, "r") as f:
            t = f["time_series/t"][()]
            y = f["time_series/surface_position_m"][()]
        label = labels[i] if labels else (pathlib.Path(record).stem if len(records) > 1 else None)
        ax.plot(t * 1e6, (y - y[0]) * 1e9 if len(y) else y, drawstyle="steps-post", label=label)
    ax.set_xlabel("simulated time [us]")
    ax.set_ylabel("mean surface position - start [nm]")
    ax.grid(True, alpha=0.3)
    if len(records) > 1 or labels:
        ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, png, dpi)


def record_snapshot(record, index=-1):
    """Snapshot `index` (in the order written; -1 the last) of an HDF5 run record, with the
    attributes of a kerf.SnapshotEvent (numpy polygons), without needing grpc as that would."""
    import types

    import h5py
    import numpy as np

    with h5py.File(record, "r") as f:
        names = sorted(f["snapshots"], key=int)
        if not names:
            raise ValueError(f"{record}: the record holds no snapshots")
        g = f["snapshots"][names[index]]

        def rings(vertices, offsets):
            v, o = g[vertices][()], g[offsets][()]
            return [np.asarray(v[o[i]:o[i + 1]], dtype=float) for i in range(len(o) - 1)]

        length_m = json.loads(f["scene"].asstr()[()])["window"]["length_um"] * 1e-6
        return types.SimpleNamespace(t=float(g.attrs["t"]),
                                     surface=rings("surface_vertices", "surface_offsets"),
                                     grains=rings("grain_vertices", "grain_offsets"),
                                     wire=np.asarray(g["wire_vertices"][()], dtype=float),
                                     window_length_m=length_m)


def snapshot(source, png, index=-1, size=(8.0, 4.0), dpi=100):
    """The kerf at one instant: the silicon surface's pieces (grey), the grains (orange), the
    wire (blue) and the periodic window's edges (dashed), in um. source: a SnapshotEvent or
    an HDF5 record (then `index` picks /snapshots/<k>)."""
    from matplotlib.collections import PolyCollection

    snap = source if hasattr(source, "grains") else record_snapshot(source, index)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=size)
    length_um = snap.window_length_m * 1e6
    um = lambda polygons: [p * 1e6 for p in polygons if len(p) >= 3]  # noqa: E731

    def periodic(polygons):
        """The window is periodic in x: moving bodies are drawn with their images one window
        to either side, so that a grain on the seam, or the travelling wire, shows whole."""
        return [p + [shift, 0.0] for p in um(polygons) for shift in (-length_um, 0.0, length_um)]

    layers = ((um(snap.surface), "0.75", "0.45"), (periodic(snap.grains), "tab:orange", "saddlebrown"),
              (periodic([snap.wire]), "tab:blue", "tab:blue"))  # no seam line between images
    for polygons, face, edge in layers:
        if polygons:
            ax.add_collection(PolyCollection(polygons, facecolors=face, edgecolors=edge, linewidths=0.5))
    for x in (0.0, length_um):
        ax.axvline(x, color="k", linestyle="--", linewidth=0.8)
    # From the bottom of the surface to a little above the wire's underside: the wire is a
    # thick strip, and drawn whole it would squeeze the gap, where the grains are, flat.
    ys = [p[:, 1] for layer in layers[:2] for p in layer[0]]
    low = min(float(y.min()) for y in ys) if ys else 0.0
    high = max(float(y.max()) for y in ys) if ys else 1.0
    if len(snap.wire):
        high = max(high, float(snap.wire[:, 1].min() * 1e6))
    pad = 0.15 * max(high - low, 1e-3)
    ax.set_xlim(-0.05 * length_um, 1.05 * length_um)
    ax.set_ylim(low - 0.1 * pad, high + pad)
    ax.set_xlabel("x [um]")
    ax.set_ylabel("y [um]")
    ax.set_title(f"t = {snap.t * 1e6:.4g} us, {len(snap.grains)} grains")
    fig.tight_layout()
    return _save(fig, png, dpi)
