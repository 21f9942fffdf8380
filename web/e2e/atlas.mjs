// The e2e test's atlas checks: the atlas computed in the page's workers against the CLI's file,
// its progress and frame pacing, a cell flown, the PNG, bad options, and killed workers.
import fs from "node:fs";
import path from "node:path";
import { ATLAS_BENCH, ATLAS_CSV, ATLAS_GRID, CSV, ORIGIN, ROOT, TRIM, TRIM_REASON, check, skip } from "./common.mjs";
import { waitReady } from "./share.mjs";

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

export async function atlasChecks(page, backend, results) {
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

// A worker of a running atlas killed (terminated without a word, as a browser may, or dying
// of an uncaught error): the run stops with one line, atlas_csv() stays null, the PNG says it
// is incomplete, and the next atlas runs whole (on a new worker).
// `more(page)`: further checks that need the test hooks, on the same page (no extra load).
export async function atlasKillChecks(context, backend, results, more = async () => {}) {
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
    await more(c);
  } finally {
    await c.close();
  }
  console.log(`# ${backend}: atlas kill checks took ${((Date.now() - started) / 1000).toFixed(1)} s`);
}
