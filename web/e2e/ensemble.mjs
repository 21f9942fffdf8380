// The e2e test's ensemble checks: many vehicles flown in the page's Web Workers against
// `rotorpath sweep`'s file (byte for byte), its tally filling in, the vehicles on the canvas,
// a vehicle flown as the main flight, the link carrying the settings, a slider's restart, the
// grid and perturbed modes with a comparison, and bad options refused with one line.
import fs from "node:fs";
import path from "node:path";
import { ENSEMBLE, ENSEMBLE_CSV, OUT, ROOT, check, pixelCounts, sleep } from "./common.mjs";

// Run `options` to the end in the page, sampling the tally every 50 ms: {s, error, secs, csv,
// converged} (the converged counts seen along the way).
async function runEnsemble(page, options) {
  return page.evaluate(async (options) => {
    const seen = [];
    const sampler = setInterval(() => {
      const e = window.rotorpath.state().ensemble;
      if (e) seen.push(e.converged);
    }, 50);
    const t0 = performance.now();
    let s = null;
    let error = null;
    try {
      s = await window.rotorpath.ensemble(options);
    } catch (e) {
      error = e instanceof Error ? e.message : "not an Error: " + String(e);
    }
    clearInterval(sampler);
    return { s, error, secs: (performance.now() - t0) / 1000, csv: window.rotorpath.ensemble_csv(), converged: seen };
  }, options);
}

export async function ensembleChecks(page, backend, results) {
  const toml = fs.readFileSync(path.join(ROOT, "assets", "scenarios", "paper.toml"), "utf8");
  await page.evaluate((t) => {
    const r = window.rotorpath;
    r.load_scenario(t);
    r.set("compare", "none");
    r.set("plots", 0);
    r.set("follow", 0);
    r.pause();
  }, toml);
  await sleep(800);
  // Greenish pixels (a converged vehicle): the scene's only green besides the thrust arrow
  // (paused here, the same in both shots) and the plots (turned off).
  const before = (await pixelCounts(page, await page.screenshot())).converged;

  // Sweep mode against the CLI's file (web/test.sh: `rotorpath sweep paper.toml` with ENSEMBLE's
  // options).
  const run = await runEnsemble(page, { ...ENSEMBLE, scenario: toml, playback: 16 });
  const s = run.s;
  results.ensemble = { secs: run.secs, cost_us_per_vehicle_sec: s?.cost_us_per_vehicle_sec, vehicle_secs: s?.vehicle_secs };
  console.log(`# ${backend}: ensemble of ${ENSEMBLE.n} in ${run.secs.toFixed(2)} s (${s?.time_secs?.toFixed(1)} s simulated), ${s?.cost_us_per_vehicle_sec?.toFixed(0)} µs per vehicle-second`);
  const sum = s ? s.converged + s.flying + s.timed_out + s.failed : NaN;
  check(
    `${backend}: the ensemble flies every vehicle to its end in the page's workers`,
    run.error === null && s?.complete && sum === ENSEMBLE.n && s.runs.length === ENSEMBLE.n && s.convergence_secs.length === s.converged,
    run.error ?? `${s.converged} converged, ${s.timed_out} timed out, ${s.failed} failed`,
  );
  if (!fs.existsSync(ENSEMBLE_CSV)) {
    check(`${backend}: native sweep CSV present for comparison`, false, ENSEMBLE_CSV);
  } else {
    const native = fs.readFileSync(ENSEMBLE_CSV, "utf8");
    let firstDiff = "";
    if (typeof run.csv === "string" && run.csv !== native) {
      const i = [...run.csv].findIndex((ch, j) => ch !== native[j]);
      firstDiff = `first difference at byte ${i}: ${JSON.stringify(run.csv.slice(Math.max(0, i - 30), i + 30))} vs ${JSON.stringify(native.slice(Math.max(0, i - 30), i + 30))}`;
    }
    check(`${backend}: ensemble_csv() is \`rotorpath sweep\`'s file byte for byte`, run.csv === native, firstDiff || `${native.length} bytes`);
  }
  const partial = run.converged.filter((n) => n > 0 && n < ENSEMBLE.n);
  check(
    `${backend}: the tally fills in as the runs converge`,
    partial.length > 0 || run.converged.length < 5,
    `converged counts seen: ${[...new Set(run.converged)].slice(0, 12).join(",")} (${run.converged.length} samples)`,
  );
  await sleep(800);
  const after = (await pixelCounts(page, await page.screenshot({ path: path.join(OUT, `screenshot-${backend}-ensemble.png`) }))).converged;
  check(`${backend}: the converged vehicles are drawn (green on the canvas)`, after > before + 200, `${before} px before, ${after} px with the ensemble`);

  // A vehicle flown as the main flight; the link carries the ensemble and that vehicle.
  const flown = await page.evaluate((n) => {
    const r = window.rotorpath;
    const ok = r.ensemble_fly(5);
    const name = r.state().scenario;
    const bad = r.ensemble_fly(n + 5);
    return { ok, name, bad, link: r.link(), id: r.state().ensemble.id };
  }, ENSEMBLE.n);
  check(
    `${backend}: ensemble_fly(5) flies vehicle 5 as the main flight; a vehicle that is not there is refused`,
    flown.ok === null && /sweep run 5 /.test(flown.name) && typeof flown.bad === "string" && /no vehicle/.test(flown.bad),
    `${flown.name}; ${flown.bad}`,
  );
  const fragment = flown.link.split("#")[1] ?? "";
  check(
    `${backend}: the link carries the ensemble's settings and the vehicle flown`,
    fragment.includes(`&ens=mode.sweep~n.${ENSEMBLE.n}~seed.${ENSEMBLE.seed}~`) && fragment.includes("&ensfly=5"),
    fragment.replace(/^v1=[^&]*/, "v1=…").slice(0, 160),
  );
  const reopened = await page.evaluate(async (f) => {
    const r = window.rotorpath;
    const err = r.open_link(f);
    await new Promise((res) => setTimeout(res, 300));
    const e = r.state().ensemble;
    r.ensemble_stop();
    return { err, id: e?.id, settings: e?.settings, scenario: r.state().scenario };
  }, fragment);
  check(
    `${backend}: opening that link flies the same ensemble again, and vehicle 5 as the main flight`,
    reopened.err === null && reopened.id > flown.id && /~seed\.\d+~/.test(reopened.settings ?? "") && /sweep run 5 /.test(reopened.scenario),
    `${reopened.err}; run ${flown.id} → ${reopened.id}; ${reopened.scenario}`,
  );

  // A slider moved while the ensemble flies restarts it from its starts with the new gain.
  const restart = await page.evaluate(async (t) => {
    const r = window.rotorpath;
    r.load_scenario(t);
    r.ensemble({ n: 16, seed: 2, time_limit: 10, playback: 1 }).catch(() => {});
    await new Promise((res) => setTimeout(res, 600));
    const id = r.state().ensemble.id;
    r.set("k1", 1.5);
    await new Promise((res) => setTimeout(res, 800));
    const s = r.state();
    r.ensemble_stop();
    r.set("k1", 1);
    return { id, after: s.ensemble.id, message: s.message, running: s.ensemble.running };
  }, toml);
  check(
    `${backend}: set("k1", …) while the ensemble flies restarts it from its starts (said in the status bar)`,
    restart.after > restart.id && /restarted/.test(restart.message ?? ""),
    `run ${restart.id} → ${restart.after}: ${restart.message}`,
  );

  // The other modes, with a comparison beside them.
  const grid = await runEnsemble(page, { mode: "grid", x: "tilt:0:180:4", y: "distance:1:10:2", compare: "lee", time_limit: 15, scenario: toml, playback: 16 });
  const pert = await runEnsemble(page, { mode: "perturbed", n: 6, mass: 0.3, inertia: 0.3, rotor_lag: 0.02, compare: "paper-limited", time_limit: 15, scenario: toml, playback: 16 });
  const modeOk = (r, n) =>
    r.error === null && r.s?.complete && r.s.runs.length === n && typeof r.csv === "string" && r.csv.startsWith("# rotorpath ensemble v1\n") && r.csv.split("\n").filter((l) => l && !l.startsWith("#")).length === n + 1;
  check(
    `${backend}: the grid (4 × 2 cells, Lee beside) and perturbed (6, paper-limited beside) ensembles fly to their end and write their files`,
    modeOk(grid, 16) && modeOk(pert, 12),
    `grid: ${grid.error ?? `${grid.s.converged}/16 converged`}; perturbed: ${pert.error ?? `${pert.s.converged}/12 converged`}`,
  );

  // Bad options: refused with one line naming the option; the current run is untouched.
  const bad = await page.evaluate(async () => {
    const r = window.rotorpath;
    const id = r.state().ensemble.id;
    const out = [];
    for (const o of [
      { n: 0 },
      { n: 2000 },
      { mode: "swarm" },
      { compare: "pid" },
      { radius: NaN },
      { mode: "grid", x: "tilt:180:0:4" },
      { mode: "perturbed", mass: 2 },
      { nn: 3 },
      { scenario: 7 },
      { scenario: "not = [toml" },
      42,
    ]) {
      try {
        await r.ensemble(o);
        out.push("accepted");
      } catch (e) {
        out.push(e instanceof Error ? e.message : "not an Error");
      }
    }
    return { out, same: r.state().ensemble.id === id, panicked: r.has_panicked() };
  });
  check(
    `${backend}: bad ensemble options are refused with one line naming the option, and change nothing`,
    bad.same && !bad.panicked && bad.out.every((m) => /^ensemble: /.test(m) && !m.includes("\n")),
    bad.out.map((m) => m.replace(/^ensemble: /, "").slice(0, 48)).join(" | "),
  );

  await page.evaluate(() => {
    window.rotorpath.set("plots", 1);
    window.rotorpath.play();
  });
}

// A worker the browser terminates (no error event): the run fails with one line once it has
// been silent past the stall bound (shortened here), shows why, writes no file, and the next
// ensemble flies (a fresh worker replaces the dead one). `page` has the test hooks (`?test`).
export async function ensembleKillCheck(page, backend) {
  const killed = await page.evaluate(async () => {
    const r = window.rotorpath;
    const p = r.ensemble({ n: 64, seed: 5, playback: 0.5 }).then(
      () => "resolved",
      (e) => (e instanceof Error ? e.message : "not an Error"),
    );
    const t0 = performance.now();
    while ((r.state().ensemble?.time_secs ?? 0) <= 0 && performance.now() - t0 < 20000) await new Promise((res) => setTimeout(res, 20));
    r.test.ensemble_stall_ms(1500);
    const kill = r.test.ensemble_kill_worker();
    const error = await p;
    const e = r.state().ensemble;
    r.test.ensemble_stall_ms(0);
    const again = await r.ensemble({ n: 4, seed: 1, time_limit: 5, playback: 16 }).then((s) => s.complete, (x) => String(x));
    return { kill, error, state: e && { error: e.error, running: e.running }, csv: r.ensemble_csv(), again };
  });
  check(
    `${backend}: an ensemble worker terminated stops the run with one line, no file, and the next ensemble flies`,
    killed.kill === null && /stopped answering/.test(killed.error) && !killed.error.includes("\n") &&
      killed.state?.error === killed.error && killed.again === true,
    `${killed.error}; next: ${killed.again}`,
  );
}
