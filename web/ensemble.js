// The ensemble in the page: `window.rotorpath.ensemble(options)`. The app checks the options
// and makes the plan (handle.ensemble_begin; the panel's Start button and a slider's restart
// make one too), which this runner picks up (handle.ensemble_take_plan) and hands to Web
// Workers — one per core but one by default, as the atlas's, or `options.workers` — each
// flying its share of the vehicles with the core's wasm (web/ensemble-worker.js). Every tick a
// worker sends goes to the app (handle.ensemble_receive), which draws it and answers with the
// worker's new horizon (it flies on meanwhile): the pacing is the app's. The Promise resolves with
// `state().ensemble` once every run has ended, or rejects with a one-line Error (bad options,
// a worker died, superseded by a new run, stopped).

import { spawnWorker } from "./workers.js";

// How often the runner looks for a plan the app made without it (the panel's buttons).
const PLAN_POLL_MS = 100;

// A worker that has sent nothing for this long while it had vehicles to fly is taken for dead
// (a worker the browser terminated sends no error event): the run fails with a message. A
// worker flying sends a tick every 1/30 s of wall time, or after a chunk however long that
// took (1,024 vehicles on one worker: well under a second here).
const STALL_MS = 20000;

export function ensembleRunner(handle, module) {
  const cores = Math.max(1, Math.floor(Number(navigator.hardwareConcurrency)) || 1);
  const defaultSize = Math.max(1, cores - 1);
  const pool = [];
  let run = null; // {id, size, slots, done: Set}
  let waiters = [];
  // The main thread's share of the simulation: how long handing each tick to the app took (the
  // frame gaps the ensemble itself can cause), for the current or last run.
  let stats = { ticks: 0, main_ms: 0, max_tick_ms: 0 };
  let stallMs = STALL_MS;

  function spawn() {
    return spawnWorker("./ensemble-worker.js", module, "a worker", "ensemble", {}, onMessage, die);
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
      run = null;
      settle((w) => w.reject(new Error("ensemble: superseded by a new ensemble")));
    }
    const size = Math.max(1, Math.min(plan.workers ?? defaultSize, plan.vehicles));
    while (pool.length < size) pool.push(spawn());
    const slots = pool.slice(0, size);
    run = { id: plan.id, size, slots, done: new Set() };
    stats = { ticks: 0, main_ms: 0, max_tick_ms: 0 };
    const now = performance.now();
    slots.forEach((slot, w) => {
      slot.heard = now;
      slot.w.postMessage({ kind: "job", id: plan.id, scenario: plan.scenario, settings: plan.settings, w, workers: size });
    });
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
      // Waiting is the runner's doing, not the worker's silence.
      r.slots[w].heard = performance.now() + next.wait;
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
    slot.heard = performance.now();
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

  // Every second while a run goes on: a worker with vehicles to fly and no word past the bound.
  setInterval(() => {
    const r = run;
    if (!r) return;
    const now = performance.now();
    r.slots.forEach((slot, w) => {
      if (!slot.dead && !r.done.has(w) && now - slot.heard > stallMs) {
        die(slot, `ensemble: a worker stopped answering (nothing for ${((now - slot.heard) / 1000).toFixed(1)} s: terminated or hung)`);
      }
    });
  }, 1000);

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
  // Test-only (web/loader.js exposes these with ?test): terminate a worker of the running
  // ensemble as the browser would, without a word, and shorten the stall bound (ms).
  ensemble.testKill = () => {
    const slot = run?.slots.find((s) => !s.dead);
    if (!slot) return "no ensemble is running";
    slot.w.terminate();
    return null;
  };
  ensemble.testStallMs = (ms) => {
    stallMs = Number.isFinite(ms) && ms > 0 ? ms : STALL_MS;
  };
  return ensemble;
}
