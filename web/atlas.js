// The convergence atlas in the page: `window.rotorpath.atlas(options)`. The app plans the run
// (handle.atlas_begin: it checks the options and opens the atlas window), then Web Workers —
// by default one per core but one (navigator.hardwareConcurrency − 1, at least 1), or
// `options.workers` — fly the cells with the core's wasm — the
// page's own module, compiled once and posted to each worker (web/atlas-worker.js). Rows go
// to the app as they arrive (handle.atlas_receive), so the heat maps fill in while the main
// thread only relays messages; the Promise resolves with every row, in the CSV's order
// (controller, ix, iy), or rejects with an Error whose message is one line naming the problem.

// Cells handed to each worker ahead of its answers, so that it never waits for the main
// thread: there a painted frame can hold up message handling for a long time (a
// software-rendered frame on a busy machine, measured: with 2 ahead, 32 cells that take 2 s of
// worker time took 6–9 s). More would cost more at a new run's start: a worker finishes the
// cells it holds of the old run first.
const IN_FLIGHT = 16;

export function atlasRunner(handle, module) {
  // One worker per core but one: the main thread (and, without a GPU, the renderer) keeps a
  // core, so frames keep coming while the atlas runs. Measured here (2 cores, software
  // rendering): with a worker on each core, WebGPU painted no frame in a 3.3 s run.
  const cores = Math.max(1, Math.floor(Number(navigator.hardwareConcurrency)) || 1);
  const defaultSize = Math.max(1, cores - 1);
  let slots = [];
  let run = null;

  function spawn() {
    const w = new Worker(new URL("./atlas-worker.js", import.meta.url), { type: "module" });
    const slot = { w, job: null, pending: new Set(), dead: false };
    w.onmessage = (e) => onMessage(slot, e.data);
    w.onerror = (e) => {
      e.preventDefault();
      die(slot, "atlas: an atlas worker died: " + (e.message || "script error"));
    };
    w.onmessageerror = () => die(slot, "atlas: an atlas worker sent a message that cannot be read");
    w.postMessage({ kind: "init", module });
    return slot;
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

  function onMessage(slot, m) {
    if (m.kind === "ready") return;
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

  return function atlas(options) {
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
      run = { id: plan.id, plan, total: plan.rows, next: 0, done: 0, rows: new Array(plan.rows), slots: slots.slice(0, size), resolve, reject };
      for (const slot of run.slots) feed(slot);
    });
  };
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
