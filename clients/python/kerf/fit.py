"""The statistics of a study: means over replicas with Student-t intervals, and the Preston fit.

Replica counts are small (2-5 seeds a point), so intervals use Student's t, not the normal
quantile, from kerf's one table of it, student_t_975.json (kerf.study and kerf.sweep use it).
Standard library only: a table of a few hundred runs needs no numpy.
"""
import dataclasses
import json
import math
import pathlib
import statistics


def _student_t_table():
    """kerf's one table of Student t quantiles (student_t_975.json beside this file; the engine
    and the dashboard read the same file): ([1/dof...], [t...], the normal quantile)."""
    table = json.loads(pathlib.Path(__file__).with_name("student_t_975.json").read_text())
    return [1.0 / d for d in table["dof"]], table["t"], table["normal"]


_INVERSE_DOF, _T975, _NORMAL975 = _student_t_table()


def t975(dof):
    """Student t 97.5 % quantile (two-sided 95 %) for dof degrees of freedom; NaN below 1.
    At a tabulated dof the table's value; between entries and beyond the last, linear in 1/dof
    towards the normal quantile at 1/dof = 0 (as the engine's student_t_975 does)."""
    if not dof >= 1:
        return math.nan
    x = 1.0 / dof
    for i, xi in enumerate(_INVERSE_DOF):
        if xi == x:
            return _T975[i]
        if xi < x:
            x0, x1 = _INVERSE_DOF[i - 1], xi
            return _T975[i] + (x - x1) / (x0 - x1) * (_T975[i - 1] - _T975[i])
    return _NORMAL975 + x / _INVERSE_DOF[-1] * (_T975[-1] - _NORMAL975)


def mean_ci95(values):
    """(mean, half-width of its 95 % interval); the half-width is NaN for a single value."""
    values = list(values)
    n = len(values)
    if n == 0:
        return math.nan, math.nan
    mean = statistics.fmean(values)
    half = t975(n - 1) * statistics.stdev(values) / math.sqrt(n) if n > 1 else math.nan
    return mean, half


def through_origin(x, y):
    """Unweighted least squares of y = k x: (k, half-width of its 95 % interval). The interval
    is t975(n-1) times the slope's standard error sqrt(s^2 / sum x^2); NaN for one point."""
    x, y = list(map(float, x)), list(map(float, y))
    if len(x) != len(y) or not x:
        raise ValueError("through_origin needs as many y as x, at least one")
    sxx = sum(xi * xi for xi in x)
    if sxx == 0.0:
        raise ValueError("through_origin: every x is 0, the slope is undetermined")
    k = sum(xi * yi for xi, yi in zip(x, y)) / sxx
    dof = len(x) - 1
    if dof < 1:
        return k, math.nan
    s2 = sum((yi - k * xi) ** 2 for xi, yi in zip(x, y)) / dof
    return k, t975(dof) * math.sqrt(s2 / sxx)


def weighted_line(points):
    """Weighted least squares of v = a + b u over (u, v, w) points: (b, sxx, chi2), with sxx the
    weighted spread of u about its mean and chi2 the weighted sum of squared residuals; the
    callers make the slope's interval from them with their own error model. NaN slope when
    the points have no spread in u."""
    sw = sum(w for _, _, w in points)
    mu = sum(w * u for u, _, w in points) / sw
    mv = sum(w * v for _, v, w in points) / sw
    sxx = sum(w * (u - mu) ** 2 for u, _, w in points)
    if sxx <= 0:
        return math.nan, sxx, math.nan
    b = sum(w * (u - mu) * (v - mv) for u, v, w in points) / sxx
    chi2 = sum(w * (v - mv - b * (u - mu)) ** 2 for u, v, w in points)
    return b, sxx, chi2


@dataclasses.dataclass
class PrestonFit:
    """kp of rr = kp p0 v_wire (m^2/N) and the half-width of its 95 % interval."""
    kp_m2_per_n: float
    ci95_m2_per_n: float
    points: int

    @property
    def interval(self):
        return self.kp_m2_per_n - self.ci95_m2_per_n, self.kp_m2_per_n + self.ci95_m2_per_n

    def __str__(self):
        return f"kp = {self.kp_m2_per_n * 1e12:.4g} +- {self.ci95_m2_per_n * 1e12:.2g} um^2/N (95 %, {self.points} points)"


def preston(rows, rate="removal_rate_m_per_s"):
    """Fits rr = kp * p0 * v through the origin over the rows, each weighted EQUALLY.

    rows: a SweepTable (one row per grid point, rr the mean over its replicas) or any iterable
    of mappings with `wire.pressure_pa`, `wire.speed_m_per_s` and `rate`. Unweighted on purpose:
    the replica spread of a point, from 2-5 seeds, is too noisy to weight by, and a point
    without removal has no spread at all (infinite weight). With equal replica counts the
    estimate equals the fit over every run. The interval comes from the scatter about the
    line, so it also covers how far the runs are from Preston's law."""
    rows = [r for r in rows if r.get(rate) is not None and not math.isnan(r[rate])]
    x = [float(r["wire.pressure_pa"]) * float(r["wire.speed_m_per_s"]) for r in rows]
    kp, half = through_origin(x, [r[rate] for r in rows])
    return PrestonFit(kp, half, len(rows))
