// The e2e test's common ground: its settings (environment, paths, backends), the check
// counters and `check`/`skip`, the static server, CSV reading, pixel counts and frame timing.
import { spawn } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium, firefox } from "playwright-core";

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
// Port 0: the server takes any free port (several runs may share a machine).
const PORT = Number(process.env.ROTORPATH_E2E_PORT || 0);
export let ORIGIN = "";
export const CSV = process.env.ROTORPATH_NATIVE_CSV || path.join(ROOT, "out", "paper-native.csv");
export const ATLAS_CSV = process.env.ROTORPATH_NATIVE_ATLAS_CSV || path.join(ROOT, "out", "atlas-native.csv");
export const ATLAS_BENCH = Number(process.env.ROTORPATH_E2E_ATLAS_BENCH || 0);
export const REPLAY_DIR = process.env.ROTORPATH_NATIVE_REPLAY_DIR || path.join(ROOT, "out", "replay");
// Replays (issue 20, item 6): each scenario's share link opened by a fresh page load, flown
// `secs` from its start, its CSV export against the CLI's rows bit for bit. Two shipped
// scenarios (another path, another controller) and one with turbulence and sensor noise;
// web/test.sh writes REPLAY_DIR/<name>.csv with `rotorpath simulate <file>`.
export const REPLAYS = [
  { name: "circle", file: "assets/scenarios/circle.toml", secs: 3 },
  { name: "lee-case1", file: "assets/scenarios/lee-case1.toml", secs: 3 },
  { name: "turbulence-noise", file: "tests/scenarios/turbulence-noise.toml", secs: 3 },
];
// The ensemble check's sweep; web/test.sh writes ENSEMBLE_CSV with `rotorpath sweep
// assets/scenarios/paper.toml --runs 48 --seed 3 --time-limit 20`.
export const ENSEMBLE = { n: 48, seed: 3, time_limit: 20 };
export const ENSEMBLE_CSV = process.env.ROTORPATH_NATIVE_ENSEMBLE_CSV || path.join(ROOT, "out", "ensemble-native.csv");
// The grid of the atlas check; web/test.sh writes ATLAS_CSV with the same one.
export const ATLAS_GRID = { x: "tilt:0:180:4", y: "azimuth:0:360:4", controllers: ["paper", "lee"] };
export const BACKENDS = (process.env.ROTORPATH_E2E_BACKENDS || "webgl2,webgpu,firefox-webgl2").split(",").filter(Boolean);
export const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
export const FIREFOX = process.env.FIREFOX || "/usr/bin/firefox-esr";
export const OUT = path.join(ROOT, "out");

export const BASE_ARGS = [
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
export const BACKEND_KINDS = {
  webgl2: { browser: "chromium", args: [], wgpu: /gl/i },
  webgpu: { browser: "chromium", args: WEBGPU_ARGS, wgpu: /webgpu/i },
  "firefox-webgl2": { browser: "firefox", wgpu: /gl/i },
};
export const isFirefox = (backend) => BACKEND_KINDS[backend]?.browser === "firefox";
// Backends to run with the trimmed set of checks (for a CI short of time): all checks but the
// frame-cost measurement with the comparison flying and the 16×16 atlas's frame pacing (with
// its no-atlas baseline), which take ~20 s of a Firefox pass. Each one left out says so.
export const TRIM = new Set((process.env.ROTORPATH_E2E_TRIM || "").split(",").filter(Boolean));
export const TRIM_REASON = "trimmed: ROTORPATH_E2E_TRIM";

export let passed = 0;
export let failed = 0;
export let skipped = 0;
// A check that does not apply here, said so with the reason (never skipped silently).
export function skip(name, reason) {
  skipped++;
  console.log(`skip - ${name} (${reason})`);
}
export function check(name, ok, detail = "") {
  if (ok) {
    passed++;
    console.log(`ok - ${name}${detail ? " (" + detail + ")" : ""}`);
  } else {
    failed++;
    console.log(`FAIL - ${name}${detail ? " (" + detail + ")" : ""}`);
  }
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export async function startServer() {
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

export function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  return lines.slice(1).map((l) => {
    const cells = l.split(",").map(Number);
    return Object.fromEntries(header.map((h, i) => [h, cells[i]]));
  });
}

// Count pixels of the colours the scene and plots use (render/mesh.rs colors, ui/plots.rs).
export async function pixelCounts(page, png) {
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
    let rotor = 0, pathPx = 0, v4 = 0, compare = 0, lit = 0, thrustNeg = 0, thrustPos = 0, converged = 0;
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
      // A converged ensemble vehicle (70,210,110), shaded.
      if (gg > 60 && r > 0.2 * gg && r < 0.45 * gg && b > 0.4 * gg && b < 0.62 * gg) converged++;
      if (r + gg + b > 60) lit++;
    }
    return { rotor, path: pathPx, v4, compare, lit, thrustNeg, thrustPos, converged, total: d.length / 4 };
  }, png.toString("base64"));
}

export async function measureFrames(page) {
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
