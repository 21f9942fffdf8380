// What the atlas's and the ensemble's runners share: a Web Worker running the page's own wasm
// module (compiled once by web/loader.js and posted to it), whose deaths come back as one line.

// A worker of `url` (relative to this file's directory), given `module`: its messages go to
// `onMessage(slot, data)`, an uncaught error or an unreadable message to `die(slot, line)`
// (`what` names it there: "an atlas worker", "a worker"), and `fields` are the slot's own.
// Returns the slot, `{w, dead: false, heard, ...fields}`.
export function spawnWorker(url, module, what, prefix, fields, onMessage, die) {
  const w = new Worker(new URL(url, import.meta.url), { type: "module" });
  const slot = { w, dead: false, heard: performance.now(), ...fields };
  w.onmessage = (e) => onMessage(slot, e.data);
  w.onerror = (e) => {
    e.preventDefault();
    die(slot, `${prefix}: ${what} died: ` + (e.message || "script error"));
  };
  w.onmessageerror = () => die(slot, `${prefix}: ${what} sent a message that cannot be read`);
  w.postMessage({ kind: "init", module });
  return slot;
}
