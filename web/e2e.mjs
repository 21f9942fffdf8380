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
// bad options with one line; the ensemble (web/e2e/ensemble.mjs) flown in the page's workers
// equals `rotorpath sweep`'s file byte for byte, draws its vehicles, flies one as the main flight,
// rides in a link, restarts on a slider, and refuses bad options; the drawing section (below): the path's segments stay on the GPU while the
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
//
// The checks live in web/e2e/, a module per subject: common.mjs (settings, check counters,
// the server, CSV and pixel helpers), browsers.mjs (launching, Firefox's BiDi gaps, touch),
// drawing.mjs, atlas.mjs, ensemble.mjs, share.mjs; this file runs each backend through them.
import fs from "node:fs";
import path from "node:path";
import { firefox } from "playwright-core";
import { atlasChecks, atlasKillChecks } from "./e2e/atlas.mjs";
import { launch, startXvfb } from "./e2e/browsers.mjs";
import { BACKENDS, BACKEND_KINDS, CSV, ORIGIN, OUT, ROOT, TRIM, TRIM_REASON, check, failed, isFirefox, measureFrames, passed, pixelCounts, readCsv, skip, skipped, sleep, startServer } from "./e2e/common.mjs";
import { drawingChecks } from "./e2e/drawing.mjs";
import { ensembleChecks, ensembleKillCheck } from "./e2e/ensemble.mjs";
import { replayChecks, shareExportChecks } from "./e2e/share.mjs";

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
    await ensembleChecks(page, backend, results);
    lap("ensemble");
    await shareExportChecks(context, page, backend, results);
    lap("share, export, step(n), panic, dist");
    await replayChecks(context, page, backend, results);
    lap("replays from links after a reload");
    await atlasKillChecks(context, backend, results, (c) => ensembleKillCheck(c, backend));
    lap("atlas and ensemble workers killed");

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
