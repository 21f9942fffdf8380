// The e2e test's share, export and replay checks: links, exports, step(n) in chunks, the panic
// panel, dist/, and share links replayed against the CLI's CSVs.
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import zlib from "node:zlib";
import { CSV, ORIGIN, REPLAYS, REPLAY_DIR, ROOT, check } from "./common.mjs";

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

export async function waitReady(page) {
  await page.waitForFunction(() => (window.rotorpath && window.rotorpath.state()?.frames >= 1) || window.rotorpathError, null, { timeout: 60000 });
  return page.evaluate(() => window.rotorpathError ?? null);
}

// The numbers of state() that describe the flight (not the frame rate).
const FLIGHT_KEYS = ["t", "px", "py", "pz", "vx", "vy", "vz", "gamma", "gamma_dot", "T", "Td", "e1_norm", "V4", "steps"];

export async function shareExportChecks(context, page, backend, results) {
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
export async function replayChecks(context, page, backend, results) {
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
