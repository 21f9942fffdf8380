// The e2e test's browsers: Chromium headless (CDP), Firefox ESR headed under Xvfb (WebDriver
// BiDi, with the two gaps bridged), and touch input on each.
import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { chromium, firefox } from "playwright-core";
import { BACKEND_KINDS, BASE_ARGS, CHROMIUM, FIREFOX, isFirefox, sleep } from "./common.mjs";

// ---- Browsers: Chromium headless, Firefox under Xvfb over WebDriver BiDi ----

// playwright-core runs its server in this process; `toImpl` (what playwright's own tests use)
// reaches the server-side object behind a client object, here the BiDi session to Firefox.
function serverSide(obj) {
  const impl = obj?._connection?.toImpl?.(obj);
  if (!impl) throw new Error("playwright-core's in-process server is out of reach (its internals changed: see runBackend's Firefox shim)");
  return impl;
}

// Two gaps between playwright-core 1.65.2's WebDriver BiDi client and Firefox ESR 153, bridged
// on the client's BiDi session class (every session, the browser's and each page's):
// 1. playwright sends `emulation.setMediaFeaturesOverride` (prefers-color-scheme) when it
//    creates a browser context; Firefox ESR 153 has no such command, so every newContext fails
//    with "unknown command". The page does not read prefers-color-scheme: that one command,
//    only when Firefox refuses it as unknown, is answered as if applied.
// 2. playwright reports a download only when browsingContext.downloadWillBegin/downloadEnd
//    carry a `download` id (newer BiDi) or a navigation; Firefox ESR 153 sends neither (a blob:
//    link's click has `navigation: null`), so page.waitForEvent("download") never fires though
//    Firefox saved the file. The blob: URL is unique per download and is in both events: it
//    serves as the id.
function bridgeFirefoxEsr(browser) {
  const session = serverSide(browser)._browserSession;
  const proto = session && Object.getPrototypeOf(session);
  if (typeof proto?.send !== "function" || typeof proto?.dispatchMessage !== "function") {
    throw new Error("playwright-core's BiDi session has no send()/dispatchMessage(): the Firefox bridge needs updating");
  }
  if (proto.rotorpathBridged) return;
  const send = proto.send;
  proto.send = async function (method, params) {
    try {
      return await send.call(this, method, params);
    } catch (e) {
      if (method === "emulation.setMediaFeaturesOverride" && /unknown command/.test(String(e))) return {};
      throw e;
    }
  };
  const dispatchMessage = proto.dispatchMessage;
  proto.dispatchMessage = function (message) {
    const m = message?.method;
    if ((m === "browsingContext.downloadWillBegin" || m === "browsingContext.downloadEnd") && message.params && message.params.download === undefined && !message.params.navigation) {
      message = { ...message, params: { ...message.params, download: message.params.url } };
    }
    return dispatchMessage.call(this, message);
  };
  proto.rotorpathBridged = true;
}

// An X display for headed Firefox: Xvfb picks a free display number (-displayfd), so that
// several runs may share the machine. Resolves to {display, stop}; stop() resolves once it exited.
export async function startXvfb() {
  const xvfb = spawn("Xvfb", ["-displayfd", "3", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"], {
    stdio: ["ignore", "ignore", "pipe", "pipe"],
  });
  let stderr = "";
  xvfb.stderr.on("data", (d) => (stderr += d));
  const display = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`Xvfb gave no display within 10 s: ${stderr.trim().split("\n").pop()}`)), 10000);
    xvfb.stdio[3].on("data", (d) => {
      clearTimeout(timer);
      resolve(":" + String(d).trim());
    });
    xvfb.on("error", (e) => reject(new Error(`cannot start Xvfb (web/setup.sh --test installs it): ${e.message}`)));
    xvfb.on("exit", (code) => reject(new Error(`Xvfb exited with ${code}: ${stderr.trim().split("\n").pop()}`)));
  });
  // Waits for the exit, so that this process reaps Xvfb (a container's PID 1 may not).
  const stop = () =>
    new Promise((resolve) => {
      if (xvfb.exitCode !== null || xvfb.signalCode !== null) return resolve();
      xvfb.once("exit", () => resolve());
      xvfb.kill();
      setTimeout(resolve, 3000);
    });
  return { display, stop };
}

// Launch the backend's browser: {context, close}.
export async function launch(backend, display) {
  const kind = BACKEND_KINDS[backend];
  const exe = kind.browser === "firefox" ? FIREFOX : CHROMIUM;
  if (!fs.existsSync(exe)) {
    throw new Error(`${backend}: no ${kind.browser} at ${exe} (web/setup.sh --test installs Debian's; ${kind.browser === "firefox" ? "FIREFOX" : "CHROMIUM"}= names another)`);
  }
  if (kind.browser === "firefox") {
    const browser = await firefox.launch({
      channel: "moz-firefox", // stock Firefox over WebDriver BiDi (not playwright's patched build)
      executablePath: FIREFOX,
      headless: false,
      env: { ...process.env, DISPLAY: display },
    });
    bridgeFirefoxEsr(browser);
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    return { context, close: () => browser.close() };
  }
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "rotorpath-e2e-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: [...BASE_ARGS, ...kind.args],
    viewport: { width: 1280, height: 800 },
  });
  return {
    context,
    close: async () => {
      await context.close();
      fs.rmSync(userDataDir, { recursive: true, force: true });
    },
  };
}

// Touch gestures on `page`: an async function of frames, frames[k] the fingers' [x, y] at step
// k: the fingers go down at frames[0], move through the rest ~60 ms apart, and lift. Chromium:
// CDP's touch emulation; Firefox: WebDriver BiDi's touch pointers (input.performActions).
export async function touchGestures(context, page, backend) {
  if (!isFirefox(backend)) {
    const cdp = await context.newCDPSession(page);
    await cdp.send("Emulation.setTouchEmulationEnabled", { enabled: true, maxTouchPoints: 5 });
    const touch = async (type, points) => {
      await cdp.send("Input.dispatchTouchEvent", { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
      await sleep(60);
    };
    return async (frames) => {
      await touch("touchStart", frames[0]);
      for (const f of frames.slice(1)) await touch("touchMove", f);
      await touch("touchEnd", []);
    };
  }
  const session = serverSide(page).delegate?._session;
  if (typeof session?.send !== "function") throw new Error("playwright-core's BiDi page session is out of reach: the touch driver needs updating");
  return async (frames) => {
    const actions = frames[0].map((_, i) => ({
      type: "pointer",
      id: `finger${i}`,
      parameters: { pointerType: "touch" },
      actions: [
        { type: "pointerMove", x: Math.round(frames[0][i][0]), y: Math.round(frames[0][i][1]), duration: 0 },
        { type: "pointerDown", button: 0 },
        ...frames.slice(1).map((f) => ({ type: "pointerMove", x: Math.round(f[i][0]), y: Math.round(f[i][1]), duration: 60 })),
        { type: "pointerUp", button: 0 },
      ],
    }));
    await session.send("input.performActions", { context: session.sessionId, actions });
    await session.send("input.releaseActions", { context: session.sessionId });
  };
}
