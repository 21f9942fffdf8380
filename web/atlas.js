// The convergence atlas in the page: `window.rotorpath.atlas(options)`. The app plans the run
// (handle.atlas_begin: it checks the options and opens the atlas window), then Web Workers —
// by default one per core but one (navigator.hardwareConcurrency − 1, at least 1), or
// `options.workers` — fly the cells with the core's wasm — the
// page's own module, compiled once and posted to each worker (web/atlas-worker.js). Rows go
// to the app as they arrive (handle.atlas_receive), so the heat maps fill in while the main
// thread only relays messages; the Promise resolves with every row, in the CSV's order
// (controller, ix, iy), or rejects with an Error whose message is one line naming the problem.

import { spawnWorker } from "./workers.js";

// Cells handed to each worker ahead of its answers, so that it never waits for the main
// thread: there a painted frame can hold up message handling for a long time (a
// software-rendered frame on a busy machine, measured: with 2 ahead, 32 cells that take 2 s of
// worker time took 6–9 s). More would cost more at a new run's start: a worker finishes the
// cells it holds of the old run first.
const IN_FLIGHT = 16;

// A worker holding cells that has sent nothing for this long (and for 20 times the slowest
// cell of the run so far) is taken for dead: a worker the browser terminated, or one hung,
// sends no error event. The run then fails with a message; it never resolves short.
const STALL_MIN_MS = 20000;
const STALL_CELLS = 20;
const STALL_START_MS = 60000;

export function atlasRunner(handle, module) {
  // One worker per core but one: the main thread (and, without a GPU, the renderer) keeps a
  // core, so frames keep coming while the atlas runs. Measured here (2 cores, software
  // rendering): with a worker on each core, WebGPU painted no frame in a 3.3 s run.
  const cores = Math.max(1, Math.floor(Number(navigator.hardwareConcurrency)) || 1);
  const defaultSize = Math.max(1, cores - 1);
  let slots = [];
  let run = null;
  let stallMinMs = STALL_MIN_MS;
  let watchdog = null;

  function spawn() {
    return spawnWorker("./atlas-worker.js", module, "an atlas worker", "atlas", { job: null, pending: new Set(), ready: false }, onMessage, die);
  }

  function die(slot, message) {
    if (slot.dead) return;
    slot.dead = true;
    slot.w.terminate();
    slots = slots.filter((s) => s !== slot);
    if (run && run.slots.includes(slot)) fail(run, message);
  }

  function fail(r, message) {
    if (run !== r) return;
    run = null;
    // Said in the message too: what is in is not the atlas (atlas_csv() stays null).
    message += ` (the atlas is incomplete: ${r.done} of ${r.total} rows in; no CSV is written)`;
    try {
      handle.atlas_fail(r.id, message);
    } catch {
      // The app is gone; the rejection still says why.
    }
    r.reject(new Error(message));
  }

  function feed(slot) {
    const r = run;
    if (!r || slot.dead || !r.slots.includes(slot)) return;
    if (slot.job !== r.id) {
      slot.job = r.id;
      slot.pending.clear();
      const p = r.plan;
      slot.w.postMessage({ kind: "job", id: r.id, scenario: p.scenario, x: p.x, y: p.y, controllers: p.controllers });
    }
    while (slot.pending.size < IN_FLIGHT && r.next < r.total) {
      const k = r.next++;
      slot.pending.add(k);
      slot.w.postMessage({ kind: "cell", id: r.id, k });
    }
  }

  // Every second while a run goes on: a worker with cells and no word from it past the bound.
  function watch() {
    const r = run;
    if (!r) {
      clearInterval(watchdog);
      watchdog = null;
      return;
    }
    const now = performance.now();
    const bound = Math.max(stallMinMs, STALL_CELLS * r.slowestMs);
    for (const slot of r.slots) {
      // A new worker compiles and instantiates the module first: judged from its "ready" on
      // (until then, only past STALL_START_MS).
      const limit = slot.ready ? bound : Math.max(bound, STALL_START_MS);
      if (!slot.dead && slot.pending.size > 0 && now - slot.heard > limit) {
        die(slot, `atlas: an atlas worker stopped answering (nothing for ${((now - slot.heard) / 1000).toFixed(1)} s: terminated or hung)`);
        return;
      }
    }
  }

  function onMessage(slot, m) {
    const now = performance.now();
    if (run && m.kind === "row" && m.id === run.id) run.slowestMs = Math.max(run.slowestMs, now - slot.heard);
    slot.heard = now;
    if (m.kind === "ready") {
      slot.ready = true;
      return;
    }
    if (m.kind === "error") {
      if (m.fatal) die(slot, "atlas: " + m.message);
      else if (run && (m.id === null || m.id === run.id)) fail(run, m.message);
      return;
    }
    if (m.kind !== "row") return;
    const r = run;
    if (!r || m.id !== r.id || slot.job !== r.id) return; // a row of a replaced run
    slot.pending.delete(m.k);
    if (r.rows[m.k] === undefined) r.done++;
    r.rows[m.k] = m.row;
    let refused;
    try {
      refused = handle.atlas_receive(r.id, m.k, m.line);
    } catch (e) {
      refused = "rotorpath error: " + e;
    }
    if (refused) {
      fail(r, "atlas: " + String(refused).split("\n")[0]);
      return;
    }
    if (r.done === r.total) {
      run = null;
      r.resolve(r.rows);
      return;
    }
    feed(slot);
  }

  function atlas(options) {
    return new Promise((resolve, reject) => {
      if (handle.has_panicked()) {
        reject(new Error("rotorpath has panicked: " + (handle.panic_message() ?? "")));
        return;
      }
      let plan;
      try {
        plan = handle.atlas_begin(options === undefined ? null : options);
      } catch (e) {
        reject(new Error("rotorpath error: " + e));
        return;
      }
      if (typeof plan === "string") {
        reject(new Error(plan));
        return;
      }
      if (run) fail(run, "atlas: superseded by a new atlas");
      // Workers beyond this run's count stay idle (a worker finishes the cells it holds of an
      // old run first, and its rows of that run are dropped).
      const size = Math.max(1, plan.workers ?? defaultSize);
      while (slots.length < size) slots.push(spawn());
      run = { id: plan.id, plan, total: plan.rows, next: 0, done: 0, rows: new Array(plan.rows), slots: slots.slice(0, size), slowestMs: 0, resolve, reject };
      const now = performance.now();
      for (const slot of run.slots) {
        slot.heard = now;
        feed(slot);
      }
      watchdog ??= setInterval(watch, 1000);
    });
  }

  // Test-only (web/loader.js exposes these with ?test): kill a worker of the running atlas as
  // the browser would, without a word ("terminate"), or make it throw an uncaught error
  // ("error"); and shorten the stall bound (ms).
  atlas.testKill = (how) => {
    const slot = run?.slots.find((s) => !s.dead);
    if (!slot) return "no atlas is running";
    if (how === "terminate") slot.w.terminate();
    else if (how === "error") slot.w.postMessage({ kind: "test-throw" });
    else return `unknown way to kill a worker: ${how}`;
    return null;
  };
  atlas.testStallMs = (ms) => {
    stallMinMs = Number.isFinite(ms) && ms > 0 ? ms : STALL_MIN_MS;
  };
  return atlas;
}

// Save `bytes` as a file named `name` (the atlas window's CSV and PNG buttons).
export function download(name, mime, bytes) {
  const url = URL.createObjectURL(new Blob([bytes], { type: mime }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}
