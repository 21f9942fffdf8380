// Measures the ensemble in the page (issue 23, item 4) in headless Chromium on WebGL2
// (SwiftShader: no GPU here), against the same runs natively. A measurement, not a test: it
// prints a table and writes out/ensemble-bench.json; docs/performance.md keeps the results.
//
//   node web/ensemble-bench.mjs            (needs dist/: web/build.sh; and target/release/rotorpath
//                                           or ROTORPATH=<the CLI> for the native column)
//
// For each case (n vehicles of the paper's random-start sweep, seed 1, at a playback):
// - the pace: simulated seconds per wall second while vehicles fly (asked for: the playback;
//   got: this), and the most the workers manage (the same n at playback 16);
// - the UI frame: the app's own time per frame (state().last_frame_ms: layout, plots, the
//   scene's upload; not the software rasteriser's), median and 95th percentile, with the
//   ensemble window open and the vehicles drawn;
// - frame gaps: requestAnimationFrame intervals, the longest, against the page with no ensemble
//   (on this machine the software rasteriser shares the two cores with the worker), and what
//   the simulation itself takes of the main thread: the longest hand-over of a tick to the app;
// - the cost: the workers' busy time per simulated vehicle-second, and natively the CLI's
//   `rotorpath sweep --threads 1` on the same runs (wall time over the runs' simulated time).
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { launch } from "./e2e/browsers.mjs";
import { ORIGIN, OUT, ROOT, startServer } from "./e2e/common.mjs";
import { waitReady } from "./e2e/share.mjs";

const CASES = [
  { n: 256, playback: 1, plots: 1 },
  { n: 256, playback: 1, plots: 0 },
  { n: 1024, playback: 0.25, plots: 1 },
];
const TIME_LIMIT = 60;

const pct = (xs, p) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor((p / 100) * s.length))] : NaN;
};

async function frames(page, secs) {
  return page.evaluate(async (secs) => {
    const iv = [];
    let last = performance.now();
    const end = last + secs * 1000;
    await new Promise((resolve) => {
      const tick = () => {
        const now = performance.now();
        iv.push(now - last);
        last = now;
        if (now < end) requestAnimationFrame(tick);
        else resolve();
      };
      requestAnimationFrame(tick);
    });
    return iv.slice(1);
  }, secs);
}

// Fly `options` while sampling every frame: the pace while vehicles fly, the UI frame times,
// the frame intervals; stops after `maxSecs` of wall time.
async function fly(page, options, maxSecs) {
  return page.evaluate(async ({ options, maxSecs }) => {
    const r = window.rotorpath;
    const done = r.ensemble(options).then(() => true, (e) => e.message);
    const ui = [];
    const iv = [];
    const pace = [];
    let last = performance.now();
    const t0 = last;
    let result = null;
    done.then((x) => (result = x));
    await new Promise((resolve) => {
      const tick = () => {
        const now = performance.now();
        iv.push(now - last);
        last = now;
        const s = r.state();
        ui.push(s.last_frame_ms);
        const e = s.ensemble;
        if (e && e.flying > 0) pace.push([now, e.time_secs]);
        if (result === null && now - t0 < maxSecs * 1000) requestAnimationFrame(tick);
        else resolve();
      };
      requestAnimationFrame(tick);
    });
    const e = r.state().ensemble;
    const main = r.ensemble_stats();
    r.ensemble_stop();
    return { result, ui: ui.slice(2), iv: iv.slice(2), pace, main, e: { ...e, runs: undefined, convergence_secs: undefined } };
  }, { options, maxSecs });
}

function paceOf(samples) {
  // Simulated s per wall s over the samples after the first second (the workers' start).
  const t0 = samples[0]?.[0] ?? 0;
  const s = samples.filter(([t]) => t - t0 > 1000);
  if (s.length < 2) return NaN;
  const [a, b] = [s[0], s[s.length - 1]];
  return (b[1] - a[1]) / ((b[0] - a[0]) / 1000);
}

function native(n) {
  const cli = process.env.ROTORPATH || path.join(ROOT, "target", "release", "rotorpath");
  if (!fs.existsSync(cli)) return null;
  const out = path.join(OUT, `ensemble-bench-native-${n}.csv`);
  const t0 = process.hrtime.bigint();
  execFileSync(cli, ["sweep", path.join(ROOT, "assets", "scenarios", "paper.toml"), "--runs", String(n), "--seed", "1", "--time-limit", String(TIME_LIMIT), "--threads", "1", "--quiet", "--out", out]);
  const secs = Number(process.hrtime.bigint() - t0) / 1e9;
  const lines = fs.readFileSync(out, "utf8").split("\n").filter((l) => l && !l.startsWith("#"));
  const header = lines[0].split(",");
  const col = header.indexOf("end_secs");
  const vehicleSecs = lines.slice(1).reduce((a, l) => a + Number(l.split(",")[col]), 0);
  return { secs, vehicle_secs: vehicleSecs, us_per_vehicle_sec: (secs * 1e6) / vehicleSecs };
}

const server = await startServer();
const { context, close } = await launch("webgl2");
const page = context.pages()[0] ?? (await context.newPage());
await page.goto(ORIGIN + "/");
const err = await waitReady(page);
if (err) throw new Error(err);
const toml = fs.readFileSync(path.join(ROOT, "assets", "scenarios", "paper.toml"), "utf8");
await page.evaluate((t) => {
  window.rotorpath.load_scenario(t);
  window.rotorpath.pause();
}, toml);
const cores = await page.evaluate(() => navigator.hardwareConcurrency);
// The page without an ensemble, painting every frame: the paper's flight playing.
const base = await page.evaluate(async () => {
  const r = window.rotorpath;
  r.play();
  const ui = [];
  const iv = [];
  let last = performance.now();
  const end = last + 6000;
  await new Promise((resolve) => {
    const tick = () => {
      const now = performance.now();
      iv.push(now - last);
      last = now;
      ui.push(r.state().last_frame_ms);
      if (now < end) requestAnimationFrame(tick);
      else resolve();
    };
    requestAnimationFrame(tick);
  });
  r.pause();
  return { ui: ui.slice(2), iv: iv.slice(2) };
});
const baseline = base.iv;
console.log(`baseline (the flight playing, no ensemble): UI p50 ${pct(base.ui, 50).toFixed(1)} ms, frame interval p50 ${pct(base.iv, 50).toFixed(0)} ms, longest ${Math.max(...base.iv).toFixed(0)} ms`);
const rows = [];
for (const c of CASES) {
  const options = { n: c.n, seed: 1, time_limit: TIME_LIMIT, scenario: toml };
  await page.evaluate((on) => window.rotorpath.set("plots", on), c.plots);
  const live = await fly(page, { ...options, playback: c.playback }, 40);
  const most = c.plots ? await fly(page, { ...options, playback: 16 }, 25) : null;
  const nat = c.plots ? native(c.n) : null;
  const row = {
    n: c.n,
    playback: c.playback,
    plots: c.plots,
    pace: paceOf(live.pace),
    pace_at_16: most ? paceOf(most.pace) : NaN,
    ui_ms_p50: pct(live.ui, 50),
    ui_ms_p95: pct(live.ui, 95),
    frame_gap_ms_max: Math.max(...live.iv),
    main_thread_ms_per_tick_max: live.main.max_tick_ms,
    main_thread_ms_per_sec: live.main.main_ms / (live.pace.length ? (live.pace[live.pace.length - 1][0] - live.pace[0][0]) / 1000 : NaN),
    frame_interval_ms_p50: pct(live.iv, 50),
    baseline_frame_gap_ms_max: Math.max(...baseline),
    wasm_us_per_vehicle_sec: most?.e.cost_us_per_vehicle_sec ?? NaN,
    native_us_per_vehicle_sec: nat?.us_per_vehicle_sec ?? NaN,
    ratio: nat && most ? most.e.cost_us_per_vehicle_sec / nat.us_per_vehicle_sec : NaN,
    converged_at_end: live.e.converged,
    sim_secs_reached: live.e.time_secs,
  };
  rows.push(row);
  console.log(JSON.stringify(row));
}
await close();
server.kill();
fs.writeFileSync(
  path.join(OUT, "ensemble-bench.json"),
  JSON.stringify({ cores, baseline: { ui_ms_p50: pct(base.ui, 50), frame_interval_ms_p50: pct(base.iv, 50), frame_gap_ms_max: Math.max(...base.iv) }, rows }, null, 2),
);
const f = (x, d = 2) => (Number.isFinite(x) ? x.toFixed(d) : "—");
console.log(`\n${cores} cores (${Math.max(1, cores - 1)} worker), Chromium WebGL2 on SwiftShader\n`);
console.log(`The page without an ensemble (the flight playing): UI frame p50 ${f(pct(base.ui, 50), 1)} ms, frame interval p50 ${f(pct(base.iv, 50), 0)} ms, longest ${f(Math.max(...base.iv), 0)} ms.\n`);
console.log("| vehicles | playback | plots | pace got | most at 16× | UI frame p50 / p95 | longest frame gap (without) | longest tick on the main thread | wasm µs/vehicle-s | native | wasm/native |");
console.log("|---|---|---|---|---|---|---|---|---|---|---|");
for (const r of rows) {
  console.log(
    `| ${r.n} | ${r.playback}× | ${r.plots ? "on" : "off"} | ${f(r.pace)}× | ${f(r.pace_at_16)}× | ${f(r.ui_ms_p50, 1)} / ${f(r.ui_ms_p95, 1)} ms | ${f(r.frame_gap_ms_max, 0)} ms (${f(r.baseline_frame_gap_ms_max, 0)}) | ${f(r.main_thread_ms_per_tick_max, 1)} ms | ${f(r.wasm_us_per_vehicle_sec, 0)} | ${f(r.native_us_per_vehicle_sec, 0)} | ${f(r.ratio)} |`,
  );
}
