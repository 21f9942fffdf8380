// Loads the wasm app (web/pkg, made by web/build.sh), starts it on the canvas, and exposes
// `window.rotorpath` for scripts and tests. Everything is served from this origin.
import init, { WebHandle } from "./pkg/rotorpath_app.js";
import { atlasRunner, download } from "./atlas.js";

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

function expose(handle, module) {
  const atlas = atlasRunner(handle, module);
  // The atlas window's buttons call these (crates/app/src/ui/atlas.rs).
  window.rotorpathAtlasStart = (options) => atlas(options).catch(() => {});
  window.rotorpathDownload = download;
  window.rotorpath = {
    atlas,
    atlas_csv: guard(handle, () => handle.atlas_csv(), null),
    atlas_png: guard(handle, () => handle.atlas_png(), null),
    atlas_fly: guard(handle, (c, ix, iy) => handle.atlas_fly(c, ix, iy)),
    state: guard(handle, () => handle.state(), null),
    set: guard(handle, (name, value) => handle.set(name, value)),
    get: guard(handle, (name) => handle.get(name), null),
    play: guard(handle, () => handle.play()),
    pause: guard(handle, () => handle.pause()),
    reset: guard(handle, () => handle.reset()),
    step: guard(handle, (n) => handle.step(n)),
    load_scenario: guard(handle, (toml) => handle.load_scenario(toml)),
    check_scenario: guard(handle, (toml) => handle.check_scenario(toml)),
    params: guard(handle, () => handle.params(), null),
    scenario_toml: guard(handle, () => handle.scenario_toml(), null),
    view: guard(handle, () => handle.view(), null),
    has_panicked: () => handle.has_panicked(),
    panic_message: () => handle.panic_message() ?? null,
    destroy: () => handle.destroy(),
  };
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
  let module;
  try {
    module = await compile();
    await init({ module_or_path: module });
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
  watchFirstFrame(handle);
}

main();
