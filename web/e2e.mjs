// End-to-end test of the page (playwright-core, no browser download) in Debian's headless
// Chromium, once on WebGL2 and once on WebGPU (SwiftShader), and in Debian's Firefox ESR on
// WebGL2 (llvmpipe), headed on an Xvfb display this script starts, driven over WebDriver BiDi;
// the same checks in each (touch over CDP in Chromium, over BiDi input actions in Firefox). Checks: the canvas shows the
// quad, the path and a plot (pixels, not just "no panic"); state().t advances near real time;
// set("k1", …) changes the flight; load_scenario(paper) matches the native CSV; bad input gives
// error strings, never a panic; set("compare", "lee") flies a second vehicle whose state is
// finite, at the same time and elsewhere, and whose trail shows on the canvas; no request
// leaves the origin; the convergence atlas computed in the page's Web Workers equals the CLI's
// `rotorpath atlas` file byte for byte, fills in progressively, keeps frames coming (p95 of
// requestAnimationFrame intervals during the run), flies a cell, exports a PNG, and rejects
// bad options with one line; the drawing section (below): the path's segments stay on the GPU while the
// flight goes on and the trail ring holds every sample, the vehicle is readable at 1280×800
// and its thrust arrow red while T < 0 and green after, space/r/s drive the flight from the
// keyboard, and at a 390×844 phone viewport the page shows the scene, a finger drag turns the
// camera and a pinch zooms it (out/screenshot-<backend>-phone.png). Saves out/screenshot-<backend>.png
// (web/screenshot.png with ROTORPATH_UPDATE_SCREENSHOT=1) and
// writes measurements to out/e2e-<backend>.json.
//
// Env: ROTORPATH_NATIVE_CSV (CSV of `rotorpath simulate assets/scenarios/paper.toml`),
//      ROTORPATH_E2E_BACKENDS (default "webgl2,webgpu,firefox-webgl2"), ROTORPATH_E2E_PORT (default: any free port),
//      ROTORPATH_NATIVE_ATLAS_CSV (`rotorpath atlas assets/scenarios/paper.toml --x tilt:0:180:4
//      --y azimuth:0:360:4 --controller paper,lee --out F`, made by web/test.sh),
//      ROTORPATH_NATIVE_REPLAY_DIR (the CSVs of `rotorpath simulate` for REPLAYS below, named
//      <name>.csv, made by web/test.sh; default out/replay),
//      ROTORPATH_E2E_ATLAS_BENCH=N (also time an N×N tilt×azimuth paper atlas: a measurement,
//      not a check), CHROMIUM (default /usr/bin/chromium), FIREFOX (default /usr/bin/firefox-esr).
import { chromium, firefox } from "playwright-core";
import { spawn } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import zlib from "node:zlib";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
// Port 0: the server takes any free port (several runs may share a machine).
const PORT = Number(process.env.ROTORPATH_E2E_PORT || 0);
let ORIGIN = "";
const CSV = process.env.ROTORPATH_NATIVE_CSV || path.join(ROOT, "out", "paper-native.csv");
const ATLAS_CSV = process.env.ROTORPATH_NATIVE_ATLAS_CSV || path.join(ROOT, "out", "atlas-native.csv");
const ATLAS_BENCH = Number(process.env.ROTORPATH_E2E_ATLAS_BENCH || 0);
const REPLAY_DIR = process.env.ROTORPATH_NATIVE_REPLAY_DIR || path.join(ROOT, "out", "replay");
// Replays (issue 20, item 6): each scenario's share link opened by a fresh page load, flown
// `secs` from its start, its CSV export against the CLI's rows bit for bit. Two shipped
// scenarios (another path, another controller) and one with turbulence and sensor noise;
// web/test.sh writes REPLAY_DIR/<name>.csv with `rotorpath simulate <file>`.
const REPLAYS = [
  { name: "circle", file: "assets/scenarios/circle.toml", secs: 3 },
  { name: "lee-case1", file: "assets/scenarios/lee-case1.toml", secs: 3 },
  { name: "turbulence-noise", file: "tests/scenarios/turbulence-noise.toml", secs: 3 },
];
// The grid of the atlas check; web/test.sh writes ATLAS_CSV with the same one.
const ATLAS_GRID = { x: "tilt:0:180:4", y: "azimuth:0:360:4", controllers: ["paper", "lee"] };
const BACKENDS = (process.env.ROTORPATH_E2E_BACKENDS || "webgl2,webgpu,firefox-webgl2").split(",").filter(Boolean);
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const FIREFOX = process.env.FIREFOX || "/usr/bin/firefox-esr";
const OUT = path.join(ROOT, "out");

const BASE_ARGS = [
  "--no-sandbox",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--window-size=1280,800",
];
// Without all of these the WebGPU adapter exists but the canvas stays blank (web-stack.md).
const WEBGPU_ARGS = [
  "--enable-unsafe-webgpu",
  "--enable-unsafe-swiftshader",
  "--use-angle=swiftshader",
  "--enable-features=Vulkan",
  "--use-vulkan=swiftshader",
];
// The backends this test knows: the browser, and what eframe's wgpu must report running on.
// Firefox runs headed on an Xvfb display: headless Firefox has no WebGL2 here (the page shows
// its error panel), under Xvfb it renders WebGL2 on Mesa's llvmpipe. Firefox ESR has no
// WebGPU on Linux (navigator.gpu is undefined), so there is no firefox-webgpu.
const BACKEND_KINDS = {
  webgl2: { browser: "chromium", args: [], wgpu: /gl/i },
  webgpu: { browser: "chromium", args: WEBGPU_ARGS, wgpu: /webgpu/i },
  "firefox-webgl2": { browser: "firefox", wgpu: /gl/i },
};
const isFirefox = (backend) => BACKEND_KINDS[backend]?.browser === "firefox";
// Backends to run with the trimmed set of checks (for a CI short of time): all checks but the
// frame-cost measurement with the comparison flying and the 16×16 atlas's frame pacing (with
// its no-atlas baseline), which take ~20 s of a Firefox pass. Each one left out says so.
const TRIM = new Set((process.env.ROTORPATH_E2E_TRIM || "").split(",").filter(Boolean));
const TRIM_REASON = "trimmed: ROTORPATH_E2E_TRIM";

let passed = 0;
let failed = 0;
let skipped = 0;
// A check that does not apply here, said so with the reason (never skipped silently).
function skip(name, reason) {
  skipped++;
  console.log(`skip - ${name} (${reason})`);
}
function check(name, ok, detail = "") {
  if (ok) {
    passed++;
    console.log(`ok - ${name}${detail ? " (" + detail + ")" : ""}`);
  } else {
    failed++;
    console.log(`FAIL - ${name}${detail ? " (" + detail + ")" : ""}`);
  }
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function startServer() {
  // The page as deployed: dist/ (web/build.sh), precompressed files included.
  const server = spawn("python3", [path.join(ROOT, "web", "server.py"), String(PORT), path.join(ROOT, "dist")], {
    stdio: ["ignore", "pipe", "inherit"],
  });
  await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error("server did not start")), 10000);
    server.stdout.on("data", (d) => {
      const m = /serving rotorpath on (http:\/\/127\.0\.0\.1:\d+)\//.exec(String(d));
      if (m) {
        ORIGIN = m[1];
        clearTimeout(timer);
        resolve();
      }
    });
    server.on("exit", (code) => reject(new Error(`server exited with ${code}`)));
  });
  return server;
}

function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  return lines.slice(1).map((l) => {
    const cells = l.split(",").map(Number);
    return Object.fromEntries(header.map((h, i) => [h, cells[i]]));
  });
}

// Count pixels of the colours the scene and plots use (render/mesh.rs colors, ui/plots.rs).
async function pixelCounts(page, png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let rotor = 0, pathPx = 0, v4 = 0, compare = 0, lit = 0, thrustNeg = 0, thrustPos = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], gg = d[i + 1], b = d[i + 2];
      // Front rotors (255,110,20), shaded 45–100 %.
      if (r > 100 && gg > 0.33 * r && gg < 0.55 * r && b < 0.2 * r) rotor++;
      // Path ribbon (255,215,0), unlit.
      if (r > 235 && gg > 195 && gg < 235 && b < 40) pathPx++;
      // V4 line (230,60,230).
      if (Math.abs(r - 230) < 30 && Math.abs(gg - 60) < 35 && Math.abs(b - 230) < 30) v4++;
      // The comparison's trail (255,90,170), unlit (also its plot lines: count with plots off).
      if (r > 235 && gg > 70 && gg < 110 && b > 150 && b < 190) compare++;
      // Thrust arrow, T < 0 (255,0,60) and T ≥ 0 (120,255,160), shaded 45–100 %.
      if (r > 100 && gg < 0.06 * r && b > 0.15 * r && b < 0.33 * r) thrustNeg++;
      if (gg > 100 && r > 0.38 * gg && r < 0.56 * gg && b > 0.53 * gg && b < 0.72 * gg) thrustPos++;
      if (r + gg + b > 60) lit++;
    }
    return { rotor, path: pathPx, v4, compare, lit, thrustNeg, thrustPos, total: d.length / 4 };
  }, png.toString("base64"));
}

async function measureFrames(page) {
  return page.evaluate(async () => {
    const ui = [];
    const step = [];
    const intervals = [];
    let last = performance.now();
    await new Promise((resolve) => {
      const tick = () => {
        const now = performance.now();
        intervals.push(now - last);
        last = now;
        const st = window.rotorpath.state();
        ui.push(st.last_frame_ms - st.last_step_ms);
        step.push(st.last_step_ms);
        if (intervals.length < 60) requestAnimationFrame(tick); else resolve();
      };
      requestAnimationFrame(tick);
    });
    const sorted = (xs) => [...xs].sort((a, b) => a - b);
    const median = (xs) => sorted(xs)[Math.floor(xs.length / 2)];
    const min = (xs) => sorted(xs)[0];
    // Cost of one physics step (one dt of flight): the paper's 10 s flown from its start in
    // 10 × step(1000), best of 5 and mean. Whole flights, because Firefox's clock ticks in 1 ms
    // (500 steps of the running flight, as timed before, take ~0.3 ms: Firefox read 0 µs);
    // from the start, so that each run does the same work. The flight is left flown to its
    // end, plots full.
    const r = window.rotorpath;
    r.pause();
    let perStep = Infinity;
    let total = 0;
    const flownTo = [];
    for (let k = 0; k < 5; k++) {
      r.reset();
      const t0 = performance.now();
      for (let j = 0; j < 10; j++) r.step(1000);
      const ms = performance.now() - t0;
      perStep = Math.min(perStep, ms / 10000);
      total += ms;
      const st = r.state();
      flownTo.push([st.t, st.steps]);
    }
    r.play();
    return {
      step_cost_flown_to: flownTo,
      step_cost_ms_mean: total / 50000,
      ui_plots_scene_ms_median: median(ui.slice(2)),
      ui_plots_scene_ms_min: min(ui.slice(2)),
      step_ms_per_frame_median: median(step.slice(2)),
      frame_interval_ms_median: median(intervals.slice(2)),
      step_cost_ms: perStep,
      // At 60 frames/s and 1 kHz physics a frame takes 16.7 steps.
      sim_plus_plots_ms_at_60fps: median(ui.slice(2)) + (perStep * 1000) / 60,
    };
});
}

// ---- Drawing, the vehicle, any screen (issue 11, items 6–8) ----
// The path's segments are uploaded once and stay on the GPU while the flight goes on; the
// trail ring holds every telemetry sample; the vehicle is large enough to read at 1280×800 and
// its thrust arrow shows the sign (red while T < 0 at the paper's start, green once it lifts);
// space, r and s drive the flight from the keyboard; at 390×844 the page shows the scene, a
// finger drag turns the camera and a pinch zooms.
async function drawingChecks(page, context, backend, results) {
  // The GPU's copies follow the flight: a few frames of flying, then compare.
  await page.evaluate(() => { window.rotorpath.reset(); window.rotorpath.play(); });
  await sleep(600);
  const v0 = await page.evaluate(() => window.rotorpath.view());
  await sleep(1500);
  await page.evaluate(() => window.rotorpath.pause());
  await sleep(400);
  const v1 = await page.evaluate(() => window.rotorpath.view());
  results.gpu_held = { before: v0, after: v1 };
  check(
    `${backend}: the path's segments stay on the GPU while the flight goes on`,
    v1.path_version === v1.path_segments_version && v1.path_version === v0.path_version && v1.path_version >= 1,
    `GPU holds path v${v1.path_version} (app v${v1.path_segments_version}; v${v0.path_version} 1.5 s before)`,
  );
  check(
    `${backend}: the trail ring on the GPU holds every sample`,
    v1.trail_pushed === v1.telemetry_pushed && v1.telemetry_pushed > v0.telemetry_pushed,
    `${v1.trail_pushed} of ${v1.telemetry_pushed} samples (${v0.telemetry_pushed} before)`,
  );

  // The vehicle at the start (T(0) < 0): plots off so that no plot line shares a colour.
  await page.evaluate(() => { const r = window.rotorpath; r.reset(); r.set("plots", 0); });
  await sleep(700);
  const t0 = await page.evaluate(() => window.rotorpath.state());
  const startPx = await pixelCounts(page, await page.screenshot({ path: path.join(OUT, `screenshot-${backend}-start.png`) }));
  await page.evaluate(() => window.rotorpath.step(3000));
  await sleep(700);
  const t3 = await page.evaluate(() => window.rotorpath.state());
  const laterPx = await pixelCounts(page, await page.screenshot());
  await page.evaluate(() => window.rotorpath.set("plots", 1));
  results.vehicle_pixels = { start: startPx, at_3s: laterPx };
  check(
    `${backend}: the vehicle is readable at 1280×800`,
    startPx.rotor > 250,
    `${startPx.rotor} front-rotor px (main view and close-up)`,
  );
  check(
    `${backend}: the thrust arrow is red while T < 0`,
    t0.T < 0 && startPx.thrustNeg > 30 && startPx.thrustPos < 10,
    `T = ${t0.T.toFixed(1)} N: ${startPx.thrustNeg} red px, ${startPx.thrustPos} green px`,
  );
  check(
    `${backend}: the thrust arrow is green once T > 0`,
    t3.T > 0 && laterPx.thrustPos > 30 && laterPx.thrustNeg < 10,
    `T = ${t3.T.toFixed(1)} N at t = ${t3.t.toFixed(2)} s: ${laterPx.thrustPos} green px, ${laterPx.thrustNeg} red px`,
  );

  // Keyboard: with the scene clicked (no widget focused), space plays/pauses, r resets, s steps
  // one dt (dopri5 may take it in a few steps of its own; state().t stays on the output grid).
  await page.mouse.click(700, 200);
  await sleep(300);
  const keys = [];
  // Frames come a second apart on a loaded machine: wait for two to pass after each key.
  const framesPass = async (n) => {
    const f0 = await page.evaluate(() => window.rotorpath.state().frames);
    await page.waitForFunction((f) => window.rotorpath.state().frames >= f, f0 + n, { timeout: 15000 });
  };
  const readKey = async (key) => {
    await page.keyboard.press(key);
    await framesPass(2);
    const s = await page.evaluate(() => window.rotorpath.state());
    keys.push({ key, running: s.running, t: s.t, steps: s.steps });
    return s;
  };
  const before = await page.evaluate(() => window.rotorpath.state());
  const afterSpace = await readKey("Space");
  const afterSpace2 = await readKey("Space");
  const afterR = await readKey("r");
  const afterS = await readKey("s");
  results.keyboard = keys;
  check(
    `${backend}: keyboard: space plays and pauses, r resets, s steps`,
    !before.running && afterSpace.running && !afterSpace2.running && afterR.t === 0 && afterR.steps === 0 && afterS.steps >= 1 && afterS.steps <= 3 && !afterS.running,
    keys.map((k) => `${k.key}: ${k.running ? "running" : "paused"} t=${k.t} steps=${k.steps}`).join(", "),
  );

  // A phone: 390×844 with touch, in a page of its own.
  const phone = await context.newPage();
  try {
    await phone.setViewportSize({ width: 390, height: 844 });
    await phone.goto(ORIGIN + "/", { waitUntil: "load" });
    await phone.waitForFunction(() => window.rotorpath && window.rotorpathFirstFrameMs !== undefined, null, { timeout: 60000 });
    await phone.evaluate(() => window.rotorpath.pause());
    await sleep(800);
    const shot = await phone.screenshot({ path: path.join(OUT, `screenshot-${backend}-phone.png`) });
    const px = await pixelCounts(phone, shot);
    results.phone_pixels = px;
    check(`${backend}: at 390×844 the scene shows the vehicle and the path`, px.rotor > 40 && px.path > 100, `${px.rotor} front-rotor px, ${px.path} path px`);
    const gesture = await touchGestures(context, phone, backend);
    const cam0 = await phone.evaluate(() => window.rotorpath.view());
    await gesture(Array.from({ length: 7 }, (_, k) => [[150 + 20 * k, 400]]));
    await sleep(300);
    const cam1 = await phone.evaluate(() => window.rotorpath.view());
    await gesture(Array.from({ length: 7 }, (_, k) => [[195, 380 - 15 * k], [195, 420 + 15 * k]]));
    await sleep(300);
    const cam2 = await phone.evaluate(() => window.rotorpath.view());
    results.touch = { cam0, cam1, cam2 };
    check(`${backend}: a finger drag turns the camera`, Math.abs(cam1.yaw - cam0.yaw) > 0.2, `yaw ${cam0.yaw.toFixed(3)} → ${cam1.yaw.toFixed(3)}`);
    check(`${backend}: a pinch apart zooms in`, cam2.distance < cam1.distance * 0.8, `distance ${cam1.distance.toFixed(1)} → ${cam2.distance.toFixed(1)} m`);
    check(`${backend}: the phone page did not panic`, !(await phone.evaluate(() => window.rotorpath.has_panicked())));
  } finally {
    await phone.close();
  }
}

// Run an atlas in the page while measuring requestAnimationFrame intervals and sampling the
// app's progress (rows in) every 20 ms: {rows, error, secs, intervals, progress, csv}.
async function runAtlas(page, options) {
  return page.evaluate(async (options) => {
    const intervals = [];
    const progress = [];
    let last = performance.now();
    let running = true;
    const tick = () => {
      const now = performance.now();
      intervals.push(now - last);
      last = now;
      if (running) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    // Progress on a timer, not per frame: on a loaded machine frames may be a second apart.
    const sampler = setInterval(() => {
      const a = window.rotorpath.state().atlas;
      if (a) progress.push(a.done);
    }, 20);
    const t0 = performance.now();
    let rows = null;
    let error = null;
    try {
      rows = await window.rotorpath.atlas(options);
    } catch (e) {
      error = e instanceof Error ? e.message : "not an Error: " + String(e);
    }
    const secs = (performance.now() - t0) / 1000;
    // One more frame, so the interval spanning the run's end counts (a run may be shorter
    // than a software-rendered frame).
    await new Promise((resolve) => requestAnimationFrame(() => resolve()));
    running = false;
    clearInterval(sampler);
    const workers = options.workers ?? Math.max(1, navigator.hardwareConcurrency - 1);
    return { rows, error, secs, intervals, progress, csv: window.rotorpath.atlas_csv(), workers };
  }, options);
}

// The p-th percentile (0..100) of xs.
function percentile(xs, p) {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor((p / 100) * s.length))] : NaN;
}

// Rows of an atlas CSV (after its `# ` header lines) as {column: text}.
function readAtlasCsv(text) {
  const lines = text.split("\n").filter((l) => l && !l.startsWith("# "));
  const header = lines[0].split(",");
  return { header, rows: lines.slice(1).map((l) => Object.fromEntries(l.split(",").map((v, i) => [header[i], v]))) };
}

// The page's row objects against the CLI's rows: every field, numbers to the bit.
function compareAtlasRows(pageRows, native) {
  const strings = new Set(["controller", "stop", "method"]);
  if (!Array.isArray(pageRows) || pageRows.length !== native.rows.length) {
    return `${pageRows?.length} rows in the page, ${native.rows.length} in the CLI's file`;
  }
  for (let k = 0; k < native.rows.length; k++) {
    for (const col of native.header) {
      const want = native.rows[k][col];
      const got = pageRows[k][col];
      const same = want === "" ? got === null : strings.has(col) ? got === want : Object.is(got, Number(want));
      if (!same) return `row ${k} ${col}: page ${got}, CLI ${want}`;
    }
  }
  return null;
}

async function atlasChecks(page, backend, results) {
  const toml = fs.readFileSync(path.join(ROOT, "assets", "scenarios", "paper.toml"), "utf8");
  // The page as a user leaves it: the paper flight playing, plots on, the atlas window open.
  await page.evaluate((t) => {
    window.rotorpath.load_scenario(t);
    window.rotorpath.set("compare", "lee");
    window.rotorpath.play();
  }, toml);
  // Frames are judged (unless trimmed) on a larger atlas (16 × 16, paper, a few seconds): the
  // 4 × 4 one finishes within a frame or two.
  const pacing = !TRIM.has(backend);
  const run = await runAtlas(page, { ...ATLAS_GRID, scenario: toml });
  results.atlas = { secs: run.secs, workers: run.workers };
  // The same page without an atlas running, its window open on the 4 × 4 result: on
  // SwiftShader one painted frame of this page alone takes longer than 50 ms, so the run's
  // frames are judged against this baseline too (with the window in both, since the window
  // itself costs the software renderer a share of the frame).
  const base = !pacing ? [] : (await page.evaluate(async () => {
    const iv = [];
    let last = performance.now();
    const end = last + 3000;
    await new Promise((resolve) => {
      const tick = () => {
        const now = performance.now();
        iv.push(now - last);
        last = now;
        if (now < end) requestAnimationFrame(tick); else resolve();
      };
      requestAnimationFrame(tick);
    });
    return iv;
  })).slice(1);
  if (pacing) {
    // Frames are judged on a larger atlas (16 × 16, paper, a few seconds): the 4 × 4 one
    // finishes within a frame or two (and a 12 × 12 one took 1.4 s on WebGPU, two frames).
    const long = await runAtlas(page, { x: "tilt:0:180:16", y: "azimuth:0:360:16", controllers: ["paper"], scenario: toml });
    const iv = long.intervals.slice(1);
    Object.assign(results.atlas, {
      secs_16x16: long.secs,
      frames: iv.length,
      frame_interval_ms_p50: percentile(iv, 50),
      frame_interval_ms_p95: percentile(iv, 95),
      frame_interval_ms_max: Math.max(...iv),
      baseline_frame_interval_ms_p50: percentile(base, 50),
      baseline_frame_interval_ms_p95: percentile(base, 95),
    });
    console.log(
      `# ${backend}: atlas 4×4×2 in ${run.secs.toFixed(2)} s, 16×16 in ${long.secs.toFixed(2)} s on ${run.workers} workers; frame interval ` +
        `p50 ${results.atlas.frame_interval_ms_p50.toFixed(1)} ms, p95 ${results.atlas.frame_interval_ms_p95.toFixed(1)} ms, ` +
        `max ${results.atlas.frame_interval_ms_max.toFixed(1)} ms over ${iv.length} frames; without an atlas ` +
        `p50 ${results.atlas.baseline_frame_interval_ms_p50.toFixed(1)} ms, p95 ${results.atlas.baseline_frame_interval_ms_p95.toFixed(1)} ms`,
    );
  } else {
    console.log(`# ${backend}: atlas 4×4×2 in ${run.secs.toFixed(2)} s on ${run.workers} workers`);
  }
  if (!fs.existsSync(ATLAS_CSV)) {
    check(`${backend}: native atlas CSV present for comparison`, false, ATLAS_CSV);
  } else {
    const nativeText = fs.readFileSync(ATLAS_CSV, "utf8");
    const diff = run.error ?? compareAtlasRows(run.rows, readAtlasCsv(nativeText));
    check(`${backend}: atlas rows in the page equal the CLI's, field by field`, diff === null, diff ?? `${run.rows.length} rows`);
    let firstDiff = "";
    if (run.csv !== nativeText && typeof run.csv === "string") {
      const i = [...run.csv].findIndex((ch, j) => ch !== nativeText[j]);
      firstDiff = `first difference at byte ${i}: ${JSON.stringify(run.csv.slice(Math.max(0, i - 20), i + 20))}`;
    }
    check(`${backend}: atlas_csv() is the CLI's file byte for byte`, run.csv === nativeText, firstDiff || `${nativeText.length} bytes`);
    // More workers than the default (cells handed out in another order): the same file.
    const three = await runAtlas(page, { ...ATLAS_GRID, scenario: toml, workers: 3 });
    check(
      `${backend}: the same atlas on 3 workers (option workers) is the CLI's file byte for byte`,
      three.error === null && three.csv === nativeText,
      three.error ?? `${three.rows.length} rows in ${three.secs.toFixed(2)} s`,
    );
  }
  const partial = run.progress.filter((d) => d > 0 && d < ATLAS_GRID.controllers.length * 16);
  // Sampled every 20 ms on the main thread, which also paints (a software-rendered frame takes
  // 0.2–0.5 s here): a run that finishes within a few samples cannot show partial progress
  // (fast since the app's wasm is built at opt-level 3), so the check asks for it only when the
  // sampler ran at least five times during the run.
  const sampled = run.progress.length;
  check(
    `${backend}: the atlas fills in progressively`,
    run.rows?.length === 32 && (partial.length > 0 || sampled < 5),
    `rows in, sampled every 20 ms: ${[...new Set(run.progress)].join(",")} (${sampled} samples over ${run.secs?.toFixed(2)} s)`,
  );
  // The goal is p95 ≤ 50 ms; where painting one frame already takes longer (SwiftShader on
  // two busy cores), the run may not slow frames beyond 4× the page without it (the worker
  // shares the cores with the renderer and, here, other builds). Cells on the main thread would
  // stop frames for the whole run (one interval spanning it, far above the bound), and at
  // least two frames must arrive during it.
  const frameCheck = `${backend}: frames keep coming while the atlas runs (p95 interval ≤ 50 ms, or ≤ 4× the page without an atlas)`;
  if (pacing) {
    const bound = Math.max(50, 4 * results.atlas.baseline_frame_interval_ms_p95);
    check(
      frameCheck,
      results.atlas.frame_interval_ms_p95 <= bound && results.atlas.frames >= 2,
      `p95 ${results.atlas.frame_interval_ms_p95.toFixed(1)} ms over ${results.atlas.frames} frames, bound ${bound.toFixed(1)} ms`,
    );
  } else {
    skip(frameCheck, TRIM_REASON);
  }

  // Export and fly: the PNG decodes; a cell flies its start with the comparison beside it.
  const after = await page.evaluate(async () => {
    const r = window.rotorpath;
    const png = r.atlas_png();
    let size = null;
    try {
      const bmp = await createImageBitmap(new Blob([png], { type: "image/png" }));
      size = [bmp.width, bmp.height];
    } catch (e) {
      size = String(e);
    }
    const fly = r.atlas_fly(0, 3, 0); // paper, tilt 180°, azimuth 0°: the paper's own attitude
    r.pause();
    r.step(100);
    const s = r.state();
    return { size, fly, scenario: s.scenario, t: s.t, compare: s.compare && s.compare.name, bad: r.atlas_fly(5, 0, 0) };
  });
  check(
    `${backend}: the atlas exports a PNG of the heat maps`,
    Array.isArray(after.size) && after.size[0] > 100 && after.size[1] > 50,
    JSON.stringify(after.size),
  );
  check(
    `${backend}: atlas_fly flies the cell's start, the comparison beside it`,
    after.fly === null && /\(paper\)$/.test(after.scenario) && after.t > 0 && after.compare === "lee" && typeof after.bad === "string",
    `${after.scenario}, t ${after.t}, compare ${after.compare}; bad: ${String(after.bad).slice(0, 50)}`,
  );

  // Bad options: the Promise rejects with one line naming the problem.
  const bad = await page.evaluate(async () => {
    const tries = [
      [{ x: "spin:0:1:4", y: "azimuth:0:360:4" }, "unknown axis `spin`"],
      [{ x: "tilt:0:180:0", y: "azimuth:0:360:4" }, "N must be within 1 … 512"],
      [{ x: "tilt:0:180:4", y: "azimuth:0:360:513" }, "N must be within 1 … 512 (got 513)"],
      [{ x: "tilt:0:180:512", y: "azimuth:0:360:512" }, "512 × 512 cells × 1 controller = 262144 rows, more than the 65536 the page holds"],
      [{ x: "tilt:0:180:4", y: "azimuth:0:360:4", controllers: ["pid"] }, "controllers: unknown controller `pid`"],
      [{ x: "tilt:90:10:4", y: "azimuth:0:360:4" }, "LO must be below HI"],
      [{ x: "tilt:0:180:4" }, "y must be an axis"],
      [{ x: "tilt:0:180:4", y: "azimuth:0:360:4", speed: 3 }, "unknown option `speed`"],
      [{ x: "tilt:0:180:4", y: "azimuth:0:360:4", workers: 0 }, "workers must be a whole number within 1 … 64 (got 0)"],
      [{ x: "tilt:0:180:4", y: "azimuth:0:360:4", workers: 2.5 }, "workers must be a whole number within 1 … 64 (got 2.5)"],
      [{ x: "tilt:0:180:4", y: "azimuth:0:360:4", workers: "2" }, "workers must be a whole number"],
      [{ x: "tilt:0:180:4", y: "azimuth:0:360:4", scenario: "dt = [" }, "scenario: "],
      ["tilt", "takes an object"],
    ];
    const out = [];
    for (const [opts, want] of tries) {
      try {
        await window.rotorpath.atlas(opts);
        out.push({ want, got: "resolved" });
      } catch (e) {
        out.push({ want, got: e instanceof Error ? e.message : "not an Error: " + String(e) });
      }
    }
    return { out, panicked: window.rotorpath.has_panicked() };
  });
  const wrong = bad.out.filter((r) => !(r.got.startsWith("atlas: ") && r.got.includes(r.want) && !r.got.includes("\n")));
  check(
    `${backend}: bad atlas options reject with one line naming the problem`,
    wrong.length === 0 && !bad.panicked,
    wrong.length ? JSON.stringify(wrong[0]) : bad.out.map((r) => r.got.slice(0, 48)).join(" | "),
  );
  await page.evaluate(() => window.rotorpath.set("compare", "none"));

  if (ATLAS_BENCH > 0) {
    const n = ATLAS_BENCH;
    // The default (one worker per core but one), then a worker on every core.
    const cores = await page.evaluate(() => navigator.hardwareConcurrency);
    results.atlas_bench = [];
    for (const workers of [undefined, cores]) {
      const bench = await runAtlas(page, { x: `tilt:0:180:${n}`, y: `azimuth:0:360:${n}`, controllers: ["paper"], scenario: toml, workers });
      const biv = bench.intervals.slice(1);
      results.atlas_bench.push({ n, secs: bench.secs, error: bench.error, workers: bench.workers, frame_interval_ms_p95: percentile(biv, 95) });
      console.log(
        `# ${backend}: atlas ${n}×${n} paper in ${bench.secs.toFixed(2)} s on ${bench.workers} workers` +
          (bench.error ? ` (error: ${bench.error})` : "") + `; frame interval p95 ${percentile(biv, 95).toFixed(1)} ms`,
      );
    }
  }
}

// ---- Browsers: Chromium headless, Firefox under Xvfb over WebDriver BiDi ----

// playwright-core runs its server in this process; `toImpl` (what playwright's own tests use)
// reaches the server-side object behind a client object, here the BiDi session to Firefox.
function serverSide(obj) {
  const impl = obj?._connection?.toImpl?.(obj);
  if (!impl) throw new Error("playwright-core's in-process server is out of reach (its internals changed: see runBackend's Firefox shim)");
  return impl;
}

// Two gaps between playwright-core 1.65.2's WebDriver BiDi client and Firefox ESR 153, bridged
// on the client's BiDi session class (every session, the browser's and each page's):
// 1. playwright sends `emulation.setMediaFeaturesOverride` (prefers-color-scheme) when it
//    creates a browser context; Firefox ESR 153 has no such command, so every newContext fails
//    with "unknown command". The page does not read prefers-color-scheme: that one command,
//    only when Firefox refuses it as unknown, is answered as if applied.
// 2. playwright reports a download only when browsingContext.downloadWillBegin/downloadEnd
//    carry a `download` id (newer BiDi) or a navigation; Firefox ESR 153 sends neither (a blob:
//    link's click has `navigation: null`), so page.waitForEvent("download") never fires though
//    Firefox saved the file. The blob: URL is unique per download and is in both events: it
//    serves as the id.
function bridgeFirefoxEsr(browser) {
  const session = serverSide(browser)._browserSession;
  const proto = session && Object.getPrototypeOf(session);
  if (typeof proto?.send !== "function" || typeof proto?.dispatchMessage !== "function") {
    throw new Error("playwright-core's BiDi session has no send()/dispatchMessage(): the Firefox bridge needs updating");
  }
  if (proto.rotorpathBridged) return;
  const send = proto.send;
  proto.send = async function (method, params) {
    try {
      return await send.call(this, method, params);
    } catch (e) {
      if (method === "emulation.setMediaFeaturesOverride" && /unknown command/.test(String(e))) return {};
      throw e;
    }
  };
  const dispatchMessage = proto.dispatchMessage;
  proto.dispatchMessage = function (message) {
    const m = message?.method;
    if ((m === "browsingContext.downloadWillBegin" || m === "browsingContext.downloadEnd") && message.params && message.params.download === undefined && !message.params.navigation) {
      message = { ...message, params: { ...message.params, download: message.params.url } };
    }
    return dispatchMessage.call(this, message);
  };
  proto.rotorpathBridged = true;
}

// An X display for headed Firefox: Xvfb picks a free display number (-displayfd), so that
// several runs may share the machine. Resolves to {display, stop}; stop() resolves once it exited.
async function startXvfb() {
  const xvfb = spawn("Xvfb", ["-displayfd", "3", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"], {
    stdio: ["ignore", "ignore", "pipe", "pipe"],
  });
  let stderr = "";
  xvfb.stderr.on("data", (d) => (stderr += d));
  const display = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`Xvfb gave no display within 10 s: ${stderr.trim().split("\n").pop()}`)), 10000);
    xvfb.stdio[3].on("data", (d) => {
      clearTimeout(timer);
      resolve(":" + String(d).trim());
    });
    xvfb.on("error", (e) => reject(new Error(`cannot start Xvfb (web/setup.sh --test installs it): ${e.message}`)));
    xvfb.on("exit", (code) => reject(new Error(`Xvfb exited with ${code}: ${stderr.trim().split("\n").pop()}`)));
  });
  // Waits for the exit, so that this process reaps Xvfb (a container's PID 1 may not).
  const stop = () =>
    new Promise((resolve) => {
      if (xvfb.exitCode !== null || xvfb.signalCode !== null) return resolve();
      xvfb.once("exit", () => resolve());
      xvfb.kill();
      setTimeout(resolve, 3000);
    });
  return { display, stop };
}

// Launch the backend's browser: {context, close}.
async function launch(backend, display) {
  const kind = BACKEND_KINDS[backend];
  const exe = kind.browser === "firefox" ? FIREFOX : CHROMIUM;
  if (!fs.existsSync(exe)) {
    throw new Error(`${backend}: no ${kind.browser} at ${exe} (web/setup.sh --test installs Debian's; ${kind.browser === "firefox" ? "FIREFOX" : "CHROMIUM"}= names another)`);
  }
  if (kind.browser === "firefox") {
    const browser = await firefox.launch({
      channel: "moz-firefox", // stock Firefox over WebDriver BiDi (not playwright's patched build)
      executablePath: FIREFOX,
      headless: false,
      env: { ...process.env, DISPLAY: display },
    });
    bridgeFirefoxEsr(browser);
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    return { context, close: () => browser.close() };
  }
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "rotorpath-e2e-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: [...BASE_ARGS, ...kind.args],
    viewport: { width: 1280, height: 800 },
  });
  return {
    context,
    close: async () => {
      await context.close();
      fs.rmSync(userDataDir, { recursive: true, force: true });
    },
  };
}

// Touch gestures on `page`: an async function of frames, frames[k] the fingers' [x, y] at step
// k: the fingers go down at frames[0], move through the rest ~60 ms apart, and lift. Chromium:
// CDP's touch emulation; Firefox: WebDriver BiDi's touch pointers (input.performActions).
async function touchGestures(context, page, backend) {
  if (!isFirefox(backend)) {
    const cdp = await context.newCDPSession(page);
    await cdp.send("Emulation.setTouchEmulationEnabled", { enabled: true, maxTouchPoints: 5 });
    const touch = async (type, points) => {
      await cdp.send("Input.dispatchTouchEvent", { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
      await sleep(60);
    };
    return async (frames) => {
      await touch("touchStart", frames[0]);
      for (const f of frames.slice(1)) await touch("touchMove", f);
      await touch("touchEnd", []);
    };
  }
  const session = serverSide(page).delegate?._session;
  if (typeof session?.send !== "function") throw new Error("playwright-core's BiDi page session is out of reach: the touch driver needs updating");
  return async (frames) => {
    const actions = frames[0].map((_, i) => ({
      type: "pointer",
      id: `finger${i}`,
      parameters: { pointerType: "touch" },
      actions: [
        { type: "pointerMove", x: Math.round(frames[0][i][0]), y: Math.round(frames[0][i][1]), duration: 0 },
        { type: "pointerDown", button: 0 },
        ...frames.slice(1).map((f) => ({ type: "pointerMove", x: Math.round(f[i][0]), y: Math.round(f[i][1]), duration: 60 })),
        { type: "pointerUp", button: 0 },
      ],
    }));
    await session.send("input.performActions", { context: session.sessionId, actions });
    await session.send("input.releaseActions", { context: session.sessionId });
  };
}

async function runBackend(backend, display) {
  console.log(`# backend ${backend}`);
  const started = Date.now();
  const { context, close } = await launch(backend, display);
  const page = context.pages()[0] ?? (await context.newPage());
  const foreign = [];
  const consoleErrors = [];
  page.on("request", (req) => {
    const url = req.url();
    if (!url.startsWith(ORIGIN + "/") && !url.startsWith("data:") && !url.startsWith("blob:")) foreign.push(url);
  });
  page.on("console", (msg) => {
    if (msg.type() === "error") consoleErrors.push(msg.text());
  });
  page.on("pageerror", (err) => consoleErrors.push(String(err)));
  // WebGPU reports invalid shaders and pipelines as console warnings, and then draws nothing.
  const gpuErrors = [];
  page.on("console", (msg) => {
    if (/Invalid (ShaderModule|RenderPipeline|CommandBuffer)|Error while parsing WGSL/.test(msg.text())) gpuErrors.push(msg.text().split("\n")[0]);
  });
  const results = { backend, sections_secs: {} };
  // Wall time of each section of the pass, into results.sections_secs.
  let lapStart = started;
  const lap = (name) => {
    const now = Date.now();
    results.sections_secs[name] = (now - lapStart) / 1000;
    lapStart = now;
  };
  try {
    await page.goto(ORIGIN + "/", { waitUntil: "load" });
    await page.waitForFunction(() => window.rotorpath || window.rotorpathError, null, { timeout: 60000 });
    const startError = await page.evaluate(() => window.rotorpathError ?? null);
    const ua = await page.evaluate(() => navigator.userAgent);
    const version = (/(Firefox|Chrome)\/[\d.]+/.exec(ua) ?? [ua])[0];
    results.browser = version;
    console.log(`# ${backend}: ${version}`);
    check(`${backend}: app starts`, startError === null, startError ?? "");
    if (startError) return results;
    await page.waitForFunction(() => window.rotorpathFirstFrameMs !== undefined, null, { timeout: 30000 });
    results.first_frame_ms = await page.evaluate(() => window.rotorpathFirstFrameMs);
    console.log(`# ${backend}: first frame ${results.first_frame_ms.toFixed(0)} ms after navigation`);
    const s0 = await page.evaluate(() => window.rotorpath.state());
    results.wgpu_backend = s0.backend;
    check(`${backend}: eframe runs on ${backend}`, BACKEND_KINDS[backend].wgpu.test(String(s0.backend)), `wgpu backend ${s0.backend}`);
    if (isFirefox(backend)) {
      results.navigator_gpu = await page.evaluate(() => typeof navigator.gpu);
      skip(
        `${backend}: the page on WebGPU in Firefox`,
        results.navigator_gpu === "undefined" ? `${version} has no navigator.gpu here` : `navigator.gpu is ${results.navigator_gpu} now: a firefox-webgpu backend could be added`,
      );
    }

    lap("launch and first frame");
    // Real time: the wall clock drives the simulation at speed 1.
    await page.evaluate(() => { window.rotorpath.set("speed", 1); window.rotorpath.play(); });
    await sleep(1000);
    const a = await page.evaluate(() => [window.rotorpath.state().t, performance.now()]);
    await sleep(4000);
    const b = await page.evaluate(() => [window.rotorpath.state().t, performance.now()]);
    const rtf = (b[0] - a[0]) / ((b[1] - a[1]) / 1000);
    results.real_time_factor = rtf;
    check(`${backend}: state().t advances near real time`, rtf > 0.7 && rtf < 1.15, `×${rtf.toFixed(3)}`);

    // Frame cost while flying at 1 kHz physics with all plots open. Wall-clock timings on a
    // busy 2-core machine include preemption, so medians and minima are reported too.
    lap("real time");
    const frame = await measureFrames(page);
    Object.assign(results, frame);
    check(
      `${backend}: the step cost is timed on steps actually flown`,
      frame.step_cost_flown_to.every(([t, steps]) => t === 10 && steps > 1000 && steps === frame.step_cost_flown_to[0][1]) && frame.step_cost_ms > 0,
      `t, steps after each 10 × step(1000) from the start: ${frame.step_cost_flown_to.map(([t, n]) => `${t} s, ${n}`).join("; ")}`,
    );
    const report = (what, f) =>
      console.log(
        `# ${backend}${what}: ui+plots+scene ${f.ui_plots_scene_ms_median.toFixed(2)} ms/frame median ` +
          `(min ${f.ui_plots_scene_ms_min.toFixed(2)}), ${(f.step_cost_ms * 1000).toFixed(1)} µs/step (mean ${(f.step_cost_ms_mean * 1000).toFixed(1)}), ` +
          `sim+plots at 60 fps ${f.sim_plus_plots_ms_at_60fps.toFixed(2)} ms; frame interval ${f.frame_interval_ms_median.toFixed(1)} ms`,
      );
    report("", frame);

    // The same with a second vehicle (Lee's controller) flying beside: twice the physics, a
    // second trail and ghost, three more plot lines.
    if (TRIM.has(backend)) {
      skip(`${backend}: frame cost with compare=lee (a measurement)`, TRIM_REASON);
    } else {
      await page.evaluate(() => { window.rotorpath.set("compare", "lee"); window.rotorpath.play(); });
      await sleep(1500);
      const withCompare = await measureFrames(page);
      results.with_compare = withCompare;
      report(" with compare=lee", withCompare);
      await page.evaluate(() => window.rotorpath.set("compare", "none"));
    }

    lap("frame cost, alone and with compare=lee");
    // Pixels: quad (front rotors), path, and a plot (V4) are on the canvas.
    await page.evaluate(() => window.rotorpath.pause());
    await sleep(300);
    // Tests write only to out/; ROTORPATH_UPDATE_SCREENSHOT=1 refreshes the README's picture.
    const keep = backend === "webgpu" && process.env.ROTORPATH_UPDATE_SCREENSHOT === "1";
    const shot = keep ? path.join(ROOT, "web", "screenshot.png") : path.join(OUT, `screenshot-${backend}.png`);
    const png = await page.screenshot({ path: shot });
    const px = await pixelCounts(page, png);
    results.pixels = px;
    check(`${backend}: quad on the canvas`, px.rotor > 15, `${px.rotor} front-rotor px`);
    check(`${backend}: path on the canvas`, px.path > 200, `${px.path} path px`);
    check(`${backend}: plot on the canvas`, px.v4 > 50, `${px.v4} V4 px`);

    // Bad input: error strings, never a throw or a panic.
    const bad = await page.evaluate(() => {
      const r = window.rotorpath;
      return [
        r.set("bogus", 1),
        r.set("k1", "abc"),
        r.set("k1", NaN),
        r.set("k1", -1),
        r.set("speed", 1000),
        r.set(42, 1),
        r.load_scenario("this is = not [ toml"),
        r.load_scenario(42),
      ];
    });
    check(`${backend}: bad input gives error strings`, bad.every((x) => typeof x === "string" && x.length > 0), JSON.stringify(bad.map((x) => String(x).slice(0, 40))));
    check(`${backend}: still alive after bad input`, !(await page.evaluate(() => window.rotorpath.has_panicked())));

    // load_scenario(paper) then whole steps: the same trajectory as `rotorpath simulate`.
    const toml = fs.readFileSync(path.join(ROOT, "assets", "scenarios", "paper.toml"), "utf8");
    const loaded = await page.evaluate((t) => window.rotorpath.load_scenario(t), toml);
    check(`${backend}: load_scenario(paper.toml) accepted`, loaded === null, String(loaded));
    if (fs.existsSync(CSV)) {
      const rows = readCsv(CSV);
      const dt = await page.evaluate(() => window.rotorpath.state().dt);
      const states = await page.evaluate(({ dt, n }) => {
        const out = [];
        for (let k = 1; k <= n; k++) {
          window.rotorpath.step(Math.round(1 / dt));
          out.push(window.rotorpath.state());
        }
        return out;
      }, { dt, n: 10 });
      let worst = 0;
      let compared = 0;
      for (const s of states) {
        const row = rows.find((r) => Math.abs(r.t - s.t) < dt / 2);
        if (!row) continue;
        compared++;
        for (const [k, c] of [["px", "px"], ["py", "py"], ["pz", "pz"], ["gamma", "gamma"], ["T", "T"]]) {
          const err = Math.abs(s[k] - row[c]) / (1 + Math.abs(row[c]));
          worst = Math.max(worst, err);
        }
      }
      results.native_max_rel_error = worst;
      check(`${backend}: page trajectory matches native CSV at t = 1..10 s`, compared === 10 && worst < 1e-9, `${compared} rows, worst relative error ${worst.toExponential(2)}`);
      // The one-click reproduction's checks (issue 11, item 3), as the panel shows them, at 10 s.
      const repro = states[states.length - 1].checks;
      check(
        `${backend}: the paper's Section V checks all pass in the page by t = 10 s`,
        repro?.title?.includes("Section V") && repro.checks.length >= 5 && repro.checks.every((c) => c.verdict === "pass"),
        repro ? repro.checks.map((c) => `${c.verdict}: ${c.label}`).join(" | ") : "no checks in state()",
      );
    } else {
      check(`${backend}: native CSV present for comparison`, false, CSV);
    }

    // A run the core stops (here: non-finite at once) is shown as such; the page goes on.
    const stopped = await page.evaluate((t) => {
      const r = window.rotorpath;
      const bad = t.replace(/^velocity_body = .*$/m, "velocity_body = [200000.0, 0.0, 0.0]");
      const loadErr = r.load_scenario(bad);
      r.step(10);
      const s = r.state();
      const noNaN = Object.values(s).every((v) => typeof v !== "number" || Number.isFinite(v));
      const again = r.load_scenario(t);
      r.step(100);
      return { loadErr, status: s.status, noNaN, again, after: r.state().status };
    }, toml);
    check(
      `${backend}: a stopped run is shown as such and the page goes on`,
      stopped.loadErr === null && /^stopped/.test(stopped.status) && stopped.noNaN && stopped.again === null && !/^stopped/.test(stopped.after),
      `${stopped.status}; then ${stopped.after}`,
    );

    // set("k1", …) changes what happens next.
    const effect = await page.evaluate(async () => {
      const r = window.rotorpath;
      r.pause();
      r.reset();
      await r.step(3000);
      const before = r.state();
      r.reset();
      const err = r.set("k1", 2.5);
      await r.step(3000);
      const after = r.state();
      r.set("k1", 1);
      r.reset();
      return { err, before, after };
    });
    const moved = Math.hypot(effect.after.px - effect.before.px, effect.after.py - effect.before.py, effect.after.pz - effect.before.pz);
    check(`${backend}: set("k1", 2.5) changes the flight`, effect.err === null && moved > 1e-3, `err ${effect.err}, Δp at 3 s = ${moved.toExponential(2)} m`);

    // The comparison: set("compare", "lee") flies a second vehicle from the same start at the
    // same simulated time; its state is finite and differs from the main vehicle's.
    const cmp = await page.evaluate(async () => {
      const r = window.rotorpath;
      r.pause();
      const bad = r.set("compare", "pid");
      const err = r.set("compare", "lee");
      await r.step(2000);
      const s = r.state();
      return { bad, err, s, badAfter: r.set("compare", "Lee"), still: r.get("compare") };
    });
    const c = cmp.s.compare;
    const finite = c && ["t", "px", "py", "pz", "T", "e1_norm"].every((k) => Number.isFinite(c[k]));
    const apart = c ? Math.hypot(c.px - cmp.s.px, c.py - cmp.s.py, c.pz - cmp.s.pz) : 0;
    results.compare_state = c;
    check(
      `${backend}: set("compare", "lee") flies a second vehicle at the same time`,
      cmp.err === null && finite && c.name === "lee" && c.t === cmp.s.t && Math.abs(c.t - 2) < 1e-9 && c.status === "paused",
      c ? `t ${c.t} vs ${cmp.s.t}, |e1| ${c.e1_norm.toExponential(2)} vs ${cmp.s.e1_norm.toExponential(2)} m, T ${c.T.toFixed(2)} vs ${cmp.s.T.toFixed(2)} N, ${c.status}` : String(cmp.err),
    );
    check(`${backend}: the comparison flies elsewhere than the main vehicle`, apart > 1e-3, `Δp = ${apart.toExponential(2)} m`);
    check(
      `${backend}: an unknown comparison is refused and changes nothing`,
      typeof cmp.bad === "string" && typeof cmp.badAfter === "string" && cmp.still === "lee",
      `${String(cmp.bad).slice(0, 60)}; still ${cmp.still}`,
    );
    // Pixels of its trail colour in the scene, with plots off (their comparison lines share
    // the colour); then none without the comparison.
    await page.evaluate(() => window.rotorpath.set("plots", 0));
    await sleep(1200);
    const withPx = await pixelCounts(page, await page.screenshot({ path: path.join(OUT, `screenshot-${backend}-compare.png`) }));
    await page.evaluate(() => window.rotorpath.set("compare", "none"));
    await sleep(1200);
    const withoutPx = await pixelCounts(page, await page.screenshot());
    await page.evaluate(() => window.rotorpath.set("plots", 1));
    results.compare_pixels = { with: withPx.compare, without: withoutPx.compare };
    check(
      `${backend}: the second vehicle's trail on the canvas`,
      withPx.compare > 100 && withoutPx.compare < 10,
      `${withPx.compare} px with compare=lee, ${withoutPx.compare} px without`,
    );

    lap("pixels, bad input, native CSV, k1, compare");
    await drawingChecks(page, context, backend, results);
    lap("drawing, keyboard, phone and touch");
    await atlasChecks(page, backend, results);
    lap("atlas");
    await shareExportChecks(context, page, backend, results);
    lap("share, export, step(n), panic, dist");
    await replayChecks(context, page, backend, results);
    lap("replays from links after a reload");
    await atlasKillChecks(context, backend, results);
    lap("atlas workers killed");

    check(`${backend}: no panic`, !(await page.evaluate(() => window.rotorpath.has_panicked())));
    check(`${backend}: no GPU validation error`, gpuErrors.length === 0, gpuErrors.slice(0, 2).join(" | "));
    check(`${backend}: no request left the origin`, foreign.length === 0, foreign.slice(0, 3).join(" "));
    if (consoleErrors.length) console.log(`# ${backend} console errors: ${consoleErrors.slice(0, 5).join(" | ")}`);
  } catch (e) {
    check(`${backend}: run without exceptions`, false, String(e).split("\n")[0]);
  } finally {
    await close();
    results.wall_secs = (Date.now() - started) / 1000;
    const sections = Object.entries(results.sections_secs).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(", ");
    console.log(`# ${backend}: the pass took ${results.wall_secs.toFixed(1)} s (${sections} s)`);
  }
  return results;
}

// ---------------------------------------------------------------------------------------------
// Share by link, export, step(n) in chunks, the panic panel, dist/ (issue 11: items 1, 2, 5, 9).

// A raw-DEFLATE base64url fragment of `bytes`, as crates/app/src/share.rs writes them.
const packed = (bytes) => zlib.deflateRawSync(Buffer.from(bytes)).toString("base64url");

// GET `url` with `headers`; resolves to {status, headers, bytes} (no decoding).
function rawGet(url, headers = {}) {
  return new Promise((resolve, reject) => {
    http.get(url, { headers }, (res) => {
      const chunks = [];
      res.on("data", (c) => chunks.push(c));
      res.on("end", () => resolve({ status: res.statusCode, headers: res.headers, bytes: Buffer.concat(chunks) }));
    }).on("error", reject);
  });
}

async function waitReady(page) {
  await page.waitForFunction(() => (window.rotorpath && window.rotorpath.state()?.frames >= 1) || window.rotorpathError, null, { timeout: 60000 });
  return page.evaluate(() => window.rotorpathError ?? null);
}

// The numbers of state() that describe the flight (not the frame rate).
const FLIGHT_KEYS = ["t", "px", "py", "pz", "vx", "vy", "vz", "gamma", "gamma_dot", "T", "Td", "e1_norm", "V4", "steps"];

async function shareExportChecks(context, page, backend, results) {
  const started = Date.now();
  const toml = fs.readFileSync(path.join(ROOT, "assets", "scenarios", "paper.toml"), "utf8");

  // Export before any flight: a message, no download.
  const early = await page.evaluate((t) => {
    const r = window.rotorpath;
    r.pause();
    const loaded = r.load_scenario(t);
    return { loaded, csv: r.export("csv"), text: r.csv(), bad: r.export("xls") };
  }, toml);
  check(
    `${backend}: export before any flight says so`,
    early.loaded === null && /^export: nothing flown yet/.test(early.csv) && early.text === null && /unknown kind/.test(early.bad),
    `${early.csv}; ${early.bad}`,
  );

  // CSV: the bytes `rotorpath simulate assets/scenarios/paper.toml` wrote (10 s).
  await page.evaluate(() => { for (let k = 0; k < 10; k++) window.rotorpath.step(1000); });
  const download = async (kind) => {
    const [dl, err] = await Promise.all([
      page.waitForEvent("download", { timeout: 15000 }).catch(async (e) => {
        const st = await page.evaluate(() => window.rotorpath.state());
        throw new Error(`no download of the ${kind} export within 15 s (status bar: ${st.message}; ${st.frames} frames): ${String(e).split("\n")[0]}`);
      }),
      page.evaluate((k) => window.rotorpath.export(k), kind),
    ]);
    return { err, name: dl.suggestedFilename(), bytes: fs.readFileSync(await dl.path()) };
  };
  const csv = await download("csv");
  if (fs.existsSync(CSV)) {
    const native = fs.readFileSync(CSV);
    const same = Buffer.compare(csv.bytes, native) === 0;
    let where = "";
    if (!same) {
      const a = csv.bytes.toString("utf8").split("\n"), b = native.toString("utf8").split("\n");
      const i = a.findIndex((l, k) => l !== b[k]);
      where = `; first different line ${i}: ${String(a[i]).slice(0, 60)} vs ${String(b[i]).slice(0, 60)} (${a.length} vs ${b.length} lines)`;
    }
    results.csv_export_bytes = csv.bytes.length;
    check(`${backend}: exported CSV = rotorpath simulate's CSV, byte for byte`, csv.err === null && same, `${csv.name}, ${csv.bytes.length} vs ${native.length} bytes${where}`);
  } else {
    check(`${backend}: native CSV present for the export check`, false, CSV);
  }
  const tomlDl = await download("toml");
  const shown = await page.evaluate(() => window.rotorpath.scenario_toml());
  check(`${backend}: exported TOML is the scenario`, tomlDl.err === null && tomlDl.bytes.toString("utf8") === shown && /\.toml$/.test(tomlDl.name), `${tomlDl.name}, ${tomlDl.bytes.length} bytes`);
  const png = await download("png");
  const isPng = png.bytes.subarray(0, 8).equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]));
  const pngSize = isPng ? [png.bytes.readUInt32BE(16), png.bytes.readUInt32BE(20)] : [0, 0];
  check(`${backend}: exported PNG of the plots`, png.err === null && isPng && pngSize[0] > 300 && pngSize[1] > 100, `${png.name}, ${pngSize.join("×")} px, ${png.bytes.length} bytes`);

  // Share by link: a live-edited flight, flown again from the link in a new tab, equals bit for bit.
  const a = await page.evaluate(async () => {
    const r = window.rotorpath;
    const errs = [r.set("k1", 1.7), r.set("cruise", 0.45), r.set("roll_deg", 150), r.set("speed", 2)];
    r.pause();
    r.reset();
    await r.step(2000);
    const copied = r.copy_link();
    return { errs, state: r.state(), link: r.link(), copied, hash: location.hash };
  });
  results.link_chars = a.link.length;
  check(
    `${backend}: copy link gives the link and puts it in the address bar`,
    a.errs.every((e) => e === null) && a.copied === a.link && a.link.endsWith(a.hash) && a.hash.startsWith("#v1="),
    `${a.link.length} characters`,
  );
  const b = await context.newPage();
  try {
    await b.goto(a.link, { waitUntil: "load" });
    const startErr = await waitReady(b);
    const got = await b.evaluate(async () => {
      const r = window.rotorpath;
      const opened = { linkError: window.rotorpathLinkError, k1: r.get("k1"), speed: r.get("speed"), scenario: r.state().scenario };
      r.pause();
      r.reset();
      await r.step(2000);
      return { ...opened, state: r.state(), link: r.link() };
    });
    const diff = FLIGHT_KEYS.filter((k) => !Object.is(got.state[k], a.state[k]));
    check(
      `${backend}: the link opens the same flight (state at t = ${a.state.t} s equal bit for bit)`,
      startErr === null && got.linkError === null && got.k1 === 1.7 && got.speed === 2 && diff.length === 0 && a.state.t === 2,
      diff.length ? `differs in ${diff.join(", ")}` : `k1 ${got.k1}, speed ${got.speed}, ${FLIGHT_KEYS.length} numbers equal`,
    );
    check(`${backend}: the opened page's link is the same link`, got.link === a.link);

    // Bad links: one line saying what is wrong; the flight goes on unchanged.
    const paperToml = await b.evaluate(() => window.rotorpath.scenario_toml());
    const bad = {
      huge: "v1=" + "A".repeat(100000),
      "non-UTF-8": "v1=" + packed([0x6e, 0x61, 0x6d, 0x65, 0x3d, 0xff, 0xfe]),
      NaN: "v1=" + packed(paperToml.replace(/^k1 = .*$/m, "k1 = nan")),
      "unknown version": "v7=abc",
      garbage: "%%%",
      "bad view": a.hash.slice(1) + "&cam=1,2",
    };
    const answers = await b.evaluate(async (bad) => {
      const out = {};
      for (const [what, frag] of Object.entries(bad)) {
        location.hash = frag;
        await new Promise((r) => setTimeout(r, 30));
        out[what] = { err: window.rotorpathLinkError, message: window.rotorpath.state().message, k1: window.rotorpath.get("k1") };
      }
      return out;
    }, bad);
    const okAll = Object.values(answers).every((x) => typeof x.err === "string" && /^link: /.test(x.err) && !x.err.includes("\n") && x.message === x.err && x.k1 === 1.7);
    check(`${backend}: bad links give one line each and change nothing`, okAll, Object.entries(answers).map(([k, v]) => `${k}: ${String(v.err).slice(0, 70)}`).join(" | "));
    // Another path, so that this is a new page load (a new fragment alone is not).
    await b.goto(ORIGIN + "/index.html#v2=xyz", { waitUntil: "load" });
    const fresh = (await waitReady(b)) ?? (await b.evaluate(() => ({ err: window.rotorpathLinkError, st: window.rotorpath.state() })));
    check(
      `${backend}: a page opened on a bad link flies the default and says why`,
      typeof fresh === "object" && /^link: version "v2"/.test(fresh.err) && fresh.st.scenario === "CDC 2009, Section V" && fresh.st.message === fresh.err,
      typeof fresh === "object" ? fresh.err : String(fresh),
    );

    // step(n) for a large n: chunks of ~30 ms and a Promise; the page stays responsive. A
    // long flight (the paper's, 400 s): 300 s of it is ~30,000 dopri5 steps, several chunks.
    const longToml = fs.readFileSync(path.join(ROOT, "assets", "scenarios", "paper.toml"), "utf8").replace(/^duration = 10\.0/m, "duration = 400.0");
    const stepping = await b.evaluate(async (longToml) => {
      const r = window.rotorpath;
      r.pause();
      const loaded = r.load_scenario(longToml);
      if (loaded !== null) return { loaded };
      let maxGap = 0, last = performance.now();
      const timer = setInterval(() => { const now = performance.now(); maxGap = Math.max(maxGap, now - last); last = now; }, 5);
      const p = r.step(300000);
      const isPromise = typeof p?.then === "function";
      const busy = r.step(5);
      const result = await p;
      clearInterval(timer);
      const stats = r.last_step_stats();
      const t = r.state().t;
      const huge = r.step(1e7);
      await new Promise((res) => setTimeout(res, 100));
      r.reset();
      const cancelled = await huge;
      const bads = [];
      for (const n of [-1, NaN, 1.5, "many", 1e13]) bads.push(await r.step(n));
      return { isPromise, busy, result, stats, t, maxGap, cancelled, bads };
    }, longToml);
    if (stepping.loaded) throw new Error(`the long paper flight does not load: ${stepping.loaded}`);
    const chunkMs = [...stepping.stats.chunk_ms].sort((x, y) => x - y);
    const medianChunk = chunkMs[Math.floor(chunkMs.length / 2)];
    results.step_chunks = { chunks: stepping.stats.chunks, median_ms: medianChunk, max_ms: stepping.stats.max_chunk_ms, total_ms: stepping.stats.total_ms };
    results.step_max_main_thread_gap_ms = stepping.maxGap;
    // Wall-clock chunks include preemption on a busy machine: the median must be near the 30 ms
    // budget, the longest is reported.
    check(
      `${backend}: step(300000) is a Promise flown in chunks of ~30 ms`,
      stepping.isPromise && stepping.result === null && Math.abs(stepping.t - 300) < 1e-9 && stepping.stats.chunks > 1 && medianChunk < 50,
      `t ${stepping.t}, ${stepping.stats.chunks} chunks, median ${medianChunk.toFixed(1)} ms, longest ${stepping.stats.max_chunk_ms.toFixed(1)} ms, ${stepping.stats.total_ms.toFixed(0)} ms in all; longest main-thread gap ${stepping.maxGap.toFixed(0)} ms`,
    );
    check(
      `${backend}: a second step while one runs, a reset during step(1e7), and bad n give error strings`,
      /still running/.test(stepping.busy) && /cancelled/.test(stepping.cancelled) && stepping.bads.every((x) => typeof x === "string" && /^step: /.test(x)),
      `${stepping.busy}; ${stepping.cancelled}; ${stepping.bads.map((x) => String(x).slice(0, 30)).join(" | ")}`,
    );
  } finally {
    await b.close();
  }

  // A panic shows the page's error panel with its message (test-only handle, ?test).
  const c = await context.newPage();
  try {
    await c.goto(ORIGIN + "/?test", { waitUntil: "load" });
    await waitReady(c);
    const hasTest = await c.evaluate(() => typeof window.rotorpath.test?.panic === "function");
    await c.evaluate(() => window.rotorpath.test.panic("forced by the e2e test"));
    await c.waitForSelector("#error:not([hidden])", { timeout: 5000 }).catch(() => null);
    const panel = await c.evaluate(() => ({
      shown: !document.getElementById("error").hidden,
      text: document.getElementById("error_text").textContent,
      state: window.rotorpath.state(),
      set: window.rotorpath.set("k1", 2),
    }));
    check(
      `${backend}: a panic shows the error panel with its message`,
      hasTest && panel.shown && panel.text.includes("forced by the e2e test") && panel.state === null && /panicked/.test(panel.set),
      `${panel.text.split("\n")[0].slice(0, 80)}; set → ${String(panel.set).slice(0, 50)}`,
    );
    const plain = await page.evaluate(() => window.rotorpath.test === undefined);
    check(`${backend}: no test handle without ?test`, plain);
  } finally {
    await c.close();
  }

  // dist/: compressed transfers, nothing but the page served.
  const wasmUrl = ORIGIN + "/web/pkg/rotorpath_app_bg.wasm";
  const [br, gz, plainWasm] = await Promise.all([
    rawGet(wasmUrl, { "Accept-Encoding": "gzip, deflate, br" }),
    rawGet(wasmUrl, { "Accept-Encoding": "gzip" }),
    rawGet(wasmUrl),
  ]);
  const brOk = br.headers["content-encoding"] === "br" && zlib.brotliDecompressSync(br.bytes).equals(plainWasm.bytes);
  const gzOk = gz.headers["content-encoding"] === "gzip" && zlib.gunzipSync(gz.bytes).equals(plainWasm.bytes);
  results.wasm_transfer_bytes = { br: br.bytes.length, gzip: gz.bytes.length, raw: plainWasm.bytes.length };
  check(
    `${backend}: dist/ sends the wasm precompressed (br, gzip) when accepted`,
    brOk && gzOk && !plainWasm.headers["content-encoding"] && br.headers["content-type"] === "application/wasm",
    `br ${br.bytes.length}, gzip ${gz.bytes.length}, raw ${plainWasm.bytes.length} bytes`,
  );
  const hidden = await Promise.all(["/.git/HEAD", "/Cargo.toml", "/web/e2e.mjs", "/web/"].map((p) => rawGet(ORIGIN + p)));
  check(`${backend}: dist/ serves the page only`, hidden.every((h) => h.status === 404), hidden.map((h) => h.status).join(" "));
  const transfer = await page.evaluate(() =>
    [...performance.getEntriesByType("navigation"), ...performance.getEntriesByType("resource")].reduce((s, e) => s + (e.transferSize || 0), 0),
  );
  results.page_transfer_bytes = transfer;
  check(`${backend}: the page loads under 3 MB over the wire`, transfer > 0 && transfer < 3e6, `${(transfer / 1e6).toFixed(2)} MB`);
  console.log(`# ${backend}: share/export/step/panic/dist checks took ${((Date.now() - started) / 1000).toFixed(1)} s`);
}

// ---- Replays and killed workers (issue 20, items 5 and 6) ----

// Each REPLAYS scenario: its link from the main page, opened in another tab by a fresh page
// load (set as the fragment, then a reload), flown `secs` from the start with step(n); the CSV
// export (csv()) must be the first rows of `rotorpath simulate`'s file, byte for byte.
async function replayChecks(context, page, backend, results) {
  const started = Date.now();
  const tab = await context.newPage();
  results.replays = {};
  try {
    await tab.goto(ORIGIN + "/", { waitUntil: "load" });
    await waitReady(tab);
    for (const { name, file, secs } of REPLAYS) {
      const nativeFile = path.join(REPLAY_DIR, `${name}.csv`);
      if (!fs.existsSync(nativeFile)) {
        check(`${backend}: native CSV of ${name} present for the replay`, false, nativeFile);
        continue;
      }
      const toml = fs.readFileSync(path.join(ROOT, file), "utf8");
      const link = await page.evaluate((t) => {
        const r = window.rotorpath;
        const err = r.load_scenario(t);
        r.pause();
        return err ?? r.link();
      }, toml);
      if (!/#v1=/.test(link)) {
        check(`${backend}: ${name} loads in the page`, false, link);
        continue;
      }
      const fragment = link.slice(link.indexOf("#"));
      await tab.evaluate((h) => { location.hash = h; }, fragment);
      await tab.reload({ waitUntil: "load" });
      const startErr = await waitReady(tab);
      const got = await tab.evaluate(async (secs) => {
        const r = window.rotorpath;
        const linkError = window.rotorpathLinkError ?? null;
        r.pause();
        r.reset();
        const dt = r.state().dt;
        const stepped = await r.step(Math.round(secs / dt));
        return { linkError, stepped, scenario: r.state().scenario, t: r.state().t, csv: r.csv() };
      }, secs);
      const native = fs.readFileSync(nativeFile, "utf8").split("\n");
      const lines = typeof got.csv === "string" ? got.csv.replace(/\n$/, "").split("\n") : [];
      const bad = lines.findIndex((l, k) => l !== native[k]);
      const rows = lines.length - 1;
      results.replays[name] = { rows, t: got.t, link_chars: link.length };
      check(
        `${backend}: ${name}: its link opened after a reload flies rotorpath simulate's rows bit for bit`,
        startErr === null && got.linkError === null && got.stepped === null && got.t === secs && rows >= Math.round(secs * 100) && bad === -1,
        bad === -1
          ? `${rows} rows to t = ${got.t} s equal (${got.scenario}, link ${link.length} chars)`
          : `line ${bad}: page ${String(lines[bad]).slice(0, 70)} vs CLI ${String(native[bad]).slice(0, 70)}; ${startErr ?? got.linkError ?? got.stepped ?? ""}`,
      );
    }
  } finally {
    await tab.close();
  }
  console.log(`# ${backend}: replays took ${((Date.now() - started) / 1000).toFixed(1)} s`);
}

// A worker of a running atlas killed (terminated without a word, as a browser may, or dying
// of an uncaught error): the run stops with one line, atlas_csv() stays null, the PNG says it
// is incomplete, and the next atlas runs whole (on a new worker).
async function atlasKillChecks(context, backend, results) {
  const started = Date.now();
  const c = await context.newPage();
  results.atlas_kill = {};
  try {
    await c.goto(ORIGIN + "/?test", { waitUntil: "load" });
    await waitReady(c);
    for (const how of ["terminate", "error"]) {
      const got = await c.evaluate(async (how) => {
        const r = window.rotorpath;
        r.pause();
        const t0 = performance.now();
        const p = r.atlas({ x: "tilt:0:180:12", y: "azimuth:0:360:12", workers: 1 }).then(
          (rows) => ({ resolved: rows.length }),
          (e) => ({ error: e instanceof Error ? e.message : "not an Error: " + String(e) }),
        );
        while ((r.state().atlas?.done ?? 0) < 1 && performance.now() - t0 < 20000) await new Promise((res) => setTimeout(res, 10));
        // From the first row on, a worker silent for 1.5 s (and 20 cells' time) is taken for dead.
        r.test.atlas_stall_ms(1500);
        const killed = r.test.atlas_kill_worker(how);
        const outcome = await p;
        const a = r.state().atlas;
        const png = r.atlas_png();
        // The PNG's tEXt chunk "Comment" (chunks: length, type, data, CRC; after 8 bytes).
        let comment = null;
        for (let at = 8; png && at + 8 <= png.length; ) {
          const len = new DataView(png.buffer, png.byteOffset + at).getUint32(0);
          const type = String.fromCharCode(...png.subarray(at + 4, at + 8));
          const data = type === "tEXt" ? String.fromCharCode(...png.subarray(at + 8, at + 8 + len)) : "";
          if (data.startsWith("Comment\0")) comment = data.slice(8);
          at += 12 + len;
        }
        const csv = r.atlas_csv();
        r.test.atlas_stall_ms(0);
        const again = await r.atlas({ x: "tilt:0:180:2", y: "azimuth:0:360:2" }).then((rows) => rows.length, (e) => String(e));
        return { killed, outcome, state: a, csv, comment, again, secs: (performance.now() - t0) / 1000 };
      }, how);
      results.atlas_kill[how] = { secs: got.secs, done: got.state?.done, total: got.state?.total, error: got.outcome.error };
      const e = got.outcome.error ?? "";
      const want = how === "terminate" ? /stopped answering/ : /worker died: .*forced by a test/;
      check(
        `${backend}: an atlas worker killed (${how}) stops the run with one line, no CSV, a PNG marked incomplete`,
        got.killed === null && want.test(e) && /incomplete: \d+ of 144 rows in/.test(e) && !e.includes("\n") &&
          got.state?.error === e && got.state?.complete === false && got.csv === null &&
          /^INCOMPLETE atlas: \d+ of 144 rows in \(stopped: /.test(got.comment ?? "") && got.again === 4,
        `${e.slice(0, 140)}; PNG: ${String(got.comment).slice(0, 50)}; next atlas: ${got.again} rows; ${got.secs.toFixed(1)} s`,
      );
    }
  } finally {
    await c.close();
  }
  console.log(`# ${backend}: atlas kill checks took ${((Date.now() - started) / 1000).toFixed(1)} s`);
}

async function main() {
  fs.mkdirSync(OUT, { recursive: true });
  const unknown = BACKENDS.filter((b) => !(b in BACKEND_KINDS));
  if (unknown.length) {
    console.error(`e2e: ROTORPATH_E2E_BACKENDS: unknown backend "${unknown[0]}" (known: ${Object.keys(BACKEND_KINDS).join(", ")})`);
    process.exit(1);
  }
  const server = await startServer();
  let xvfb = null;
  const all = [];
  try {
    for (const backend of BACKENDS) {
      if (isFirefox(backend) && !xvfb) {
        xvfb = await startXvfb();
        console.log(`# Xvfb on display ${xvfb.display} for Firefox`);
      }
      const results = await runBackend(backend, xvfb?.display);
      all.push(results);
      fs.writeFileSync(path.join(OUT, `e2e-${backend}.json`), JSON.stringify(results, null, 2));
    }
    // Across browsers, directly: the second vehicle (Lee's controller, set("compare", "lee"),
    // step(2000)) at t = 2 s, every number of its state, equals the first backend's.
    const [ref, ...others] = all.filter((r) => r.compare_state);
    for (const r of others) {
      const keys = Object.keys(ref.compare_state);
      const diff = keys.filter((k) => !Object.is(r.compare_state[k], ref.compare_state[k]));
      check(
        `${r.backend}: the comparison's state at t = 2 s equals ${ref.backend}'s bit for bit`,
        diff.length === 0 && keys.length === Object.keys(r.compare_state).length,
        diff.length ? `differs in ${diff.map((k) => `${k} ${r.compare_state[k]} vs ${ref.compare_state[k]}`).join(", ")}` : `${keys.length} fields equal`,
      );
    }
  } finally {
    server.kill();
    await xvfb?.stop();
  }
  console.log(`e2e: ${passed} passed, ${failed} failed${skipped ? `, ${skipped} skipped` : ""}`);
  process.exit(failed === 0 && passed > 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
