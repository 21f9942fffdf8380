// Loads the wasm app (web/pkg, made by web/build.sh), starts it on the canvas, and exposes
// `window.rotorpath` for scripts and tests. Everything is served from this origin.
import init, { WebHandle } from "./pkg/rotorpath_app.js";
import { atlasRunner, download } from "./atlas.js";
import { ensembleRunner } from "./ensemble.js";

const loading = document.getElementById("loading");
const errorBox = document.getElementById("error");
const errorText = document.getElementById("error_text");

function showError(message) {
  loading.hidden = true;
  errorText.textContent = String(message);
  errorBox.hidden = false;
  window.rotorpathError = String(message);
}

// Wrap a wasm call: a panic or a destroyed app becomes an error string, never an exception.
function guard(handle, fn, fallback) {
  return (...args) => {
    if (handle.has_panicked()) {
      return fallback === undefined ? "rotorpath has panicked: " + (handle.panic_message() ?? "") : fallback;
    }
    try {
      const r = fn(...args);
      return r === undefined ? null : r;
    } catch (e) {
      return "rotorpath error: " + e;
    }
  };
}

// step(n): up to step_sync_max() steps at once (null or an error string, as before); more are
// flown in chunks of ~30 ms of stepping each, as a Promise of null or an error string, with the
// page free (input, frames) between chunks. window.rotorpath.last_step_stats() says how many
// chunks there were and how long the longest took.
const STEP_CHUNK_MS = 30;

function stepper(handle) {
  const syncMax = WebHandle.step_sync_max();
  let lastStats = null;
  const step = (n) => {
    if (handle.has_panicked()) return "rotorpath has panicked: " + (handle.panic_message() ?? "");
    if (!(typeof n === "number" && n > syncMax)) {
      try {
        return handle.step(n);
      } catch (e) {
        return "rotorpath error: " + e;
      }
    }
    let began;
    try {
      began = handle.step_begin(n);
    } catch (e) {
      began = "rotorpath error: " + e;
    }
    if (began !== null && began !== undefined) return Promise.resolve(began);
    const stats = { n, chunks: 0, chunk_ms: [], max_chunk_ms: 0, total_ms: 0 };
    lastStats = stats;
    return new Promise((resolve) => {
      const started = performance.now();
      // A message to itself: the next chunk runs as a new task (after pending input and
      // frames), without setTimeout's 4 ms clamp.
      const channel = new MessageChannel();
      channel.port1.onmessage = () => {
        let r;
        const t0 = performance.now();
        try {
          r = handle.has_panicked() ? "rotorpath has panicked: " + (handle.panic_message() ?? "") : handle.step_continue(STEP_CHUNK_MS);
        } catch (e) {
          r = "rotorpath error: " + e;
        }
        const ms = performance.now() - t0;
        stats.chunks++;
        stats.chunk_ms.push(ms);
        stats.max_chunk_ms = Math.max(stats.max_chunk_ms, ms);
        if (typeof r === "number") {
          stats.progress = r;
          channel.port2.postMessage(null);
        } else {
          stats.total_ms = performance.now() - started;
          channel.port1.close();
          resolve(r === undefined ? null : r);
        }
      };
      channel.port2.postMessage(null);
    });
  };
  return { step, lastStats: () => lastStats };
}

function expose(handle, module) {
  const stepping = stepper(handle);
  const atlas = atlasRunner(handle, module);
  const ensemble = ensembleRunner(handle, module);
  // The atlas window's buttons call these (crates/app/src/ui/atlas.rs).
  window.rotorpathAtlasStart = (options) => atlas(options).catch(() => {});
  window.rotorpathDownload = download;
  window.rotorpath = {
    atlas: (options) => atlas(options),
    atlas_csv: guard(handle, () => handle.atlas_csv(), null),
    atlas_png: guard(handle, () => handle.atlas_png(), null),
    atlas_fly: guard(handle, (c, ix, iy) => handle.atlas_fly(c, ix, iy)),
    ensemble: (options) => ensemble(options),
    ensemble_stop: () => ensemble.stop(),
    ensemble_stats: () => ensemble.stats(),
    ensemble_csv: guard(handle, () => handle.ensemble_csv(), null),
    ensemble_fly: guard(handle, (k) => handle.ensemble_fly(k)),
    state: guard(handle, () => handle.state(), null),
    set: guard(handle, (name, value) => handle.set(name, value)),
    get: guard(handle, (name) => handle.get(name), null),
    play: guard(handle, () => handle.play()),
    pause: guard(handle, () => handle.pause()),
    reset: guard(handle, () => handle.reset()),
    step: stepping.step,
    last_step_stats: stepping.lastStats,
    link: guard(handle, () => handle.link(), null),
    copy_link: guard(handle, () => handle.copy_link(), null),
    open_link: guard(handle, (text) => handle.open_link(text)),
    export: guard(handle, (kind) => handle.export(kind)),
    csv: guard(handle, () => handle.csv(), null),
    load_scenario: guard(handle, (toml) => handle.load_scenario(toml)),
    check_scenario: guard(handle, (toml) => handle.check_scenario(toml)),
    params: guard(handle, () => handle.params(), null),
    scenario_toml: guard(handle, () => handle.scenario_toml(), null),
    view: guard(handle, () => handle.view(), null),
    has_panicked: () => handle.has_panicked(),
    panic_message: () => handle.panic_message() ?? null,
    destroy: () => handle.destroy(),
  };
  // Test-only handles, only when the address asks for them (?test).
  if (new URLSearchParams(location.search).has("test")) {
    window.rotorpath.test = {
      panic: (message) => handle.test_panic(message),
      atlas_kill_worker: (how) => atlas.testKill(how),
      atlas_stall_ms: (ms) => atlas.testStallMs(ms),
      ensemble_kill_worker: () => ensemble.testKill(),
      ensemble_stall_ms: (ms) => ensemble.testStallMs(ms),
    };
  }
}

// The fragment is a share link (web/.. crates/app/src/share.rs): open it, now and whenever it
// changes. A bad one leaves the flight as it is and says why in the status bar.
function openLink(handle) {
  const fragment = location.hash.slice(1);
  // ("copy link" writes the address bar with history.replaceState, which fires no hashchange.)
  if (!fragment || handle.has_panicked()) return;
  let r;
  try {
    r = handle.open_link(fragment);
  } catch (e) {
    r = "link: " + e;
  }
  window.rotorpathLinkError = r ?? null;
}

// Milliseconds from navigation start to the first frame eframe drew.
function watchFirstFrame(handle) {
  const poll = () => {
    const s = handle.has_panicked() ? null : handle.state();
    if (s && s.frames >= 1) {
      window.rotorpathFirstFrameMs = performance.now();
      loading.hidden = true;
      return;
    }
    requestAnimationFrame(poll);
  };
  requestAnimationFrame(poll);
}

function watchPanic(handle) {
  const timer = setInterval(() => {
    if (handle.has_panicked()) {
      clearInterval(timer);
      const msg = handle.panic_message() ?? "unknown panic";
      const stack = handle.panic_callstack() ?? "";
      showError(msg + (stack ? "\n\n" + stack : ""));
      handle.destroy();
    }
  }, 250);
}

// Compile the wasm once: the page instantiates it, and so does every atlas worker.
async function compile() {
  const url = new URL("./pkg/rotorpath_app_bg.wasm", import.meta.url);
  try {
    return await WebAssembly.compileStreaming(fetch(url));
  } catch {
    // A server that does not say application/wasm: compile from the bytes.
    return WebAssembly.compile(await (await fetch(url)).arrayBuffer());
  }
}

async function main() {
  let module, wasm;
  try {
    module = await compile();
    wasm = await init({ module_or_path: module });
  } catch (e) {
    showError("Could not load the WebAssembly module: " + e);
    return;
  }
  const handle = new WebHandle();
  window.rotorpathHandle = handle;
  const canvas = document.getElementById("rotorpath_canvas");
  watchPanic(handle);
  try {
    await handle.start(canvas);
  } catch (e) {
    showError("Could not start: " + e);
    return;
  }
  expose(handle, module);
  // The wasm instance's linear memory, bytes (it only grows: web/soak.mjs watches it).
  window.rotorpath.memory_bytes = () => wasm.memory.buffer.byteLength;
  openLink(handle);
  window.addEventListener("hashchange", () => openLink(handle));
  watchFirstFrame(handle);
}

main();
