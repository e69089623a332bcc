// kerf's web dashboard: the server's jobs, and one job followed live (state, progress, the
// running removal rate and its curve against time, and the kerf itself from its surface
// snapshots), and the lab's result database. On a server with tokens it asks for one to sign in;
// a submit token (or a server without tokens) submits jobs and cancels its own. The API is the
// gateway's (server/http/gateway.h).
//
// The functions above the DOM part are pure, exported, and tested under Node
// (tests/web/dashboard.test.mjs); the DOM part runs only in a browser.

export const FINISHED = ["SUCCEEDED", "FAILED", "CANCELLED"];

// protobuf's JSON writes 64-bit integers as strings.
export function int64(value) {
  return typeof value === "string" ? Number(value) : value ?? 0;
}

// The fraction of the simulated time done, in [0, 1] (0 without a target).
export function progressFraction(progress) {
  if (!progress || !(progress.target_sim_time_s > 0)) return 0;
  return Math.min(1, Math.max(0, progress.sim_time_s / progress.target_sim_time_s));
}

const PREFIXES = [[1e-15, "f"], [1e-12, "p"], [1e-9, "n"], [1e-6, "\u00b5"], [1e-3, "m"], [1, ""], [1e3, "k"],
  [1e6, "M"], [1e9, "G"]];

// A value in SI with a prefix and three significant digits: 1.23e-9 m/s is "1.23 nm/s".
export function si(value, unit) {
  if (value === null || value === undefined || Number.isNaN(value)) return "\u2013";
  if (value === 0) return `0 ${unit}`;
  const magnitude = Math.abs(value);
  let [scale, prefix] = PREFIXES[0];
  for (const [s, p] of PREFIXES) if (magnitude >= s) [scale, prefix] = [s, p];
  return `${Number((value / scale).toPrecision(3))} ${prefix}${unit}`;
}

// A removal rate and its standard error, "1.23 \u00b1 0.04 nm/s" (the error only once there is one).
export function rateWithError(rate, stderr) {
  if (!(stderr > 0)) return si(rate, "m/s");
  const text = si(rate, "m/s");
  const unit = text.slice(text.indexOf(" ") + 1);
  const scale = rate / Number(text.slice(0, text.indexOf(" ")));
  return `${text.slice(0, text.indexOf(" "))} \u00b1 ${Number((stderr / scale).toPrecision(2))} ${unit}`;
}

// The table row of a job: the cells, in the order of index.html's header.
export function jobCells(job) {
  const scene = job.scene ?? {};
  const fraction = progressFraction(jobProgress(job));
  const labels = Object.entries(job.labels ?? {}).map(([k, v]) => `${k}=${v}`).join(" ");
  const submitted = job.submitted_unix_s > 0 ? new Date(job.submitted_unix_s * 1000).toISOString().slice(0, 19).replace("T", " ") : "";
  return [job.job_id, job.cached ? `${job.state} (cached)` : job.state, `${Math.round(100 * fraction)} %`,
    scene.grains?.grit ?? "", si(scene.wire?.speed_m_per_s, "m/s"), si(scene.wire?.pressure_pa, "Pa"), labels, submitted,
    job.worker ?? ""];
}

// A job's progress; before its first, none done of the scene's simulated time (protobuf's
// JSON leaves an unset message out).
export function jobProgress(job) {
  return job.progress ?? {sim_time_s: 0, target_sim_time_s: job.scene?.run?.sim_time_s ?? 0};
}

// The figures shown for a job, as [name, text] pairs, from its latest progress.
export function progressFigures(progress) {
  if (!progress) return [];
  return [
    ["simulated", `${si(progress.sim_time_s, "s")} of ${si(progress.target_sim_time_s, "s")}`],
    ["steps", int64(progress.steps).toLocaleString("en")],
    ["removal events", int64(progress.removal_events).toLocaleString("en")],
    ["removal rate", rateWithError(progress.removal_rate_m_per_s, progress.removal_rate_stderr_m_per_s)],
    ["energy residual", Number(progress.energy_relative_residual ?? 0).toExponential(2)],
    ["wall time", si(progress.wall_s, "s")],
  ];
}

// The figures of a finished run, as [name, text] pairs, from its result.
export function resultFigures(result) {
  return [
    ["removal rate", rateWithError(result.removal_rate_m_per_s, result.removal_rate_stderr_m_per_s)],
    ["roughness Rz", si(result.rz_m, "m")],
    ["Preston coefficient", `${result.preston_m2_per_n ? Number(result.preston_m2_per_n).toPrecision(3) : 0} m\u00b2/N`],
    ["simulated", si(result.sim_time_s, "s")],
    ["steps", int64(result.steps).toLocaleString("en")],
    ["removal events", int64(result.removal_events).toLocaleString("en")],
    ["wall time", si(result.wall_s, "s")],
    ["state digest", result.state_digest ?? ""],
  ];
}

// The vertices of a snapshot polygon ({x: [...], y: [...]}, m) as [x, y] pairs in um.
function micrometres(polygon) {
  const xs = polygon?.x ?? [], ys = polygon?.y ?? [];
  return xs.map((x, k) => [x * 1e6, ys[k] * 1e6]);
}

// What the kerf view draws of a snapshot, in um: the surface pieces, the grains and the wire
// (moving bodies with their images one window to either side, since the window is periodic
// in x), the window's two edges, and the box to frame: from the bottom of the surface to a
// little above the wire's underside (the wire is a thick strip that would squeeze the gap,
// where the grains are, flat).
export function kerfScene(snapshot) {
  const length = (snapshot.window_length_m ?? 0) * 1e6;
  const shifted = (polygons) => polygons.flatMap((p) => [-length, 0, length].map((dx) => p.map(([x, y]) => [x + dx, y])));
  const surface = (snapshot.surface ?? []).map(micrometres).filter((p) => p.length >= 3);
  const grains = shifted((snapshot.grains ?? []).map(micrometres).filter((p) => p.length >= 3));
  const wire = micrometres(snapshot.wire);
  const wires = wire.length >= 3 ? shifted([wire]) : [];
  const ys = [...surface, ...grains].flat().map(([, y]) => y);
  let low = ys.length ? Math.min(...ys) : 0;
  let high = ys.length ? Math.max(...ys) : 1;
  if (wire.length) high = Math.max(high, Math.min(...wire.map(([, y]) => y)));
  const pad = 0.15 * Math.max(high - low, 1e-3);
  return {
    layers: [["surface", surface], ["grain", grains], ["wire", wires]],
    seams: [0, length],
    box: {x0: -0.05 * length, x1: 1.05 * length, y0: low - 0.1 * pad, y1: high + pad},
    t: snapshot.t ?? 0,
    grains: (snapshot.grains ?? []).length,
  };
}

// An SVG path of a polygon, mapped from the box to a width x height picture (y up).
export function polygonPath(points, box, width, height) {
  const sx = width / (box.x1 - box.x0), sy = height / (box.y1 - box.y0);
  return points.map(([x, y], k) => `${k ? "L" : "M"}${((x - box.x0) * sx).toFixed(1)} ${((box.y1 - y) * sy).toFixed(1)}`)
    .join(" ") + " Z";
}

// Tick values at 1, 2 or 5 times a power of ten, about `count` of them, from at or below lo to
// at or above hi (the axis then spans the first to the last). An empty range (hi <= lo) is
// widened upwards by |lo|, or by 1 when lo is 0.
export function niceTicks(lo, hi, count = 5) {
  if (!(hi > lo)) hi = lo + (Math.abs(lo) || 1);
  const raw = (hi - lo) / count;
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((candidate) => candidate >= raw * (1 - 1e-12));
  const ticks = [];
  for (let k = Math.floor(lo / step + 1e-9); ; ++k) {
    const value = Number((k * step).toPrecision(12));  // 0.30000000000000004 is 0.3
    ticks.push(value);
    if (value >= hi * (1 - Math.sign(hi) * 1e-12)) break;
  }
  return ticks;
}

// The plot area of a width x height chart inside `margin`, and the maps of data x and y (the
// box) to it, y up.
function plotMapping(box, width, height, margin) {
  const plot = {left: margin.left, top: margin.top, width: width - margin.left - margin.right,
    height: height - margin.top - margin.bottom};
  const px = (x) => plot.left + ((x - box.x0) / (box.x1 - box.x0)) * plot.width;
  const py = (y) => plot.top + ((box.y1 - y) / (box.y1 - box.y0)) * plot.height;
  return {plot, px, py};
}

// The removal rate of the time-series JSON (/api/jobs/ID/time_series) as [{t, rate, stderr}]
// (s, m/s); a rate not yet defined (null) is NaN.
export function samplesFromTimeSeries(series) {
  const rates = series.removal_rate_m_per_s ?? [], errors = series.removal_rate_stderr_m_per_s ?? [];
  return (series.t ?? []).map((t, k) => ({t, rate: rates[k] ?? NaN, stderr: errors[k] ?? 0}));
}

export function sampleFromProgress(progress) {
  return {t: progress.sim_time_s ?? 0, rate: progress.removal_rate_m_per_s ?? 0,
    stderr: progress.removal_rate_stderr_m_per_s ?? 0};
}

// The live curve grown by one progress sample: only later times are added (a stream replays
// the last progress), and past `most` samples every other one is dropped, the first and the
// newest kept, so that a long run's curve stays a bounded drawing.
export function appendSample(samples, sample, most = 2000) {
  if (samples.length && !(sample.t > samples.at(-1).t)) return samples;
  const grown = [...samples, sample];
  if (grown.length <= most) return grown;
  return grown.filter((_, k) => k % 2 === 0 || k === grown.length - 1);
}

// What the chart of a removal-rate curve draws, in a width x height picture inside `margin`:
// the rate's line, the band of rate ± its standard error (where there is one), and the ticks
// of both axes with their labels. The rate axis takes in 0, every rate and both edges of the
// band. Null when no sample has a rate.
export function rateChart(samples, width, height, margin = {left: 80, right: 30, top: 12, bottom: 34}) {
  const points = samples.filter((s) => Number.isFinite(s.t) && Number.isFinite(s.rate));
  if (points.length === 0) return null;
  const errorOf = (s) => (Number.isFinite(s.stderr) && s.stderr > 0 ? s.stderr : 0);
  // Time from 0 to the last sample exactly (a run ends a step past its target, and an axis to the
  // next nice tick would leave a blank stretch); the rate axis out to nice ticks.
  const tEnd = Math.max(...points.map((s) => s.t));
  const xTicks = niceTicks(0, tEnd).filter((v) => !(tEnd > 0) || v <= tEnd * (1 + 1e-9));
  const rateLow = Math.min(0, ...points.map((s) => s.rate - errorOf(s)));
  const rateHigh = Math.max(0, ...points.map((s) => s.rate + errorOf(s)));
  // A run that has removed nothing is drawn on a 1 nm/s axis (a rate's scale), not on 1 m/s.
  const yTicks = niceTicks(rateLow, rateHigh > rateLow ? rateHigh : rateLow + 1e-9, 4);
  const box = {x0: 0, x1: tEnd > 0 ? tEnd : xTicks.at(-1), y0: yTicks[0], y1: yTicks.at(-1)};
  const {plot, px, py} = plotMapping(box, width, height, margin);
  const path = (pairs) => pairs.map(([x, y], k) => `${k ? "L" : "M"}${x.toFixed(2)} ${y.toFixed(2)}`).join(" ");
  const banded = points.filter((s) => errorOf(s) > 0);
  const band = banded.length < 2 ? "" : path([...banded.map((s) => [px(s.t), py(s.rate + s.stderr)]),
    ...[...banded].reverse().map((s) => [px(s.t), py(s.rate - s.stderr)])]) + " Z";
  return {
    line: path(points.map((s) => [px(s.t), py(s.rate)])),
    band,
    xTicks: xTicks.map((v) => ({at: px(v), label: si(v, "s")})),
    yTicks: yTicks.map((v) => ({at: py(v), label: si(v, "m/s")})),
    box, plot, points: points.length, removed: rateHigh > 0 || rateLow < 0,
  };
}

// What the results chart can put on its axes: key, label, unit, the value of a result row
// (QueryResults' ResultRow as JSON), and for y the standard error when there is one.
export const RESULT_X = [
  ["pv", "pressure \u00d7 wire speed", "Pa\u00b7m/s", (r) => r.scene?.wire?.pressure_pa * r.scene?.wire?.speed_m_per_s],
  ["wire.speed_m_per_s", "wire speed", "m/s", (r) => r.scene?.wire?.speed_m_per_s],
  ["wire.pressure_pa", "pressure", "Pa", (r) => r.scene?.wire?.pressure_pa],
  ["grains.count", "grains", "", (r) => r.scene?.grains?.count],
  ["slurry.viscosity_pa_s", "slurry viscosity", "Pa\u00b7s", (r) => r.scene?.slurry?.viscosity_pa_s],
];
export const RESULT_Y = [
  ["removal_rate_m_per_s", "removal rate", "m/s", (r) => r.result?.removal_rate_m_per_s,
    (r) => r.result?.removal_rate_stderr_m_per_s],
  ["rz_m", "roughness Rz", "m", (r) => r.result?.rz_m],
  ["preston_m2_per_n", "Preston coefficient", "m\u00b2/N", (r) => r.result?.preston_m2_per_n],
  ["removal_events", "removal events", "", (r) => int64(r.result?.removal_events)],
];

// The points of the results chart: one a row whose x and y are numbers, with its standard
// error (0 when the metric has none), grit and job.
export function resultPoints(rows, xKey, yKey) {
  const [, , , xOf] = RESULT_X.find(([key]) => key === xKey);
  const [, , , yOf, errorOf] = RESULT_Y.find(([key]) => key === yKey);
  return rows.map((row) => ({x: xOf(row), y: yOf(row), err: errorOf ? errorOf(row) ?? 0 : 0,
    grit: row.scene?.grains?.grit ?? "", job_id: row.job_id}))
    .filter((p) => Number.isFinite(p.x) && Number.isFinite(p.y));
}

// Student t 97.5 % quantiles from kerf's one table (student_t_975.json, served beside this
// module; the engine and kerf.fit read the same file), looked up as kerf.fit.t975 does: the
// table's value at a tabulated dof, between entries and beyond the last linear in 1/dof
// towards the normal quantile at 1/dof = 0. Under Node (the unit tests) the file is read
// from disk, where fetch cannot go.
const T975_URL = new URL("./student_t_975.json", import.meta.url);
const T975 = T975_URL.protocol === "file:"
  ? JSON.parse((await import("node:fs")).readFileSync(T975_URL, "utf8"))
  : await (await fetch(T975_URL)).json();
const INVERSE_DOF = T975.dof.map((d) => 1 / d);
export function t975(dof) {
  if (!(dof >= 1)) return NaN;
  const x = 1 / dof;
  for (let i = 0; i < INVERSE_DOF.length; i++) {
    const xi = INVERSE_DOF[i];
    if (xi === x) return T975.t[i];
    if (xi < x) {
      const x0 = INVERSE_DOF[i - 1];
      return T975.t[i] + (x - xi) / (x0 - xi) * (T975.t[i - 1] - T975.t[i]);
    }
  }
  return T975.normal + x / INVERSE_DOF.at(-1) * (T975.t.at(-1) - T975.normal);
}

// Unweighted least squares of y = k x, kerf.fit.through_origin: the slope and the half-width
// of its 95 % interval (NaN for one point); null when every x is 0.
export function throughOrigin(xs, ys) {
  const sxx = xs.reduce((sum, x) => sum + x * x, 0);
  if (!(sxx > 0)) return null;
  const k = xs.reduce((sum, x, i) => sum + x * ys[i], 0) / sxx;
  const dof = xs.length - 1;
  if (dof < 1) return {k, half: NaN};
  const s2 = xs.reduce((sum, x, i) => sum + (ys[i] - k * x) ** 2, 0) / dof;
  return {k, half: t975(dof) * Math.sqrt(s2 / sxx)};
}

// What the results chart draws, in a width x height picture inside `margin`: a dot and its
// error bar (\u00b1 one standard error) a point, both axes from 0 (or below, for a negative
// value) to a nice tick above the largest, and the line y = k x when a slope is given.
export function scatterChart(points, width, height, slope = null, margin = {left: 80, right: 50, top: 12, bottom: 34}) {
  if (points.length === 0) return null;
  const xTicks = niceTicks(Math.min(0, ...points.map((p) => p.x)), Math.max(0, ...points.map((p) => p.x)));
  const yLow = Math.min(0, ...points.map((p) => p.y - p.err)), yHigh = Math.max(0, ...points.map((p) => p.y + p.err));
  const yTicks = niceTicks(yLow, yHigh, 4);
  const box = {x0: xTicks[0], x1: xTicks.at(-1), y0: yTicks[0], y1: yTicks.at(-1)};
  const {plot, px, py} = plotMapping(box, width, height, margin);
  let line = "";
  if (slope !== null && Number.isFinite(slope)) {
    // From the origin to where y = k x leaves the box (at its right edge or its top).
    const xEnd = slope > 0 ? Math.min(box.x1, box.y1 / slope) : slope < 0 ? Math.min(box.x1, box.y0 / slope) : box.x1;
    line = `M${px(0).toFixed(2)} ${py(0).toFixed(2)} L${px(xEnd).toFixed(2)} ${py(slope * xEnd).toFixed(2)}`;
  }
  return {
    dots: points.map((p) => ({cx: px(p.x), cy: py(p.y), top: py(p.y + p.err), bottom: py(p.y - p.err),
      grit: p.grit, job_id: p.job_id})),
    xTicks: xTicks.map((v) => ({at: px(v), value: v})),
    yTicks: yTicks.map((v) => ({at: py(v), value: v})),
    box, plot, line,
  };
}

// --- signing in, submitting and cancelling -------------------------------------------------

// The lines of a key=value textarea as [key, value] pairs. Blank lines are skipped and spaces
// around a line and its '=' dropped; a line splits at its first '=', so that a value may hold
// one. `what` names the field in an error ("override", "label"), which gives the line's
// number and text, for a user to find it.
export function keyValueLines(text, what) {
  const pairs = [];
  (text ?? "").split("\n").forEach((raw, k) => {
    const line = raw.trim();
    if (!line) return;
    const eq = line.indexOf("=");
    if (eq < 0) throw new Error(`${what} line ${k + 1} "${line}" has no '=': write key=value`);
    const key = line.slice(0, eq).trim();
    if (!key) throw new Error(`${what} line ${k + 1} "${line}" has no key before its '='`);
    pairs.push([key, line.slice(eq + 1).trim()]);
  });
  return pairs;
}

// The overrides textarea as POST /api/jobs's ["key=value", ...] (the server checks each key
// and value, and names the one it refuses).
export function parseOverrides(text) {
  return keyValueLines(text, "override").map(([key, value]) => `${key}=${value}`);
}

// The labels textarea as POST /api/jobs's {key: value}. A key given twice is refused: one of
// the two would be dropped without a word.
export function parseLabels(text) {
  const labels = new Map();
  for (const [key, value] of keyValueLines(text, "label")) {
    if (labels.has(key)) throw new Error(`label "${key}" is given twice`);
    labels.set(key, value);
  }
  return Object.fromEntries(labels);
}

// The body of POST /api/jobs from the submit form: a built-in scene's name, and the two
// textareas.
export function submitBody(scene, overridesText, labelsText) {
  return {scene, overrides: parseOverrides(overridesText), labels: parseLabels(labelsText)};
}

// Whether the viewer (GET /api/session's answer) may submit: on a server without tokens, or
// signed in with a submit token.
export function maySubmit(viewer) {
  return Boolean(viewer && (viewer.open || viewer.role === "submit"));
}

// Whether the viewer may cancel a job, as the server decides (Caller::may_cancel_job_of), so
// that the page offers no button the server would refuse: only a queued or running job; any
// on a server without tokens; with a submit token its own, and one without an owner
// (submitted while the server had no tokens).
export function mayCancel(job, viewer) {
  if (!job || !["QUEUED", "RUNNING"].includes(job.state) || !viewer) return false;
  if (viewer.open) return true;
  return viewer.role === "submit" && (!job.owner || job.owner === viewer.name);
}

// What a refused request says: the server's {"error"} as it wrote it (it names the field,
// the value and the range), else the status.
export function refusalText(status, body) {
  return typeof body?.error === "string" && body.error ? body.error : `the server answered ${status}`;
}

// --- the page (browser only) --------------------------------------------------------------

const WIDTH = 1000, SVG = "http://www.w3.org/2000/svg";

function element(tag, attributes = {}, text = "") {
  const e = ["svg", "path", "line", "text", "g", "circle", "title"].includes(tag) ? document.createElementNS(SVG, tag) : document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function drawKerf(snapshot) {
  const view = document.getElementById("kerf-view");
  const scene = kerfScene(snapshot);
  // One scale for x and y: grains keep their shapes, and the picture is as tall as the gap.
  const height = (WIDTH * (scene.box.y1 - scene.box.y0)) / (scene.box.x1 - scene.box.x0);
  view.setAttribute("viewBox", `0 0 ${WIDTH} ${height.toFixed(1)}`);
  view.replaceChildren();
  for (const [kind, polygons] of scene.layers) {
    for (const p of polygons) view.append(element("path", {class: kind, d: polygonPath(p, scene.box, WIDTH, height)}));
  }
  for (const x of scene.seams) {
    const sx = ((x - scene.box.x0) * WIDTH) / (scene.box.x1 - scene.box.x0);
    view.append(element("line", {class: "seam", x1: sx, x2: sx, y1: 0, y2: height}));
  }
  document.getElementById("kerf-caption").textContent = `t = ${si(scene.t, "s")}, ${scene.grains} grains; ` +
    `window ${scene.seams[1].toPrecision(3)} \u00b5m wide (dashed), ${(scene.box.y1 - scene.box.y0).toPrecision(3)} \u00b5m shown ` +
    "from the silicon (grey) to the wire (blue)";
  document.getElementById("snapshot-note").hidden = true;
}

// A chart's grid and tick labels: ticks are {at, label}, `at` in the picture's units.
function axes(plot, xTicks, yTicks) {
  const group = element("g", {class: "axes"});
  for (const tick of xTicks) {
    group.append(element("line", {class: "grid", x1: tick.at, x2: tick.at, y1: plot.top, y2: plot.top + plot.height}),
      element("text", {x: tick.at, y: plot.top + plot.height + 20, "text-anchor": "middle"}, tick.label));
  }
  for (const tick of yTicks) {
    group.append(element("line", {class: "grid", x1: plot.left, x2: plot.left + plot.width, y1: tick.at, y2: tick.at}),
      element("text", {x: plot.left - 8, y: tick.at + 4, "text-anchor": "end"}, tick.label));
  }
  return group;
}

const CHART_HEIGHT = 260;

// Draws the removal-rate curve; `source` says where it came from ("live": the progress
// events; "record": the run record) and is left on the chart for a reader and the tests.
function drawRate(samples, source) {
  const chart = rateChart(samples, WIDTH, CHART_HEIGHT);
  const view = document.getElementById("rate-chart");
  document.getElementById("rate-figure").hidden = !chart;
  if (!chart) return;
  const {plot, box} = chart;
  view.replaceChildren(axes(plot, chart.xTicks, chart.yTicks), element("path", {class: "band", d: chart.band}), element("path", {class: "rate", d: chart.line}));
  Object.assign(view.dataset, {source, points: chart.points, rateLow: box.y0, rateHigh: box.y1,
    plotTop: plot.top, plotHeight: plot.height});
  document.getElementById("rate-caption").textContent = "removal rate so far against simulated time, " +
    `\u00b1 its standard error shaded; ${source === "record" ? "from the run record" : "live, from the progress"}, ` +
    `${chart.points} points${chart.removed ? "" : "; no material removed (yet)"}`;
}

// Who views the page: GET /api/session's {name, role, open}; null while signed out (then
// nothing of the API but the sign-in is asked).
let viewer = null;

// An API request. A 401 means the sign-in is needed (none yet, or the session has ended):
// the sign-in form comes back, and the caller's request fails.
async function api(path, options) {
  const answer = await fetch(path, options);
  if (answer.status === 401) {
    signedOut(refusalText(401, await answer.json().catch(() => null)));
    throw new Error("not signed in");
  }
  return answer;
}

// The server's words for a refused answer.
async function refusal(answer) {
  return refusalText(answer.status, await answer.json().catch(() => null));
}

function showError(id, text) {
  const error = document.getElementById(id);
  error.textContent = text;
  error.hidden = !text;
}

let followed = null;  // the job followed: {id, source (its EventSource), result (once it came), samples}
let recordRequests = 0;  // a slider dragged fast asks many; only the newest answer is drawn

function showJob(job) {
  document.getElementById("job-state").textContent = job.cached ? `${job.state} (cached)` : job.state;
  document.getElementById("job-state").className = `state ${job.state}`;
  const error = document.getElementById("job-error");
  error.hidden = !job.error;
  error.textContent = job.error ?? "";
  showProgress(jobProgress(job));
  document.getElementById("job-cancel").hidden = !mayCancel(job, viewer);
  // The table is refreshed every two seconds; the followed job's row follows its stream.
  const row = document.querySelector(`#jobs tr[data-job="${CSS.escape(job.job_id)}"]`);
  if (row) {
    jobCells(job).forEach((text, k) => { row.cells[k].textContent = text; });
    row.lastElementChild.replaceWith(actionCell(job));
  }
}

// The last cell of a job's row: a cancel button when the viewer may cancel it.
function actionCell(job) {
  const cell = element("td");
  if (mayCancel(job, viewer)) {
    const button = element("button", {type: "button", class: "cancel"}, "cancel");
    button.addEventListener("click", (e) => {
      e.stopPropagation();  // the row's click follows the job; this one only cancels it
      cancel(job.job_id, "cancel-error");
    });
    cell.append(button);
  }
  return cell;
}

// Cancels a job; a refusal is shown in element `errorId`.
async function cancel(id, errorId) {
  let answer;
  try {
    answer = await api(`/api/jobs/${encodeURIComponent(id)}/cancel`, {method: "POST"});
  } catch (e) {
    if (viewer) showError(errorId, `cannot cancel ${id}: ${e.message}`);
    return;
  }
  if (!answer.ok) {
    showError(errorId, `cannot cancel ${id}: ${await refusal(answer)}`);
    return;
  }
  showError(errorId, "");
  const job = await answer.json();
  if (followed?.id === id) showJob(job);
  refreshJobs();
}

function showFigures(figures) {
  document.getElementById("job-figures").replaceChildren(
    ...figures.flatMap(([name, text]) => [element("dt", {}, name), element("dd", {}, text)]));
}

function showProgress(progress) {
  document.getElementById("job-progress-bar").style.width = `${100 * progressFraction(progress)}%`;
  if (!followed?.result) showFigures(progressFigures(progress));
}

function showResult(result) {
  followed.result = result;
  document.getElementById("job-progress-bar").style.width = "100%";
  showFigures(resultFigures(result));
}

function follow(id) {
  if (followed?.source) followed.source.close();
  document.getElementById("job-section").hidden = false;
  document.getElementById("job-id").textContent = id;
  document.getElementById("kerf-view").replaceChildren();
  document.getElementById("kerf-caption").textContent = "";
  document.getElementById("job-error").hidden = true;
  document.getElementById("record-controls").hidden = true;
  document.getElementById("rate-figure").hidden = true;
  document.getElementById("job-state").textContent = "";
  document.getElementById("job-cancel").hidden = true;
  showError("job-cancel-error", "");
  showFigures([]);
  document.getElementById("snapshot-note").hidden = false;
  const source = new EventSource(`/api/jobs/${encodeURIComponent(id)}/events`);
  followed = {id, source, result: null, samples: []};
  const on = (name, show) => source.addEventListener(name, (e) => { if (followed?.source === source) show(JSON.parse(e.data)); });
  on("job", showJob);
  on("progress", (progress) => {
    showProgress(progress);
    if (followed.result) return;  // a finished job's last progress: its record draws the curve
    followed.samples = appendSample(followed.samples, sampleFromProgress(progress));
    drawRate(followed.samples, "live");
    const row = document.querySelector(`#jobs tr[data-job="${CSS.escape(id)}"]`);
    if (row) row.cells[2].textContent = `${Math.round(100 * progressFraction(progress))} %`;
  });
  on("snapshot", drawKerf);
  on("result", showResult);
  // The stream ends when the job does (or the server stops): an EventSource would reconnect.
  // A succeeded job then shows its run record's snapshots, the last first, and its curve.
  on("end", () => {
    source.close();
    if (followed.result) {
      showRecorded(id, -1);
      showRecordedRate(id);
      loadResults();  // its result is in the database now
    }
  });
  on("closed", () => { source.close(); setTimeout(() => followed?.source === source && follow(id), 3000); });
  // A refused stream (an unknown job) is not retried by the browser: say why, in the server's words.
  source.addEventListener("error", async () => {
    if (source.readyState !== EventSource.CLOSED || followed?.source !== source) return;
    const answer = await api(`/api/jobs/${encodeURIComponent(id)}`).catch(() => null);
    if (!viewer) return;  // the session ended: the sign-in form says so
    const why = answer && !answer.ok ? await refusal(answer) : "the server closed the stream";
    const error = document.getElementById("job-error");
    error.textContent = `cannot follow ${id}: ${why}`;
    error.hidden = false;
  });
  for (const row of document.querySelectorAll("#jobs tbody tr")) row.classList.toggle("selected", row.dataset.job === id);
}

// Draws snapshot `index` of a succeeded job's run record and sets the slider to it.
async function showRecorded(id, index) {
  const ticket = ++recordRequests;
  const answer = await api(`/api/jobs/${encodeURIComponent(id)}/snapshot?index=${index}`).catch(() => null);
  if (!answer || !answer.ok) return;  // no record (deleted over the server's budget): nothing to show
  const {index: at, count, snapshot} = await answer.json();
  if (ticket !== recordRequests || followed?.id !== id) return;  // a newer request, or another job
  drawKerf(snapshot);
  const slider = document.getElementById("snapshot-index");
  slider.max = String(count - 1);
  slider.value = String(at);
  document.getElementById("snapshot-label").textContent = `${at + 1} of ${count}`;
  document.getElementById("record-controls").hidden = false;
}

// Draws a succeeded job's removal-rate curve from its run record (every row of a short run,
// an even thinning of a long one), in place of the live one.
async function showRecordedRate(id) {
  const answer = await api(`/api/jobs/${encodeURIComponent(id)}/time_series?max_points=${WIDTH}`).catch(() => null);
  if (!answer || !answer.ok || followed?.id !== id) return;  // no record: the live curve stays
  drawRate(samplesFromTimeSeries(await answer.json()), "record");
}

const RESULTS_HEIGHT = 320;
const GRIT_COLOURS = [["#1565c0", "blue"], ["#c62828", "red"], ["#2e7d32", "green"], ["#ef6c00", "orange"],
  ["#6a1b9a", "purple"], ["#00838f", "teal"]];
let resultRows = [];

// The result database, every page of it (the server's page size each): the chart and its fit
// are of every run, not of the newest few.
async function loadResults() {
  const caption = document.getElementById("results-caption");
  let rows = [], token = "";
  try {
    do {
      const answer = await api(`/api/results${token ? `?page_token=${encodeURIComponent(token)}` : ""}`);
      if (!answer.ok) throw new Error(await refusal(answer));
      const page = await answer.json();
      const more = page.rows ?? [];
      rows = rows.concat(more);
      // A page without rows that names a next one would never end: stop at it.
      token = more.length > 0 ? page.next_page_token ?? "" : "";
    } while (token);
  } catch (e) {
    caption.textContent = `the result database could not be read: ${e.message}`;
    return;
  }
  resultRows = rows;
  const grits = [...new Set(rows.map((r) => r.scene?.grains?.grit ?? ""))].sort();
  const select = document.getElementById("results-grit");
  const chosen = select.value;
  select.replaceChildren(element("option", {value: ""}, "all"), ...grits.map((g) => element("option", {value: g}, g)));
  select.value = grits.includes(chosen) ? chosen : "";
  drawResults();
}

function drawResults() {
  const xKey = document.getElementById("results-x").value, yKey = document.getElementById("results-y").value;
  const grit = document.getElementById("results-grit").value;
  const [, xLabel, xUnit] = RESULT_X.find(([key]) => key === xKey);
  const [, yLabel, yUnit] = RESULT_Y.find(([key]) => key === yKey);
  const points = resultPoints(resultRows.filter((r) => !grit || r.scene?.grains?.grit === grit), xKey, yKey);
  // Preston's law, rr = kp p v: the fit through the origin over every point shown.
  const preston = xKey === "pv" && yKey === "removal_rate_m_per_s" ? throughOrigin(points.map((p) => p.x), points.map((p) => p.y)) : null;
  const chart = scatterChart(points, WIDTH, RESULTS_HEIGHT, preston?.k ?? null);
  const view = document.getElementById("results-chart");
  view.replaceChildren();
  const caption = document.getElementById("results-caption");
  Object.assign(view.dataset, {points: points.length});
  if (!chart) {
    caption.textContent = "No results to show yet: a job that succeeds adds its result here.";
    return;
  }
  const {plot} = chart;
  const labelled = (ticks, unit) => ticks.map((tick) => ({at: tick.at, label: si(tick.value, unit).trim()}));
  view.append(axes(plot, labelled(chart.xTicks, xUnit), labelled(chart.yTicks, yUnit)));
  if (chart.line) view.append(element("path", {class: "fit", d: chart.line}));
  const grits = [...new Set(chart.dots.map((d) => d.grit))].sort();
  const colour = (g, part = 0) => GRIT_COLOURS[grits.indexOf(g) % GRIT_COLOURS.length][part];
  for (const dot of chart.dots) {
    const group = element("g", {class: "result", "data-job": dot.job_id});
    if (dot.bottom - dot.top > 0.5) {
      group.append(element("line", {class: "error-bar", x1: dot.cx, x2: dot.cx, y1: dot.top, y2: dot.bottom, stroke: colour(dot.grit)}));
    }
    const circle = element("circle", {cx: dot.cx, cy: dot.cy, r: 4, fill: colour(dot.grit)});
    circle.append(element("title", {}, `${dot.job_id} (${dot.grit}): click to follow`));
    group.append(circle);
    group.addEventListener("click", () => follow(dot.job_id));
    view.append(group);
  }
  Object.assign(view.dataset, {xLow: chart.box.x0, xHigh: chart.box.x1, yLow: chart.box.y0, yHigh: chart.box.y1,
    plotLeft: plot.left, plotTop: plot.top, plotWidth: plot.width, plotHeight: plot.height});
  const legend = grits.map((g) => `${g || "?"} ${colour(g, 1)}`).join(", ");
  let text = `${yLabel} against ${xLabel}, ${points.length} runs: ${legend}`;
  if (yKey === "removal_rate_m_per_s") text += "; bars \u00b1 one standard error";
  if (preston) {
    text += `. Preston fit through the origin: kp = ${preston.k.toPrecision(3)} m\u00b2/N` +
      (Number.isFinite(preston.half) ? ` \u00b1 ${preston.half.toPrecision(2)} (95 %)` : "");
  }
  document.getElementById("results-caption").textContent = text;
  view.dataset.kp = preston ? String(preston.k) : "";
}

async function refreshJobs() {
  if (!viewer) return;
  const state = document.getElementById("state-filter").value;
  const status = document.getElementById("server-status");
  try {
    const answer = await api(`/api/jobs?limit=50${state ? `&state=${state}` : ""}`);
    if (!answer.ok) throw new Error(`${answer.status}`);
    const {jobs} = await answer.json();
    const rows = jobs.map((job) => {
      const row = element("tr", {"data-job": job.job_id, "data-state": job.state});
      row.append(...jobCells(job).map((cell) => element("td", {}, cell)), actionCell(job));
      row.classList.toggle("selected", followed?.id === job.job_id);
      row.addEventListener("click", () => follow(job.job_id));
      return row;
    });
    document.querySelector("#jobs tbody").replaceChildren(...rows);
    document.getElementById("jobs-empty").hidden = rows.length > 0;
    status.dataset.ok = "true";
    status.textContent = `server: ${jobs.length} jobs shown`;
  } catch (e) {
    if (!viewer) return;  // signed out meanwhile: the sign-in form is up
    status.dataset.ok = "false";
    status.textContent = `server unreachable (${e.message})`;
  }
}

// Signing in and out, and submitting.

let wantedJob = null;  // /?job=ID: followed once signed in

// Signed in (or a server without tokens): the views, and the controls the role allows.
function signedIn(session) {
  viewer = session;
  document.getElementById("sign-in-section").hidden = true;
  document.getElementById("views").hidden = false;
  const who = document.getElementById("viewer");
  who.textContent = `signed in as ${session.name} (${session.role})`;
  who.hidden = session.open;
  document.getElementById("sign-out").hidden = session.open;
  document.getElementById("submit-section").hidden = !maySubmit(session);
  showError("submit-error", "");
  showError("cancel-error", "");
  if (maySubmit(session)) loadScenes();
  refreshJobs();
  loadResults();
  // A job followed before the session ended lost its stream: follow it again.
  const again = followed?.id ?? wantedJob;
  wantedJob = null;
  if (again) follow(again);
}

// Not signed in, or no longer: the sign-in form, with why (a session that ended says so).
function signedOut(why = "") {
  viewer = null;
  if (followed?.source) followed.source.close();
  document.querySelector("#jobs tbody").replaceChildren();  // not left for whoever signs in next
  document.getElementById("views").hidden = true;
  document.getElementById("viewer").hidden = true;
  document.getElementById("sign-out").hidden = true;
  document.getElementById("sign-in-section").hidden = false;
  const status = document.getElementById("server-status");
  status.dataset.ok = "true";
  status.textContent = "server: sign in to see its jobs";
  showError("sign-in-error", why);
}

async function signIn(event) {
  event.preventDefault();
  const input = document.getElementById("sign-in-token");
  const token = input.value;
  input.value = "";  // the cookie stands for it from now on: the page keeps no token
  let answer;
  try {
    answer = await fetch("/api/session", {method: "POST", headers: {"Content-Type": "application/json"},
      body: JSON.stringify({token})});
  } catch (e) {
    showError("sign-in-error", `the server could not be reached (${e.message})`);
    return;
  }
  if (!answer.ok) {
    showError("sign-in-error", await refusal(answer));
    return;
  }
  showError("sign-in-error", "");
  signedIn(await answer.json());
}

async function signOut() {
  await fetch("/api/session", {method: "DELETE"}).catch(() => null);
  followed = null;  // a job followed is not followed again by whoever signs in next
  document.getElementById("job-section").hidden = true;
  signedOut();
}

// Asks who views the page; a server that cannot be reached is asked again.
async function start() {
  const answer = await fetch("/api/session").catch(() => null);
  if (answer?.ok) {
    signedIn(await answer.json());
  } else if (answer?.status === 401) {
    signedOut();
  } else {
    const status = document.getElementById("server-status");
    status.dataset.ok = "false";
    status.textContent = `server unreachable (${answer ? answer.status : "no answer"})`;
    setTimeout(start, 2000);
  }
}

// The built-in scenes, for the submit form's select (the reference one chosen at first).
async function loadScenes() {
  const select = document.getElementById("submit-scene");
  if (select.options.length) return;  // they do not change while the server runs
  try {
    const answer = await api("/api/scenes");
    if (!answer.ok) throw new Error(await refusal(answer));
    const {scenes} = await answer.json();
    select.replaceChildren(...scenes.map((name) => element("option", {value: name}, name)));
    if (scenes.includes("reference")) select.value = "reference";
  } catch (e) {
    if (viewer) showError("submit-error", `the scenes could not be read: ${e.message}`);
  }
}

async function submitJob(event) {
  event.preventDefault();
  showError("submit-error", "");  // the last refusal is not this submission's
  let body;
  try {
    body = submitBody(document.getElementById("submit-scene").value, document.getElementById("submit-overrides").value,
      document.getElementById("submit-labels").value);
  } catch (e) {
    showError("submit-error", e.message);
    return;
  }
  const button = document.getElementById("submit-button");
  button.disabled = true;  // one job a click, however impatient
  try {
    const answer = await api("/api/jobs", {method: "POST", headers: {"Content-Type": "application/json"},
      body: JSON.stringify(body)});
    if (!answer.ok) {
      showError("submit-error", await refusal(answer));
      return;
    }
    const job = await answer.json();
    document.getElementById("state-filter").value = "";  // so that the new job is in the list
    follow(job.job_id);
    await refreshJobs();
  } catch (e) {
    if (viewer) showError("submit-error", `the job could not be submitted: ${e.message}`);
  } finally {
    button.disabled = false;
  }
}

if (typeof document !== "undefined") {
  document.getElementById("state-filter").addEventListener("change", refreshJobs);
  const fill = (id, axes) => document.getElementById(id).replaceChildren(
    ...axes.map(([key, label]) => element("option", {value: key}, label)));
  fill("results-x", RESULT_X);
  fill("results-y", RESULT_Y);
  for (const id of ["results-x", "results-y", "results-grit"]) document.getElementById(id).addEventListener("change", drawResults);
  document.getElementById("results-refresh").addEventListener("click", loadResults);
  document.getElementById("snapshot-index").addEventListener("input", (e) => {
    if (followed) showRecorded(followed.id, Number(e.target.value));
  });
  document.getElementById("sign-in").addEventListener("submit", signIn);
  document.getElementById("sign-out").addEventListener("click", signOut);
  document.getElementById("submit-form").addEventListener("submit", submitJob);
  document.getElementById("job-cancel").addEventListener("click", () => followed && cancel(followed.id, "job-cancel-error"));
  wantedJob = new URLSearchParams(location.search).get("job");
  start();
  setInterval(refreshJobs, 2000);
}
