// One ensemble worker: the page's own wasm (the WebAssembly.Module the page compiled, posted
// here), flying its share of the vehicles (vehicles w, w + W, …) toward the horizon the app
// last gave (web/ensemble.js relays), `chunk` simulated seconds at a time, a tick after each —
// without waiting for the answer, which only moves the horizon on (the page's main thread may
// be busy painting for a fifth of a second).
//
// Messages in:  {kind: "init", module}                          instantiate the module
//               {kind: "job", id, scenario, settings, w, workers}  build this run's share; tick at t = 0
//               {kind: "advance", id, until, chunk, clock, playback, lead}
//                                                               the horizon, s, the step between ticks, and
//                                                               the app's clock now: the worker keeps it
//                                                               running and stays within `lead` s (wall) of it
//               {kind: "drop"}                                  forget the run
// Messages out: {kind: "ready"} | {kind: "tick", id, w, tick, busy_ms}
//               | {kind: "error", id, message, fatal} (fatal: this worker is gone)
import init, { EnsembleWorker } from "./pkg/rotorpath_app.js";

let ready = null;
let job = null; // {id, w, part, t, until, chunk, clock: {sim, wall, playback, lead}, flying}

// The next chunk runs as a new task (after pending messages: a new horizon, a new job),
// without setTimeout's 4 ms clamp.
const channel = new MessageChannel();
channel.port1.onmessage = () => step();

function fail(id, message, fatal = false) {
  self.postMessage({ kind: "error", id, message: String(message).split("\n")[0], fatal });
}

function fly(until) {
  const t0 = performance.now();
  const tick = job.part.advance(until);
  const busy_ms = performance.now() - t0;
  if (typeof tick === "string") {
    fail(job.id, tick);
    job.until = -1;
    return;
  }
  job.t = Math.max(job.t, tick.time_secs);
  self.postMessage({ kind: "tick", id: job.id, w: job.w, tick, busy_ms }, [tick.poses.buffer]);
}

// The app's clock as this worker keeps it running, simulated s.
function clock() {
  const c = job.clock;
  return c ? c.sim + ((performance.now() - c.wall) / 1000) * c.playback : Infinity;
}

// One chunk toward the horizon, then the next as a new task while there is more to fly; a
// chunk that would take the worker more than `lead` ahead of the clock waits until it would
// not (the work spread over the frames, not flown to the horizon in a burst).
function step() {
  if (!job) return;
  job.flying = false;
  if (job.t >= job.until) return;
  const target = Math.min(job.until, job.t + job.chunk);
  const early = target - (clock() + job.clock.lead * job.clock.playback);
  if (early > 0) {
    job.flying = true;
    setTimeout(step, Math.min(1000, (early / job.clock.playback) * 1000));
    return;
  }
  try {
    fly(Math.min(job.until, job.t + job.chunk));
  } catch (e) {
    fail(job.id, "an ensemble worker died: " + e, true);
    self.close();
    return;
  }
  if (job.t < job.until) {
    job.flying = true;
    channel.port2.postMessage(null);
  }
}

self.onmessage = async (event) => {
  const m = event.data;
  if (m.kind === "init") {
    ready = init({ module_or_path: m.module }).then(
      () => self.postMessage({ kind: "ready" }),
      (e) => {
        fail(null, "an ensemble worker cannot instantiate the wasm module: " + e, true);
        throw e;
      },
    );
    return;
  }
  try {
    await ready;
  } catch {
    return;
  }
  try {
    if (m.kind === "job") {
      if (job) job.part.free();
      job = { id: m.id, w: m.w, part: new EnsembleWorker(m.scenario, m.settings, m.w, m.workers), t: 0, until: 0, chunk: 0, clock: null, flying: false };
      const error = job.part.error();
      if (error) fail(m.id, error);
      else fly(0);
    } else if (m.kind === "advance") {
      if (!job || job.id !== m.id) return;
      job.until = m.until;
      job.chunk = m.chunk;
      job.clock = { sim: m.clock, wall: performance.now(), playback: m.playback, lead: m.lead };
      if (!job.flying) step();
    } else if (m.kind === "drop") {
      if (job) job.part.free();
      job = null;
    }
  } catch (e) {
    // A trap in the wasm (a panic aborts): this instance is unusable; the page replaces it.
    fail(m.id, "an ensemble worker died: " + e, true);
    self.close();
  }
};
