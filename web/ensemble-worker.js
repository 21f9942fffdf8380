// One ensemble worker: the page's own wasm (the WebAssembly.Module the page compiled, posted
// here), flying its share of the vehicles (vehicles w, w + W, …) a batch at a time, to the
// time the app asks for (web/ensemble.js relays).
//
// Messages in:  {kind: "init", module}                          instantiate the module
//               {kind: "job", id, scenario, settings, w, workers}  build this run's share; reply with t = 0
//               {kind: "advance", id, until}                    fly on to `until` s
//               {kind: "drop"}                                  forget the run
// Messages out: {kind: "ready"} | {kind: "tick", id, w, tick, busy_ms}
//               | {kind: "error", id, message, fatal} (fatal: this worker is gone)
import init, { EnsembleWorker } from "./pkg/rotorpath_app.js";

let ready = null;
let job = null; // {id, w, part}

function fail(id, message, fatal = false) {
  self.postMessage({ kind: "error", id, message: String(message).split("\n")[0], fatal });
}

function fly(until) {
  const t0 = performance.now();
  const tick = job.part.advance(until);
  const busy_ms = performance.now() - t0;
  if (typeof tick === "string") {
    fail(job.id, tick);
    return;
  }
  self.postMessage({ kind: "tick", id: job.id, w: job.w, tick, busy_ms }, [tick.poses.buffer]);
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
      job = { id: m.id, w: m.w, part: new EnsembleWorker(m.scenario, m.settings, m.w, m.workers) };
      const error = job.part.error();
      if (error) fail(m.id, error);
      else fly(0);
    } else if (m.kind === "advance") {
      if (job && job.id === m.id) fly(m.until);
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
