"""The figures of the paper's study (Liedke & Kuna 2013, figs. 8-12) from kerf.study's table."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _series(table, name):
    return [r for r in table if r["series"] == name]


def _errorbar(ax, rows, key, scale, label):
    xs = list(range(len(rows))) if isinstance(rows[0]["x"], str) else [float(r["x"]) for r in rows]
    ys = [r[key] * scale for r in rows]
    err = [r[key.replace("_m_per_s", "_ci95_m_per_s").replace("rz_m", "rz_ci95_m")] * scale for r in rows]
    err = [0.0 if e != e else e for e in err]  # one replica: no interval
    ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=label)
    if isinstance(rows[0]["x"], str):
        ax.set_xticks(xs, [r["x"] for r in rows])


def draw(table, out):
    """fig9 rr(v), fig10 rr(p), fig11 Rz(v) and Rz(p), fig12 rr(grit), as PNG files in out."""
    figures = [
        ("fig9_removal_rate_vs_speed.png", "speed", "removal_rate_m_per_s", 1e9, "wire speed [m/s]",
         "removal rate [nm/s]"),
        ("fig10_removal_rate_vs_pressure.png", "pressure", "removal_rate_m_per_s", 1e9, "pressure [Pa]",
         "removal rate [nm/s]"),
        ("fig11_rz_vs_speed.png", "speed", "rz_m", 1e6, "wire speed [m/s]", "Rz [um]"),
        ("fig11_rz_vs_pressure.png", "pressure", "rz_m", 1e6, "pressure [Pa]", "Rz [um]"),
        ("fig12_removal_rate_vs_grit.png", "grit", "removal_rate_m_per_s", 1e9, "grit", "removal rate [nm/s]"),
    ]
    for name, series, key, scale, xlabel, ylabel in figures:
        rows = _series(table, series)
        if not rows:
            continue
        fig, ax = plt.subplots(figsize=(4.5, 3.5))
        _errorbar(ax, rows, key, scale, "kerf")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(out / name, dpi=100)
        plt.close(fig)


def surface_position(record, png):
    """fig8: the mean surface position against time, from a run's HDF5 record."""
    import h5py

    with h5py.File(record, "r") as f:
        t = f["time_series/t"][()]
        y = f["time_series/surface_position_m"][()]
    fig, ax = plt.subplots(figsize=(4.5, 3.5))
    ax.plot(t * 1e6, y * 1e9, drawstyle="steps-post")
    ax.set_xlabel("time [us]")
    ax.set_ylabel("mean surface position [nm]")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)
