"""The figures of the paper's study (Liedke & Kuna 2013, figs. 8-12) from kerf.study's table.

Rates in um/s with their 95 % intervals (on the log scale, so never below zero; a point with no
event shows its upper bound as an open marker); Rz only where it is stationary (filled) and,
open, where the removed depth is still below a few crater depths; the Preston plot with kerf's
line through the origin, its 95 % band, and the paper's kp beside it; the rate against the
speed on log axes with kerf's fitted exponent and the paper's slope 1.
"""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

UM_PER_S = 1e6


def _series(table, name):
    return [r for r in table if r["series"] == name]


def _rate_bars(ax, rows, xs):
    """The rates with their intervals; a point with no event as the open marker of its bound."""
    for x, r in zip(xs, rows):
        rate = r["removal_rate_m_per_s"] * UM_PER_S
        lo, hi = r["removal_rate_ci95_low_m_per_s"] * UM_PER_S, r["removal_rate_ci95_high_m_per_s"] * UM_PER_S
        if rate > 0:
            ax.errorbar([x], [rate], yerr=[[rate - lo], [hi - rate]] if math.isfinite(hi) else None,
                        fmt="o", color="C0", capsize=3)
        elif math.isfinite(hi):
            ax.plot([x], [hi], marker="v", mfc="none", color="C0", linestyle="none")


def _rate_limits(ax, rows):
    """A linear rate axis from 0 to twice the largest rate: an interval of a point with one degree
    of freedom can reach ten times its rate and would flatten every other point; the cut ones
    are said so on the figure."""
    rates = [r["removal_rate_m_per_s"] * UM_PER_S for r in rows if r["removal_rate_m_per_s"] > 0]
    if not rates:
        ax.set_ylim(bottom=0)
        return
    top = 2.0 * max(rates)
    ax.set_ylim(0, top)
    if any(r["removal_rate_ci95_high_m_per_s"] * UM_PER_S > top for r in rows):
        ax.text(0.02, 0.97, "some intervals cut at the top", transform=ax.transAxes, fontsize=6, va="top")


def _save(fig, out, name):
    fig.tight_layout()
    fig.savefig(out / name, dpi=100)
    plt.close(fig)


def _figure():
    return plt.subplots(figsize=(4.5, 3.5))


def speed(table, summary, out):
    """fig9: rr against v on log axes, with kerf's exponent and the paper's slope 1 through kerf's 10 m/s."""
    rows = _series(table, "speed")
    if not rows:
        return
    fig, ax = _figure()
    xs = [float(r["x"]) for r in rows]
    _rate_bars(ax, rows, xs)
    n = summary.get("speed_exponent", math.nan)
    ref = next((r for r in rows if float(r["x"]) == 10.0 and r["removal_rate_m_per_s"] > 0), None)
    if ref is not None:
        v = [min(xs), max(xs)]
        r10 = ref["removal_rate_m_per_s"] * UM_PER_S
        if math.isfinite(n):
            ax.plot(v, [r10 * (x / 10.0) ** n for x in v], color="C0", lw=1,
                    label=f"kerf: v^{n:.2f} +- {summary['speed_exponent_ci95']:.2f}")
        ax.plot(v, [r10 * x / 10.0 for x in v], color="C3", lw=1, ls="--", label="paper: v^1")
        ax.legend(fontsize=7)
    positive = [r for r in rows if r["removal_rate_m_per_s"] > 0]
    if positive:
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel("wire speed [m/s]")
    ax.set_ylabel("removal rate [um/s]")
    ax.grid(True, alpha=0.3, which="both")
    _save(fig, out, "fig9_removal_rate_vs_speed.png")


def pressure(table, summary, out):
    """fig10: rr against p0, with the threshold where the line through the upper points meets zero."""
    rows = _series(table, "pressure")
    if not rows:
        return
    fig, ax = _figure()
    xs = [float(r["x"]) / 1e5 for r in rows]
    _rate_bars(ax, rows, xs)
    threshold = summary.get("pressure_threshold_pa", math.nan)
    if math.isfinite(threshold):
        ax.axvline(threshold / 1e5, color="C3", lw=1, ls=":", label=f"threshold {threshold / 1e5:.2f}e5 Pa")
        ax.legend(fontsize=7)
    ax.set_xlabel("lapping pressure [1e5 Pa]")
    ax.set_ylabel("removal rate [um/s]")
    _rate_limits(ax, rows)
    ax.grid(True, alpha=0.3)
    _save(fig, out, "fig10_removal_rate_vs_pressure.png")


def roughness(table, series, xlabel, scale, name, out):
    """fig11: Rz, filled where stationary, open where not yet."""
    rows = _series(table, series)
    if not rows:
        return
    fig, ax = _figure()
    for r in rows:
        x = float(r["x"]) * scale
        if r["rz_stationary_runs"] > 0 and math.isfinite(r["rz_m"]):
            err = r["rz_ci95_m"] * 1e6 if math.isfinite(r["rz_ci95_m"]) else None
            ax.errorbar([x], [r["rz_m"] * 1e6], yerr=err, fmt="o", color="C0", capsize=3)
    stationary = sum(1 for r in rows if r["rz_stationary_runs"] > 0)
    ax.set_title(f"Rz where stationary ({stationary} of {len(rows)} points)", fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("Rz [um]")
    ax.grid(True, alpha=0.3)
    _save(fig, out, name)


def grit(table, out):
    """fig12: rr for each grit, coarse to fine."""
    rows = _series(table, "grit")
    if not rows:
        return
    fig, ax = _figure()
    xs = list(range(len(rows)))
    _rate_bars(ax, rows, xs)
    ax.set_xticks(xs, [r["x"] for r in rows])
    ax.set_xlabel("grit")
    ax.set_ylabel("removal rate [um/s]")
    _rate_limits(ax, rows)
    ax.grid(True, alpha=0.3)
    _save(fig, out, "fig12_removal_rate_vs_grit.png")


def preston(table, summary, out):
    """rr against p0 v over the speed and pressure series, kerf's kp with its band, the paper's."""
    rows = [r for r in table if r["series"] in ("speed", "pressure")]
    if not rows:
        return
    fig, ax = _figure()
    pv = [float(r["x"]) * 1e5 if r["series"] == "speed" else 10.0 * float(r["x"]) for r in rows]
    _rate_bars(ax, rows, [x / 1e6 for x in pv])
    kp, half = summary.get("preston_m2_per_n", math.nan), summary.get("preston_ci95_m2_per_n", math.nan)
    top = max(pv) / 1e6
    if math.isfinite(kp):
        line = [0.0, top]
        ax.plot(line, [kp * x * 1e6 * UM_PER_S for x in line], color="C0", lw=1,
                label=f"kerf: kp = {kp * 1e12:.0f} um^2/N")
        if math.isfinite(half):
            ax.fill_between(line, [(kp - half) * x * 1e6 * UM_PER_S for x in line],
                            [(kp + half) * x * 1e6 * UM_PER_S for x in line], color="C0", alpha=0.15, lw=0)
    paper = summary.get("paper_preston_um2_per_n", 50.0) * 1e-12
    ax.plot([0.0, top], [0.0, paper * top * 1e6 * UM_PER_S], color="C3", lw=1, ls="--", label="paper: 50 um^2/N")
    ax.legend(fontsize=7)
    ax.set_xlabel("p0 v_wire [MW/m^2]")
    ax.set_ylabel("removal rate [um/s]")
    ax.set_xlim(left=0)
    _rate_limits(ax, rows)
    ax.grid(True, alpha=0.3)
    _save(fig, out, "fig_preston.png")


def draw(table, summary, out):
    """Every figure of the study as PNG files in out."""
    speed(table, summary, out)
    pressure(table, summary, out)
    roughness(table, "speed", "wire speed [m/s]", 1.0, "fig11_rz_vs_speed.png", out)
    roughness(table, "pressure", "lapping pressure [1e5 Pa]", 1e-5, "fig11_rz_vs_pressure.png", out)
    grit(table, out)
    preston(table, summary, out)


def surface_position(record, png):
    """fig8: the mean surface position against time, from a run's HDF5 record."""
    import h5py

    with h5py.File(record, "r") as f:
        t = f["time_series/t"][()]
        y = f["time_series/surface_position_m"][()]
        warmup = float(f["result"].attrs["warmup_s"]) if "warmup_s" in f["result"].attrs else 0.0
    fig, ax = _figure()
    ax.plot(t * 1e6, y * 1e9, drawstyle="steps-post")
    ax.axvline(warmup * 1e6, color="0.5", lw=1, ls=":", label="end of warm-up")
    ax.legend(fontsize=7)
    ax.set_xlabel("time [us]")
    ax.set_ylabel("mean surface position [nm]")
    ax.grid(True, alpha=0.3)
    _save(fig, out=png.parent, name=png.name)
