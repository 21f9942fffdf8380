// The e2e test's drawing checks: the scene's GPU buffers, the vehicle, its thrust arrow, the
// keyboard, the phone layout.
import path from "node:path";
import { touchGestures } from "./browsers.mjs";
import { ORIGIN, OUT, check, pixelCounts, sleep } from "./common.mjs";

// ---- Drawing, the vehicle, any screen (issue 11, items 6–8) ----
// The path's segments are uploaded once and stay on the GPU while the flight goes on; the
// trail ring holds every telemetry sample; the vehicle is large enough to read at 1280×800 and
// its thrust arrow shows the sign (red while T < 0 at the paper's start, green once it lifts);
// space, r and s drive the flight from the keyboard; at 390×844 the page shows the scene, a
// finger drag turns the camera and a pinch zooms.
export async function drawingChecks(page, context, backend, results) {
  // The GPU's copies follow the flight: a few frames of flying, then compare.
  await page.evaluate(() => { window.rotorpath.reset(); window.rotorpath.play(); });
  await sleep(600);
  const v0 = await page.evaluate(() => window.rotorpath.view());
  await sleep(1500);
  await page.evaluate(() => window.rotorpath.pause());
  await sleep(400);
  const v1 = await page.evaluate(() => window.rotorpath.view());
  results.gpu_held = { before: v0, after: v1 };
  check(
    `${backend}: the path's segments stay on the GPU while the flight goes on`,
    v1.path_version === v1.path_segments_version && v1.path_version === v0.path_version && v1.path_version >= 1,
    `GPU holds path v${v1.path_version} (app v${v1.path_segments_version}; v${v0.path_version} 1.5 s before)`,
  );
  check(
    `${backend}: the trail ring on the GPU holds every sample`,
    v1.trail_pushed === v1.telemetry_pushed && v1.telemetry_pushed > v0.telemetry_pushed,
    `${v1.trail_pushed} of ${v1.telemetry_pushed} samples (${v0.telemetry_pushed} before)`,
  );

  // The vehicle at the start (T(0) < 0): plots off so that no plot line shares a colour.
  await page.evaluate(() => { const r = window.rotorpath; r.reset(); r.set("plots", 0); });
  await sleep(700);
  const t0 = await page.evaluate(() => window.rotorpath.state());
  const startPx = await pixelCounts(page, await page.screenshot({ path: path.join(OUT, `screenshot-${backend}-start.png`) }));
  await page.evaluate(() => window.rotorpath.step(3000));
  await sleep(700);
  const t3 = await page.evaluate(() => window.rotorpath.state());
  const laterPx = await pixelCounts(page, await page.screenshot());
  await page.evaluate(() => window.rotorpath.set("plots", 1));
  results.vehicle_pixels = { start: startPx, at_3s: laterPx };
  check(
    `${backend}: the vehicle is readable at 1280×800`,
    startPx.rotor > 250,
    `${startPx.rotor} front-rotor px (main view and close-up)`,
  );
  check(
    `${backend}: the thrust arrow is red while T < 0`,
    t0.T < 0 && startPx.thrustNeg > 30 && startPx.thrustPos < 10,
    `T = ${t0.T.toFixed(1)} N: ${startPx.thrustNeg} red px, ${startPx.thrustPos} green px`,
  );
  check(
    `${backend}: the thrust arrow is green once T > 0`,
    t3.T > 0 && laterPx.thrustPos > 30 && laterPx.thrustNeg < 10,
    `T = ${t3.T.toFixed(1)} N at t = ${t3.t.toFixed(2)} s: ${laterPx.thrustPos} green px, ${laterPx.thrustNeg} red px`,
  );

  // Keyboard: with the scene clicked (no widget focused), space plays/pauses, r resets, s steps
  // one dt (dopri5 may take it in a few steps of its own; state().t stays on the output grid).
  await page.mouse.click(700, 200);
  await sleep(300);
  const keys = [];
  // Frames come a second apart on a loaded machine: wait for two to pass after each key.
  const framesPass = async (n) => {
    const f0 = await page.evaluate(() => window.rotorpath.state().frames);
    await page.waitForFunction((f) => window.rotorpath.state().frames >= f, f0 + n, { timeout: 15000 });
  };
  const readKey = async (key) => {
    await page.keyboard.press(key);
    await framesPass(2);
    const s = await page.evaluate(() => window.rotorpath.state());
    keys.push({ key, running: s.running, t: s.t, steps: s.steps });
    return s;
  };
  const before = await page.evaluate(() => window.rotorpath.state());
  const afterSpace = await readKey("Space");
  const afterSpace2 = await readKey("Space");
  const afterR = await readKey("r");
  const afterS = await readKey("s");
  results.keyboard = keys;
  check(
    `${backend}: keyboard: space plays and pauses, r resets, s steps`,
    !before.running && afterSpace.running && !afterSpace2.running && afterR.t === 0 && afterR.steps === 0 && afterS.steps >= 1 && afterS.steps <= 3 && !afterS.running,
    keys.map((k) => `${k.key}: ${k.running ? "running" : "paused"} t=${k.t} steps=${k.steps}`).join(", "),
  );

  // A phone: 390×844 with touch, in a page of its own.
  const phone = await context.newPage();
  try {
    await phone.setViewportSize({ width: 390, height: 844 });
    await phone.goto(ORIGIN + "/", { waitUntil: "load" });
    await phone.waitForFunction(() => window.rotorpath && window.rotorpathFirstFrameMs !== undefined, null, { timeout: 60000 });
    await phone.evaluate(() => window.rotorpath.pause());
    await sleep(800);
    const shot = await phone.screenshot({ path: path.join(OUT, `screenshot-${backend}-phone.png`) });
    const px = await pixelCounts(phone, shot);
    results.phone_pixels = px;
    check(`${backend}: at 390×844 the scene shows the vehicle and the path`, px.rotor > 40 && px.path > 100, `${px.rotor} front-rotor px, ${px.path} path px`);
    const gesture = await touchGestures(context, phone, backend);
    const cam0 = await phone.evaluate(() => window.rotorpath.view());
    await gesture(Array.from({ length: 7 }, (_, k) => [[150 + 20 * k, 400]]));
    await sleep(300);
    const cam1 = await phone.evaluate(() => window.rotorpath.view());
    await gesture(Array.from({ length: 7 }, (_, k) => [[195, 380 - 15 * k], [195, 420 + 15 * k]]));
    await sleep(300);
    const cam2 = await phone.evaluate(() => window.rotorpath.view());
    results.touch = { cam0, cam1, cam2 };
    check(`${backend}: a finger drag turns the camera`, Math.abs(cam1.yaw - cam0.yaw) > 0.2, `yaw ${cam0.yaw.toFixed(3)} → ${cam1.yaw.toFixed(3)}`);
    check(`${backend}: a pinch apart zooms in`, cam2.distance < cam1.distance * 0.8, `distance ${cam1.distance.toFixed(1)} → ${cam2.distance.toFixed(1)} m`);
    check(`${backend}: the phone page did not panic`, !(await phone.evaluate(() => window.rotorpath.has_panicked())));
  } finally {
    await phone.close();
  }
}
