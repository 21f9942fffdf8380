// The ensemble in the page: `window.rotorpath.ensemble(options)`. The app checks the options
// and makes the plan (handle.ensemble_begin; the panel's Start button and a slider's restart
// make one too), which this runner picks up (handle.ensemble_take_plan) and hands to Web
// Workers — one per core but one by default, as the atlas's, or `options.workers` — each
// flying its share of the vehicles with the core's wasm (web/ensemble-worker.js). Every tick a
// worker sends goes to the app (handle.ensemble_receive), which draws it and answers with the
// worker's new horizon (it flies on meanwhile): the pacing is the app's. The Promise resolves with
// `state().ensemble` once every run has ended, or rejects with a one-line Error (bad options,
// a worker died, superseded by a new run, stopped).

// How often the runner looks for a plan the app made without it (the panel's buttons).
const PLAN_POLL_MS = 100;

export function ensembleRunner(handle, module) {
  const cores = Math.max(1, Math.floor(Number(navigator.hardwareConcurrency)) || 1);
  const defaultSize = Math.max(1, cores - 1);
  const pool = [];
  let run = null; // {id, size, slots, done: Set}
  let waiters = [];
  // The main thread's share of the simulation: how long handing each tick to the app took (the
  // frame gaps the ensemble itself can cause), for the current or last run.
  let stats = { ticks: 0, main_ms: 0, max_tick_ms: 0 };

  function spawn() {
    const w = new Worker(new URL("./ensemble-worker.js", import.meta.url), { type: "module" });
    const slot = { w, dead: false };
    w.onmessage = (e) => onMessage(slot, e.data);
    w.onerror = (e) => {
      e.preventDefault();
      die(slot, "ensemble: a worker died: " + (e.message || "script error"));
    };
    w.onmessageerror = () => die(slot, "ensemble: a worker sent a message that cannot be read");
    w.postMessage({ kind: "init", module });
    return slot;
  }

  function die(slot, message) {
    if (slot.dead) return;
    slot.dead = true;
    slot.w.terminate();
    const i = pool.indexOf(slot);
    if (i >= 0) pool.splice(i, 1);
    if (run && run.slots.includes(slot)) fail(run, message);
  }

  function fail(r, message) {
    if (run !== r) return;
    run = null;
    try {
      handle.ensemble_fail(r.id, message);
    } catch {
      // The app is gone; the rejection still says why.
    }
    settle((w) => w.reject(new Error(message)));
  }

  function settle(f) {
    const ws = waiters;
    waiters = [];
    ws.forEach(f);
  }

  function start(plan) {
    if (run) {
      // Superseded: the old run's workers get the new job; their late ticks are dropped.
      const old = run;
      run = null;
      settle((w) => w.reject(new Error("ensemble: superseded by a new ensemble")));
      void old;
    }
    const size = Math.max(1, Math.min(plan.workers ?? defaultSize, plan.vehicles));
    while (pool.length < size) pool.push(spawn());
    const slots = pool.slice(0, size);
    run = { id: plan.id, size, slots, done: new Set() };
    stats = { ticks: 0, main_ms: 0, max_tick_ms: 0 };
    slots.forEach((slot, w) =>
      slot.w.postMessage({ kind: "job", id: plan.id, scenario: plan.scenario, settings: plan.settings, w, workers: size }),
    );
    for (const slot of pool.slice(size)) slot.w.postMessage({ kind: "drop" });
  }

  function answer(r, w, next) {
    if (run !== r) return;
    if (typeof next === "string") {
      // Refused: a stale run (stopped, or replaced in the app), or a tick that does not fit.
      if (next.includes("is not the current one")) {
        run = null;
        r.slots.forEach((s) => s.w.postMessage({ kind: "drop" }));
        settle((x) => x.reject(new Error("ensemble: stopped")));
      } else fail(r, "ensemble: " + next.split("\n")[0]);
      return;
    }
    if (next.advance !== undefined) {
      r.slots[w].w.postMessage({ kind: "advance", id: r.id, until: next.advance, chunk: next.chunk, clock: next.clock, playback: next.playback, lead: next.lead });
    } else if (next.wait !== undefined) {
      setTimeout(() => {
        if (run !== r) return;
        let n;
        try {
          n = handle.ensemble_next(r.id, w);
        } catch (e) {
          n = "rotorpath error: " + e;
        }
        answer(r, w, n);
      }, next.wait);
    } else if (next.done) {
      r.done.add(w);
      if (r.done.size === r.size) {
        run = null;
        let s = null;
        try {
          s = handle.state()?.ensemble ?? null;
        } catch {
          // Resolved without the summary.
        }
        settle((x) => x.resolve(s));
      }
    }
  }

  function onMessage(slot, m) {
    if (m.kind === "ready") return;
    const r = run;
    if (m.kind === "error") {
      if (m.fatal) die(slot, "ensemble: " + m.message);
      else if (r && (m.id === null || m.id === r.id)) fail(r, m.message);
      return;
    }
    if (m.kind !== "tick" || !r || m.id !== r.id) return; // a tick of a replaced run
    let next;
    const t0 = performance.now();
    try {
      next = handle.ensemble_receive(r.id, m.w, r.size, m.tick, m.busy_ms);
    } catch (e) {
      next = "rotorpath error: " + e;
    }
    const ms = performance.now() - t0;
    stats.ticks++;
    stats.main_ms += ms;
    stats.max_tick_ms = Math.max(stats.max_tick_ms, ms);
    answer(r, m.w, next);
  }

  function poll() {
    if (handle.has_panicked()) return;
    let plan = null;
    try {
      plan = handle.ensemble_take_plan();
    } catch {
      return;
    }
    if (plan) start(plan);
  }
  setInterval(poll, PLAN_POLL_MS);

  function ensemble(options) {
    return new Promise((resolve, reject) => {
      if (handle.has_panicked()) {
        reject(new Error("rotorpath has panicked: " + (handle.panic_message() ?? "")));
        return;
      }
      let r;
      try {
        r = handle.ensemble_begin(options === undefined ? null : options);
      } catch (e) {
        r = "rotorpath error: " + e;
      }
      if (typeof r === "string") {
        reject(new Error(r));
        return;
      }
      poll();
      waiters.push({ resolve, reject });
    });
  }
  ensemble.stop = () => {
    try {
      handle.ensemble_stop();
    } catch {
      // Gone: nothing to stop.
    }
    if (run) {
      const r = run;
      run = null;
      r.slots.forEach((s) => s.w.postMessage({ kind: "drop" }));
      settle((x) => x.reject(new Error("ensemble: stopped")));
    }
    return null;
  };
  // {ticks, main_ms, max_tick_ms} of the current (or last) run.
  ensemble.stats = () => ({ ...stats });
  return ensemble;
}
