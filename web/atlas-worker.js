// One atlas worker: the page's own wasm (the WebAssembly.Module the page compiled, posted
// here), running the core's atlas one cell at a time (web/atlas.js sends the work).
//
// Messages in:  {kind: "init", module}                     instantiate the module
//               {kind: "job", id, scenario, x, y, controllers}  build that run's atlas
//               {kind: "cell", id, k}                       fly row k of run id
//               {kind: "test-throw"}                        throw an uncaught error (tests)
// Messages out: {kind: "ready"} | {kind: "row", id, k, line, row}
//               | {kind: "error", id, message, fatal} (fatal: this worker is gone)
import init, { AtlasWorker } from "./pkg/rotorpath_app.js";

let ready = null;
let job = null; // {id, atlas}

function fail(id, message, fatal = false) {
  self.postMessage({ kind: "error", id, message: String(message).split("\n")[0], fatal });
}

self.onmessage = async (event) => {
  const m = event.data;
  if (m.kind === "init") {
    ready = init({ module_or_path: m.module }).then(
      () => self.postMessage({ kind: "ready" }),
      (e) => {
        fail(null, "an atlas worker cannot instantiate the wasm module: " + e, true);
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
      if (job) job.atlas.free();
      job = { id: m.id, atlas: new AtlasWorker(m.scenario, m.x, m.y, m.controllers) };
      const error = job.atlas.error();
      if (error) fail(m.id, error);
    } else if (m.kind === "test-throw") {
      // Test-only (web/atlas.js's testKill): an uncaught error, as a broken worker would throw.
      setTimeout(() => {
        throw new Error("an atlas worker threw (forced by a test)");
      });
    } else if (m.kind === "cell") {
      if (!job || job.id !== m.id) return; // a cell of a run that has been replaced
      const r = job.atlas.cell(m.k);
      if (typeof r === "string") fail(m.id, r);
      else self.postMessage({ kind: "row", id: m.id, k: r.k, line: r.line, row: r.row });
    }
  } catch (e) {
    // A trap in the wasm (a panic aborts): this instance is unusable; the page replaces it.
    fail(m.id, "an atlas worker died: " + e, true);
    self.close();
  }
};
