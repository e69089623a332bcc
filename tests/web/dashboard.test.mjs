// The dashboard's pure functions (clients/web/dashboard.mjs) under Node's test runner: the
// numbers it prints, the geometry it draws, the submit form's parsing and who may do what. The page itself is tested in a browser
// (tests/browser).
import assert from "node:assert/strict";
import {test} from "node:test";

import {appendSample, int64, jobCells, jobProgress, kerfScene, keyValueLines, mayCancel, maySubmit, niceTicks, parseLabels,
  parseOverrides, polygonPath, progressFigures, progressFraction, rateChart, rateWithError, refusalText, resultFigures,
  resultPoints, sampleFromProgress, samplesFromTimeSeries, scatterChart, si, submitBody, t975, throughOrigin}
  from "../../clients/web/dashboard.mjs";

test("si prints three significant digits with the prefix of the value", () => {
  assert.equal(si(1.234e-9, "m/s"), "1.23 nm/s");
  assert.equal(si(5.16e-4, "m/s"), "516 \u00b5m/s");
  assert.equal(si(1e5, "Pa"), "100 kPa");
  assert.equal(si(10, "m/s"), "10 m/s");
  assert.equal(si(-2.5e-6, "s"), "-2.5 \u00b5s");
  assert.equal(si(0, "m"), "0 m");
  assert.equal(si(undefined, "m"), "\u2013");
  assert.equal(si(NaN, "m"), "\u2013");
  assert.equal(si(3e-20, "m"), "0.00003 fm");  // below the smallest prefix: still the value
});

test("a rate carries its standard error in the rate's unit, once there is one", () => {
  assert.equal(rateWithError(1.234e-9, 0), "1.23 nm/s");
  assert.equal(rateWithError(1.234e-9, 4.1e-11), "1.23 \u00b1 0.041 nm/s");
  assert.equal(rateWithError(5.16e-4, 5.2e-4), "516 \u00b1 520 \u00b5m/s");
});

test("progress is the simulated fraction, clamped, and 0 without a target", () => {
  assert.equal(progressFraction({sim_time_s: 5e-6, target_sim_time_s: 2e-5}), 0.25);
  assert.equal(progressFraction({sim_time_s: 3e-5, target_sim_time_s: 2e-5}), 1);
  assert.equal(progressFraction({sim_time_s: 1, target_sim_time_s: 0}), 0);
  assert.equal(progressFraction(undefined), 0);
  assert.equal(int64("1556572"), 1556572);
  assert.equal(int64(undefined), 0);
});

test("a job's row and figures read protobuf's JSON", () => {
  const job = {job_id: "job-1", state: "RUNNING", cached: false, labels: {study: "speed", who: "ana"},
    submitted_unix_s: 1797595127.5, progress: {sim_time_s: 1e-5, target_sim_time_s: 4e-5, steps: "1234567",
      removal_events: "3", removal_rate_m_per_s: 2e-9, removal_rate_stderr_m_per_s: 0, energy_relative_residual: -3.8e-5,
      wall_s: 5.02},
    scene: {grains: {grit: "F500"}, wire: {speed_m_per_s: 10, pressure_pa: 1e5}}, worker: "lab-pc-7/4711"};
  assert.deepEqual(jobCells(job), ["job-1", "RUNNING", "25 %", "F500", "10 m/s", "100 kPa", "study=speed who=ana",
    "2026-12-18 11:58:47", "lab-pc-7/4711"]);
  assert.equal(jobCells({...job, worker: undefined})[8], "");  // queued: nowhere yet
  assert.equal(jobCells({...job, state: "SUCCEEDED", cached: true})[1], "SUCCEEDED (cached)");
  const figures = Object.fromEntries(progressFigures(job.progress));
  assert.equal(figures.simulated, "10 \u00b5s of 40 \u00b5s");
  assert.equal(figures.steps, "1,234,567");
  assert.equal(figures["removal rate"], "2 nm/s");
  const done = Object.fromEntries(resultFigures({removal_rate_m_per_s: 2e-9, removal_rate_stderr_m_per_s: 1e-10,
    rz_m: 7.64e-7, preston_m2_per_n: 5.16e-10, sim_time_s: 1e-4, steps: "10", removal_events: "3", wall_s: 8.4,
    state_digest: "fa11"}));
  assert.equal(done["roughness Rz"], "764 nm");
  assert.equal(done["removal rate"], "2 \u00b1 0.1 nm/s");
  assert.equal(done["state digest"], "fa11");
});

// Two 25 um surface blocks under a 500 um window, one grain on the right seam, the wire above.
const snapshot = {
  t: 6e-6, window_length_m: 500e-6,
  surface: [{x: [0, 25e-6, 25e-6, 0], y: [-25e-6, -25e-6, 0, 0]},
    {x: [25e-6, 50e-6, 50e-6, 25e-6], y: [-25e-6, -25e-6, 0, 0]}],
  grains: [{x: [490e-6, 510e-6, 500e-6], y: [1e-6, 1e-6, 11e-6]}],
  wire: {x: [0, 500e-6, 500e-6, 0], y: [40e-6, 40e-6, 120e-6, 120e-6]},
};

test("the kerf scene frames silicon to the wire's underside and repeats bodies across the seams", () => {
  const scene = kerfScene(snapshot);
  const layers = Object.fromEntries(scene.layers);
  assert.equal(layers.surface.length, 2);  // the silicon is not periodic images
  assert.equal(layers.grain.length, 3);    // the grain and its images one window to either side
  assert.deepEqual(layers.grain.map((p) => p[0][0]), [-10, 490, 990]);
  assert.equal(layers.wire.length, 3);
  assert.deepEqual(scene.seams, [0, 500]);
  // From the surface's bottom (-25 um) to the wire's underside (40 um), padded by 15 % of 65 um.
  const pad = 0.15 * 65;
  assert.ok(Math.abs(scene.box.y0 - (-25 - 0.1 * pad)) < 1e-9);
  assert.ok(Math.abs(scene.box.y1 - (40 + pad)) < 1e-9);
  assert.ok(Math.abs(scene.box.x0 + 25) < 1e-9 && Math.abs(scene.box.x1 - 525) < 1e-9);
  assert.equal(scene.grains, 1);
  assert.equal(kerfScene({}).layers.every(([, p]) => p.length === 0), true);  // an empty snapshot draws nothing
});

test("a polygon path maps the box onto the picture with y up", () => {
  const box = {x0: 0, x1: 100, y0: -10, y1: 40};
  assert.equal(polygonPath([[0, 40], [100, 40], [100, -10], [0, -10]], box, 1000, 500),
    "M0.0 0.0 L1000.0 0.0 L1000.0 500.0 L0.0 500.0 Z");
  assert.equal(polygonPath([[50, 15]], box, 1000, 500), "M500.0 250.0 Z");
});

test("a job without progress yet has none done of its scene's time", () => {
  const fresh = {job_id: "job-2", state: "QUEUED", scene: {run: {sim_time_s: 6e-5}}};
  assert.deepEqual(jobProgress(fresh), {sim_time_s: 0, target_sim_time_s: 6e-5});
  assert.equal(Object.fromEntries(progressFigures(jobProgress(fresh))).simulated, "0 s of 60 \u00b5s");
  assert.equal(jobCells(fresh)[2], "0 %");
  assert.equal(Object.fromEntries(resultFigures({preston_m2_per_n: 0}))["Preston coefficient"], "0 m\u00b2/N");
});

test("ticks are 1, 2 or 5 times a power of ten and cover the range", () => {
  assert.deepEqual(niceTicks(0, 6e-5), [0, 2e-5, 4e-5, 6e-5]);
  assert.deepEqual(niceTicks(0, 1.19e-3, 4), [0, 5e-4, 1e-3, 1.5e-3]);
  assert.deepEqual(niceTicks(-2.3e-9, 4.1e-9, 4), [-4e-9, -2e-9, 0, 2e-9, 4e-9, 6e-9]);
  assert.deepEqual(niceTicks(0.1, 0.3, 2), [0.1, 0.2, 0.3]);  // no 0.30000000000000004
  assert.deepEqual(niceTicks(0, 0), [0, 0.2, 0.4, 0.6, 0.8, 1]);  // an empty range is widened
  for (const [lo, hi] of [[0, 7.7e-6], [-1, 1e-3], [3e-10, 3.3e-10], [0, 123456]]) {
    const ticks = niceTicks(lo, hi);
    assert.ok(ticks[0] <= lo && ticks.at(-1) >= hi, `${ticks} covers [${lo}, ${hi}]`);
    assert.ok(ticks.length >= 3 && ticks.length <= 12, `${ticks}`);
    const step = ticks[1] - ticks[0];
    const mantissa = step / 10 ** Math.floor(Math.log10(step));
    assert.ok([1, 2, 5].some((m) => Math.abs(mantissa - m) < 1e-9), `step ${step}`);
  }
});

test("the rate chart maps the curve's ends to the axes and shades the error band", () => {
  const samples = [{t: 0, rate: NaN, stderr: 0}, {t: 1e-5, rate: 0, stderr: 0}, {t: 3e-5, rate: 1e-3, stderr: 2e-4},
    {t: 6e-5, rate: 8e-4, stderr: 1e-4}];
  const chart = rateChart(samples, 1000, 260, {left: 80, right: 20, top: 10, bottom: 50});
  assert.equal(chart.points, 3);  // the NaN rate of t = 0 is not drawn
  assert.deepEqual(chart.box, {x0: 0, x1: 6e-5, y0: 0, y1: 1.5e-3});
  // (t, rate) = (1e-5, 0) is at x 80 + 900/6, on the bottom; the last at the right edge.
  assert.equal(chart.line, "M230.00 210.00 L530.00 76.67 L980.00 103.33");
  // The band runs along rate + stderr, then back along rate - stderr, over the rows with one.
  assert.equal(chart.band, "M530.00 50.00 L980.00 90.00 L980.00 116.67 L530.00 103.33 Z");
  assert.deepEqual(chart.xTicks.map((k) => k.label), ["0 s", "20 \u00b5s", "40 \u00b5s", "60 \u00b5s"]);
  assert.deepEqual(chart.yTicks.map((k) => [k.at.toFixed(2), k.label]),
    [["210.00", "0 m/s"], ["143.33", "500 \u00b5m/s"], ["76.67", "1 mm/s"], ["10.00", "1.5 mm/s"]]);
  assert.equal(rateChart([{t: 0, rate: NaN, stderr: 0}], 1000, 260), null);
  // A run ends a step past its target: the time axis ends there too, its ticks inside.
  const past = rateChart([{t: 0, rate: 0, stderr: 0}, {t: 6.00001e-5, rate: 1e-3, stderr: 0}], 1000, 260);
  assert.equal(past.box.x1, 6.00001e-5);
  assert.deepEqual(past.xTicks.map((k) => k.label), ["0 s", "20 \u00b5s", "40 \u00b5s", "60 \u00b5s"]);
  assert.ok(past.line.endsWith(`L${(1000 - 30).toFixed(2)} 12.00`), past.line);
  // A run without removal: a flat line on the bottom of the rate axis.
  const flat = rateChart([{t: 0, rate: 0, stderr: 0}, {t: 2e-6, rate: 0, stderr: 0}], 1000, 260);
  assert.equal(flat.band, "");
  assert.equal(flat.removed, false);
  assert.equal(chart.removed, true);
  assert.deepEqual(flat.yTicks.map((k) => k.label), ["0 m/s", "500 pm/s", "1 nm/s"]);
  assert.ok(flat.line.endsWith(` ${(260 - 34).toFixed(2)}`), flat.line);
});

test("the live curve adds only later samples and thins itself past its bound", () => {
  let samples = [];
  for (let k = 0; k < 10; ++k) samples = appendSample(samples, {t: k, rate: k, stderr: 0}, 8);
  // 9 samples thinned to 0, 2, 4, 6, 8; then 9 added.
  assert.deepEqual(samples.map((s) => s.t), [0, 2, 4, 6, 8, 9]);
  assert.equal(appendSample(samples, {t: 9, rate: 1, stderr: 0}, 8), samples);  // a replayed progress
  assert.equal(appendSample(samples, {t: 3, rate: 1, stderr: 0}, 8), samples);
  const long = Array.from({length: 5000}, (_, k) => ({t: k, rate: 0, stderr: 0}))
    .reduce((s, sample) => appendSample(s, sample, 1000), []);
  assert.ok(long.length <= 1000 && long.length >= 500, `${long.length}`);
  assert.equal(long[0].t, 0);
  assert.equal(long.at(-1).t, 4999);
});

test("a recorded time series and a progress become the chart's samples", () => {
  const series = {t: [0, 1e-6, 2e-6], removal_rate_m_per_s: [null, 0, 1e-3], removal_rate_stderr_m_per_s: [0, 0, 1e-4]};
  const samples = samplesFromTimeSeries(series);
  assert.ok(Number.isNaN(samples[0].rate));
  assert.deepEqual(samples.slice(1), [{t: 1e-6, rate: 0, stderr: 0}, {t: 2e-6, rate: 1e-3, stderr: 1e-4}]);
  assert.deepEqual(sampleFromProgress({sim_time_s: 3e-6, removal_rate_m_per_s: 2e-3, removal_rate_stderr_m_per_s: 5e-4}),
    {t: 3e-6, rate: 2e-3, stderr: 5e-4});
  assert.deepEqual(sampleFromProgress({}), {t: 0, rate: 0, stderr: 0});  // protobuf's JSON leaves zeros out
});

test("result rows become points of the chosen axes, the pressure times speed among them", () => {
  const rows = [
    {job_id: "job-a", scene: {grains: {grit: "F500", count: 40}, wire: {speed_m_per_s: 10, pressure_pa: 1e5}},
      result: {removal_rate_m_per_s: 1e-3, removal_rate_stderr_m_per_s: 2e-4, rz_m: 1e-6, removal_events: "3"}},
    {job_id: "job-b", scene: {grains: {grit: "F800", count: 40}, wire: {speed_m_per_s: 20, pressure_pa: 2e5}},
      result: {removal_rate_m_per_s: 4e-3, removal_rate_stderr_m_per_s: 0, rz_m: 2e-6, removal_events: "9"}},
    {job_id: "job-c", scene: {grains: {grit: "F500"}}, result: {removal_rate_m_per_s: 1e-3}},  // no wire: not drawn
  ];
  assert.deepEqual(resultPoints(rows, "pv", "removal_rate_m_per_s"), [
    {x: 1e6, y: 1e-3, err: 2e-4, grit: "F500", job_id: "job-a"},
    {x: 4e6, y: 4e-3, err: 0, grit: "F800", job_id: "job-b"}]);
  assert.deepEqual(resultPoints(rows, "wire.speed_m_per_s", "removal_events").map((p) => [p.x, p.y, p.err]),
    [[10, 3, 0], [20, 9, 0]]);  // protobuf's int64 strings read as numbers; no error for a count
  assert.equal(resultPoints(rows, "grains.count", "rz_m").length, 2);
});

test("the fit through the origin is kerf.fit.through_origin's, with its Student-t interval", () => {
  // y = 2x + (0.1, -0.1, 0.1): k = sum xy / sum xx = 28.2 / 14, s^2 = sum r^2 / 2.
  const fit = throughOrigin([1, 2, 3], [2.1, 3.9, 6.1]);
  assert.ok(Math.abs(fit.k - 28.2 / 14) < 1e-15, `${fit.k}`);
  const residuals = [2.1 - fit.k, 3.9 - 2 * fit.k, 6.1 - 3 * fit.k];
  const half = 4.302653 * Math.sqrt(residuals.reduce((s, r) => s + r * r, 0) / 2 / 14);
  assert.ok(Math.abs(fit.half - half) < 1e-15, `${fit.half} ${half}`);
  assert.ok(Number.isNaN(throughOrigin([2], [4]).half));
  assert.equal(throughOrigin([2], [4]).k, 2);
  assert.equal(throughOrigin([0, 0], [1, 2]), null);
  // kerf's table (student_t_975.json): tan(0.475 pi) at 1, exact entries to 30, between
  // entries linear in 1/dof (t(32) = 2.036933), the normal quantile far out.
  assert.ok(Math.abs(t975(1) - Math.tan(0.475 * Math.PI)) < 1e-6);
  assert.equal(t975(12), 2.178813);
  assert.equal(t975(30), 2.042272);
  assert.ok(Math.abs(t975(32) - 2.036933) < 2e-5, `${t975(32)}`);
  assert.ok(Math.abs(t975(1e9) - 1.959964) < 1e-6);
  assert.ok(Number.isNaN(t975(0)));
});

test("the scatter chart maps points, error bars and the fit line into the box", () => {
  const points = [{x: 1e6, y: 1e-3, err: 2e-4, grit: "F500", job_id: "a"}, {x: 4e6, y: 4e-3, err: 0, grit: "F800", job_id: "b"}];
  const chart = scatterChart(points, 1000, 320, 1e-9, {left: 80, right: 20, top: 20, bottom: 50});
  assert.deepEqual(chart.box, {x0: 0, x1: 4e6, y0: 0, y1: 4e-3});
  // x: 80 + 900 x / 4e6; y: 20 + 250 (4e-3 - y) / 4e-3.
  assert.deepEqual(chart.dots.map((d) => [d.cx, d.cy, d.top, d.bottom].map((v) => v.toFixed(2))),
    [["305.00", "207.50", "195.00", "220.00"], ["980.00", "20.00", "20.00", "20.00"]]);
  // y = 1e-9 x leaves the box at its top right corner, (4e6, 4e-3).
  assert.equal(chart.line, "M80.00 270.00 L980.00 20.00");
  // A steeper slope leaves through the top.
  assert.equal(scatterChart(points, 1000, 320, 2e-9, {left: 80, right: 20, top: 20, bottom: 50}).line,
    "M80.00 270.00 L530.00 20.00");
  assert.equal(scatterChart(points, 1000, 320).line, "");
  assert.equal(scatterChart([], 1000, 320), null);
});

test("the overrides textarea is one key=value a line, blank lines and spaces left out", () => {
  assert.deepEqual(parseOverrides("wire.speed_m_per_s=20\n\n  run.sim_time_s = 1e-4  \n"),
    ["wire.speed_m_per_s=20", "run.sim_time_s=1e-4"]);
  assert.deepEqual(parseOverrides(""), []);
  assert.deepEqual(parseOverrides(" \n\t\n"), []);
  assert.deepEqual(parseOverrides("a=b=c\r\nd="), ["a=b=c", "d="]);  // split at the first '='; the server judges values
  assert.deepEqual(keyValueLines("k=v", "override"), [["k", "v"]]);
});

test("a line without '=' or without a key is refused, naming the field, the line and its text", () => {
  assert.throws(() => parseOverrides("seed=3\n\nwire.speed_m_per_s 20"),
    {message: `override line 3 "wire.speed_m_per_s 20" has no '=': write key=value`});
  assert.throws(() => parseOverrides("=20"), {message: `override line 1 "=20" has no key before its '='`});
  assert.throws(() => parseLabels("study"), {message: `label line 1 "study" has no '=': write key=value`});
});

test("the labels textarea is an object, a key given twice refused", () => {
  assert.deepEqual(parseLabels("study=speed\nwho = ana\n"), {study: "speed", who: "ana"});
  assert.deepEqual(parseLabels(""), {});
  assert.throws(() => parseLabels("study=a\nstudy=b"), {message: `label "study" is given twice`});
  // A key that names a property of every object is a label like any other.
  assert.equal(JSON.stringify(parseLabels("__proto__=x")), `{"__proto__":"x"}`);
});

test("the submit body names the scene and carries the parsed fields", () => {
  assert.deepEqual(submitBody("fluid_only", "run.sim_time_s=2e-6", "from=dashboard"),
    {scene: "fluid_only", overrides: ["run.sim_time_s=2e-6"], labels: {from: "dashboard"}});
  assert.throws(() => submitBody("fluid_only", "oops", ""), /override line 1/);
});

test("who may submit: a server without tokens, or a submit token", () => {
  assert.equal(maySubmit({name: "", role: "open", open: true}), true);
  assert.equal(maySubmit({name: "alice", role: "submit", open: false}), true);
  assert.equal(maySubmit({name: "viewer", role: "read", open: false}), false);
  assert.equal(maySubmit(null), false);
});

test("who may cancel: a queued or running job, any without tokens, else a submit token's own or an unowned one", () => {
  const open = {name: "", role: "open", open: true};
  const alice = {name: "alice", role: "submit", open: false};
  const viewer = {name: "viewer", role: "read", open: false};
  const job = (state, owner) => ({job_id: "job-1", state, owner});
  assert.equal(mayCancel(job("RUNNING", "bob"), open), true);
  assert.equal(mayCancel(job("QUEUED", ""), open), true);
  assert.equal(mayCancel(job("RUNNING", "alice"), alice), true);
  assert.equal(mayCancel(job("QUEUED", "alice"), alice), true);
  assert.equal(mayCancel(job("RUNNING", "bob"), alice), false);
  assert.equal(mayCancel(job("RUNNING", ""), alice), true);  // submitted while the server had no tokens
  assert.equal(mayCancel({job_id: "job-1", state: "RUNNING"}, alice), true);  // an owner left out is none
  assert.equal(mayCancel(job("RUNNING", "viewer"), viewer), false);  // a read token cancels nothing
  for (const state of ["SUCCEEDED", "FAILED", "CANCELLED", undefined]) assert.equal(mayCancel(job(state, ""), open), false);
  assert.equal(mayCancel(job("RUNNING", ""), null), false);
  assert.equal(mayCancel(null, open), false);
});

test("a refusal is shown in the server's words, else by its status", () => {
  const words = "wire.speed_m_per_s = -1 is out of range; allowed (0, 100] m/s";
  assert.equal(refusalText(400, {error: words}), words);
  assert.equal(refusalText(502, null), "the server answered 502");
  assert.equal(refusalText(500, {error: ""}), "the server answered 500");
});
