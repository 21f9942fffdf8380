// The picture of docs/ensemble.md (and the README): 256 of the sweep's random starts (seed 1,
// a 20 s time limit) 7.5 s into their flight, in headless Chromium on WebGL2, the ensemble
// window open, the plots panel and the close-up off.
//
//   node web/ensemble-shot.mjs      (needs dist/: web/build.sh) → docs/ensemble.png
import fs from "node:fs";
import path from "node:path";
import { launch } from "./e2e/browsers.mjs";
import { ORIGIN, ROOT, startServer } from "./e2e/common.mjs";
import { waitReady } from "./e2e/share.mjs";

const SECS = Number(process.env.ROTORPATH_SHOT_SECS || 7.5);
const server = await startServer();
const { context, close } = await launch("webgl2");
const page = context.pages()[0] ?? (await context.newPage());
await page.goto(ORIGIN + "/");
const err = await waitReady(page);
if (err) throw new Error(err);
const toml = fs.readFileSync(path.join(ROOT, "assets", "scenarios", "paper.toml"), "utf8");
await page.evaluate((t) => {
  const r = window.rotorpath;
  r.load_scenario(t);
  r.pause();
  r.set("follow", 0);
  r.set("plots", 0);
  r.set("inset", 0);
  r.ensemble({ n: 256, seed: 1, time_limit: 20, scenario: t }).catch(() => {});
}, toml);
// Simulated time, not wall time: the picture is the same however busy the machine is.
await page.waitForFunction((secs) => (window.rotorpath.state().ensemble?.time_secs ?? 0) >= secs, SECS, { timeout: 120000, polling: 100 });
const out = path.join(ROOT, "docs", "ensemble.png");
await page.screenshot({ path: out });
const s = await page.evaluate(() => window.rotorpath.state().ensemble);
console.log(`ensemble-shot: ${out} at t = ${s.time_secs.toFixed(2)} s: ${s.converged} converged, ${s.flying} flying`);
await page.evaluate(() => window.rotorpath.ensemble_stop());
await close();
server.kill();
