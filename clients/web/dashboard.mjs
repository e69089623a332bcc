// kerf's web dashboard: the server's jobs, and one job followed live (state, progress, the
// running removal rate, and the kerf itself from its surface snapshots). It reads the
// gateway's read-only API (server/http/gateway.h); it submits and cancels nothing.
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

// --- the page (browser only) --------------------------------------------------------------

const WIDTH = 1000, SVG = "http://www.w3.org/2000/svg";

function element(tag, attributes = {}, text = "") {
  const e = ["svg", "path", "line"].includes(tag) ? document.createElementNS(SVG, tag) : document.createElement(tag);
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

let followed = null;  // the job followed: {id, source (its EventSource), result (once it came)}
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
  document.getElementById("job-state").textContent = "";
  showFigures([]);
  document.getElementById("snapshot-note").hidden = false;
  const source = new EventSource(`/api/jobs/${encodeURIComponent(id)}/events`);
  followed = {id, source, result: null};
  const on = (name, show) => source.addEventListener(name, (e) => { if (followed?.source === source) show(JSON.parse(e.data)); });
  on("job", showJob);
  on("progress", (progress) => {
    showProgress(progress);
    const row = document.querySelector(`#jobs tr[data-job="${CSS.escape(id)}"]`);
    if (row) row.cells[2].textContent = `${Math.round(100 * progressFraction(progress))} %`;
  });
  on("snapshot", drawKerf);
  on("result", showResult);
  // The stream ends when the job does (or the server stops): an EventSource would reconnect.
  // A succeeded job then shows its run record's snapshots, the last first.
  on("end", () => {
    source.close();
    if (followed.result) showRecorded(id, -1);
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
