// kerf's web dashboard: the server's jobs, and one job followed live (state, progress, the
// running removal rate and its curve against time, and the kerf itself from its surface
// snapshots). It reads the gateway's read-only API (server/http/gateway.h); it submits and
// cancels nothing.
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
    scene.grains?.grit ?? "", si(scene.wire?.speed_m_per_s, "m/s"), si(scene.wire?.pressure_pa, "Pa"), labels, submitted];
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
  const plot = {left: margin.left, top: margin.top, width: width - margin.left - margin.right,
    height: height - margin.top - margin.bottom};
  const px = (t) => plot.left + ((t - box.x0) / (box.x1 - box.x0)) * plot.width;
  const py = (v) => plot.top + ((box.y1 - v) / (box.y1 - box.y0)) * plot.height;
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

// --- the page (browser only) --------------------------------------------------------------

const WIDTH = 1000, SVG = "http://www.w3.org/2000/svg";

function element(tag, attributes = {}, text = "") {
  const e = ["svg", "path", "line", "text", "g"].includes(tag) ? document.createElementNS(SVG, tag) : document.createElement(tag);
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

const CHART_HEIGHT = 260;

// Draws the removal-rate curve; `source` says where it came from ("live": the progress
// events; "record": the run record) and is left on the chart for a reader and the tests.
function drawRate(samples, source) {
  const chart = rateChart(samples, WIDTH, CHART_HEIGHT);
  const view = document.getElementById("rate-chart");
  document.getElementById("rate-figure").hidden = !chart;
  if (!chart) return;
  const {plot, box} = chart;
  const axes = element("g", {class: "axes"});
  for (const tick of chart.xTicks) {
    axes.append(element("line", {class: "grid", x1: tick.at, x2: tick.at, y1: plot.top, y2: plot.top + plot.height}),
      element("text", {x: tick.at, y: plot.top + plot.height + 20, "text-anchor": "middle"}, tick.label));
  }
  for (const tick of chart.yTicks) {
    axes.append(element("line", {class: "grid", x1: plot.left, x2: plot.left + plot.width, y1: tick.at, y2: tick.at}),
      element("text", {x: plot.left - 8, y: tick.at + 4, "text-anchor": "end"}, tick.label));
  }
  view.replaceChildren(axes, element("path", {class: "band", d: chart.band}), element("path", {class: "rate", d: chart.line}));
  Object.assign(view.dataset, {source, points: chart.points, rateLow: box.y0, rateHigh: box.y1,
    plotTop: plot.top, plotHeight: plot.height});
  document.getElementById("rate-caption").textContent = "removal rate so far against simulated time, " +
    `\u00b1 its standard error shaded; ${source === "record" ? "from the run record" : "live, from the progress"}, ` +
    `${chart.points} points${chart.removed ? "" : "; no material removed (yet)"}`;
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
  // The table is refreshed every two seconds; the followed job's row follows its stream.
  const row = document.querySelector(`#jobs tr[data-job="${CSS.escape(job.job_id)}"]`);
  if (row) jobCells(job).forEach((text, k) => { row.cells[k].textContent = text; });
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
    }
  });
  on("closed", () => { source.close(); setTimeout(() => followed?.source === source && follow(id), 3000); });
  // A refused stream (an unknown job) is not retried by the browser: say why, in the server's words.
  source.addEventListener("error", async () => {
    if (source.readyState !== EventSource.CLOSED || followed?.source !== source) return;
    const answer = await fetch(`/api/jobs/${encodeURIComponent(id)}`).catch(() => null);
    const why = answer && !answer.ok ? (await answer.json()).error : "the server closed the stream";
    const error = document.getElementById("job-error");
    error.textContent = `cannot follow ${id}: ${why}`;
    error.hidden = false;
  });
  for (const row of document.querySelectorAll("#jobs tbody tr")) row.classList.toggle("selected", row.dataset.job === id);
}

// Draws snapshot `index` of a succeeded job's run record and sets the slider to it.
async function showRecorded(id, index) {
  const ticket = ++recordRequests;
  const answer = await fetch(`/api/jobs/${encodeURIComponent(id)}/snapshot?index=${index}`).catch(() => null);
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
  const answer = await fetch(`/api/jobs/${encodeURIComponent(id)}/time_series?max_points=${WIDTH}`).catch(() => null);
  if (!answer || !answer.ok || followed?.id !== id) return;  // no record: the live curve stays
  drawRate(samplesFromTimeSeries(await answer.json()), "record");
}

async function refreshJobs() {
  const state = document.getElementById("state-filter").value;
  const status = document.getElementById("server-status");
  try {
    const answer = await fetch(`/api/jobs?limit=50${state ? `&state=${state}` : ""}`);
    if (!answer.ok) throw new Error(`${answer.status}`);
    const {jobs} = await answer.json();
    const rows = jobs.map((job) => {
      const row = element("tr", {"data-job": job.job_id, "data-state": job.state});
      row.append(...jobCells(job).map((cell) => element("td", {}, cell)));
      row.classList.toggle("selected", followed?.id === job.job_id);
      row.addEventListener("click", () => follow(job.job_id));
      return row;
    });
    document.querySelector("#jobs tbody").replaceChildren(...rows);
    document.getElementById("jobs-empty").hidden = rows.length > 0;
    status.dataset.ok = "true";
    status.textContent = `server: ${jobs.length} jobs shown`;
  } catch (e) {
    status.dataset.ok = "false";
    status.textContent = `server unreachable (${e.message})`;
  }
}

if (typeof document !== "undefined") {
  document.getElementById("state-filter").addEventListener("change", refreshJobs);
  document.getElementById("snapshot-index").addEventListener("input", (e) => {
    if (followed) showRecorded(followed.id, Number(e.target.value));
  });
  refreshJobs();
  setInterval(refreshJobs, 2000);
  const wanted = new URLSearchParams(location.search).get("job");
  if (wanted) follow(wanted);
}
