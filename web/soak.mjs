// Soak test of the page (issue 20, item 5): the paper's flight at ×10, flown on past its
// duration (the share link's flyon=1), for ROTORPATH_SOAK_MINUTES of wall time (default 60) in
// headless Chromium on WebGL2 (SwiftShader), sampling every ROTORPATH_SOAK_EVERY_SECS (default
// 30): the JS heap (CDP Runtime.getHeapUsage, and performance.memory with
// --enable-precise-memory-info), the wasm instance's linear memory
// (window.rotorpath.memory_bytes()), the DOM's nodes and listeners (CDP
// Memory.getDOMCounters), the simulated time, the telemetry's length and the frames drawn.
// Before each sample a CDP HeapProfiler.collectGarbage, so the heap read is what is live.
// Prints one line per sample and a verdict: memory is flat when the last third of the samples
// holds no more than ROTORPATH_SOAK_SLACK_MB (default 4) above the first third's largest,
// for the JS heap and the wasm memory each. Writes out/soak.json. Exit 0 when flat, 1 if not.
//
//   web/build.sh && node web/soak.mjs            (needs web/setup.sh --test; serves dist/)
import { chromium } from "playwright-core";
import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const MINUTES = Number(process.env.ROTORPATH_SOAK_MINUTES || 60);
const EVERY = Number(process.env.ROTORPATH_SOAK_EVERY_SECS || 30);
const SLACK_MB = Number(process.env.ROTORPATH_SOAK_SLACK_MB || 4);
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function startServer() {
  const server = spawn("python3", [path.join(ROOT, "web", "server.py"), "0", path.join(ROOT, "dist")], { stdio: ["ignore", "pipe", "inherit"] });
  const origin = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error("server did not start")), 10000);
    server.stdout.on("data", (d) => {
      const m = /serving rotorpath on (http:\/\/127\.0\.0\.1:\d+)\//.exec(String(d));
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    });
    server.on("exit", (code) => reject(new Error(`server exited with ${code}`)));
  });
  return { server, origin };
}

async function main() {
  const { server, origin } = await startServer();
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "rotorpath-soak-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: ["--no-sandbox", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--window-size=1280,800", "--enable-precise-memory-info"],
    viewport: { width: 1280, height: 800 },
  });
  const samples = [];
  let verdict = 1;
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    await page.goto(origin + "/", { waitUntil: "load" });
    await page.waitForFunction(() => window.rotorpath?.state()?.frames >= 1, null, { timeout: 60000 });
    const cdp0 = await context.newCDPSession(page);
    await cdp0.send("HeapProfiler.enable");
    // First, what an atlas row costs the page (crates/app/src/atlas.rs, PAGE_BYTES_PER_ROW):
    // the JS heap (after GC) and the wasm memory before and after a 16 × 16 × 4 atlas (1,024
    // rows), its rows held as a script holds the Promise's result.
    const usage = async () => {
      await cdp0.send("HeapProfiler.collectGarbage");
      const h = await cdp0.send("Runtime.getHeapUsage");
      return { heap: h.usedSize, wasm: await page.evaluate(() => window.rotorpath.memory_bytes()) };
    };
    if (process.env.ROTORPATH_SOAK_ATLAS !== "0") {
      const before = await usage();
      const atlas = await page.evaluate(async () => {
        window.rotorpath.pause();
        const t0 = performance.now();
        window.soakRows = await window.rotorpath.atlas({ x: "tilt:0:180:16", y: "azimuth:0:360:16", controllers: ["paper", "lee", "paper-limited", "lee-nonnegative"] });
        return { rows: window.soakRows.length, secs: (performance.now() - t0) / 1000 };
      });
      const after = await usage();
      const perRow = (after.heap - before.heap + after.wasm - before.wasm) / atlas.rows;
      console.log(
        `# atlas memory: ${atlas.rows} rows in ${atlas.secs.toFixed(1)} s: JS heap +${((after.heap - before.heap) / 1e6).toFixed(2)} MB, ` +
          `wasm +${((after.wasm - before.wasm) / 1e6).toFixed(2)} MB: ${perRow.toFixed(0)} bytes a row`,
      );
      await page.evaluate(() => { delete window.soakRows; });
    }
    // The paper's flight at ×10, flying on past its 10 s: opened from its own link.
    const link = await page.evaluate(() => {
      window.rotorpath.set("speed", 10);
      return window.rotorpath.link();
    });
    const flyOn = link.replace(/flyon=0/, "flyon=1");
    if (flyOn === link && !/flyon=1/.test(link)) throw new Error(`no flyon in the link: ${link.slice(0, 80)}`);
    const err = await page.evaluate((h) => window.rotorpath.open_link(h), flyOn.slice(flyOn.indexOf("#") + 1));
    if (err !== null) throw new Error(`open_link: ${err}`);
    await page.evaluate(() => window.rotorpath.play());
    const cdp = await context.newCDPSession(page);
    await cdp.send("HeapProfiler.enable");
    const t0 = Date.now();
    const browser = await page.evaluate(() => navigator.userAgent.match(/Chrome\/[\d.]+/)?.[0]);
    console.log(`# soak: ${browser}, ${MINUTES} min, a sample every ${EVERY} s; paper at ×10, fly on`);
    for (;;) {
      await cdp.send("HeapProfiler.collectGarbage");
      const heap = await cdp.send("Runtime.getHeapUsage");
      const dom = await cdp.send("Memory.getDOMCounters");
      const st = await page.evaluate(() => {
        const r = window.rotorpath;
        const s = r.state();
        return {
          t: s.t, steps: s.steps, frames: s.frames, telemetry: s.telemetry_len, status: s.status, rtf: s.real_time_factor,
          wasm: r.memory_bytes(), js_used: performance.memory?.usedJSHeapSize ?? null, panicked: r.has_panicked(),
        };
      });
      const sample = {
        wall_s: (Date.now() - t0) / 1000,
        heap_used_mb: heap.usedSize / 1e6,
        heap_total_mb: heap.totalSize / 1e6,
        wasm_mb: st.wasm / 1e6,
        js_used_mb: st.js_used === null ? null : st.js_used / 1e6,
        nodes: dom.nodes,
        listeners: dom.jsEventListeners,
        sim_t: st.t,
        steps: st.steps,
        frames: st.frames,
        telemetry: st.telemetry,
        rtf: st.rtf,
        status: st.status,
      };
      samples.push(sample);
      console.log(
        `${sample.wall_s.toFixed(0).padStart(5)} s  heap ${sample.heap_used_mb.toFixed(2)} MB (of ${sample.heap_total_mb.toFixed(2)})  wasm ${sample.wasm_mb.toFixed(2)} MB  ` +
          `nodes ${sample.nodes} listeners ${sample.listeners}  sim t ${sample.sim_t.toFixed(1)} s (×${(sample.rtf ?? 0).toFixed(2)})  ` +
          `telemetry ${sample.telemetry}  frames ${sample.frames}  ${sample.status}`,
      );
      if (st.panicked) throw new Error("the page panicked");
      if (sample.wall_s >= MINUTES * 60) break;
      await sleep(EVERY * 1000);
    }
    const third = Math.max(1, Math.floor(samples.length / 3));
    const first = samples.slice(0, third);
    const last = samples.slice(-third);
    const grow = (k) => Math.max(...last.map((s) => s[k])) - Math.max(...first.map((s) => s[k]));
    const heapGrowth = grow("heap_used_mb");
    const wasmGrowth = grow("wasm_mb");
    const flat = heapGrowth <= SLACK_MB && wasmGrowth <= SLACK_MB && samples.length >= 3;
    const end = samples[samples.length - 1];
    console.log(
      `soak: ${flat ? "flat" : "NOT FLAT"}: over ${(end.wall_s / 60).toFixed(1)} min (${samples.length} samples; sim t ${end.sim_t.toFixed(0)} s, ${end.steps} steps, ${end.frames} frames), ` +
        `the last third's peak above the first third's: JS heap ${heapGrowth.toFixed(2)} MB, wasm ${wasmGrowth.toFixed(2)} MB (bound ${SLACK_MB} MB each); ` +
        `JS heap ${Math.min(...samples.map((s) => s.heap_used_mb)).toFixed(2)}–${Math.max(...samples.map((s) => s.heap_used_mb)).toFixed(2)} MB, wasm ${Math.min(...samples.map((s) => s.wasm_mb)).toFixed(2)}–${Math.max(...samples.map((s) => s.wasm_mb)).toFixed(2)} MB`,
    );
    verdict = flat ? 0 : 1;
    fs.mkdirSync(path.join(ROOT, "out"), { recursive: true });
    fs.writeFileSync(path.join(ROOT, "out", "soak.json"), JSON.stringify({ minutes: MINUTES, every_secs: EVERY, browser, heap_growth_mb: heapGrowth, wasm_growth_mb: wasmGrowth, flat, samples }, null, 2));
  } finally {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
    server.kill();
  }
  process.exit(verdict);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
