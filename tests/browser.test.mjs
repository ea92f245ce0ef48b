// End-to-end tests of the built site in headless Chromium, for one graphics
// backend (MAT4LAB_GPU = "webgpu" with Chromium's SwiftShader WebGPU flags,
// "webgl2" without them). `cargo xtask test` runs this file once per backend
// against dist/ served on a free port (MAT4LAB_URL).

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, rodrigues, waitForFirstFrames, watch, waitForWidget, pressKey, decodePng, pixelStats, BASE, GPU } from "./lib.mjs";

const TIMEOUT = { timeout: 120_000 };
// A drawn widget has text, matrices and a shaded 3D model: a luma deviation of
// tens and thousands of colours. A blank or one-colour canvas has ~0 and a few.
// The thresholds sit far below what a real frame gives (std ~40, >1000 colours)
// and far above a blank one, so font or shading changes do not flip them.
const MIN_STD = 8;
const MIN_COLOURS = 64;

const timings = { backend: GPU };
const browser = browserForTests(GPU, { output: () => [`timings-${GPU}.json`, timings] });

/** Mounts a fresh widget in a new element of `page` and waits for its first frame. */
async function mountFresh(page, id, options) {
  const messages = await page.evaluate(
    async ([id, options]) => {
      const { mount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      el.id = id;
      document.querySelector("main").append(el);
      const w = await mount(el, options);
      return w.messages;
    },
    [id, options],
  );
  await waitForWidget(page, `#${id}`);
  return messages;
}

async function drawnStats(locator) {
  const img = decodePng(await locator.screenshot());
  return {
    whole: pixelStats(img),
    // The 3D view is the right part of the widget; it must be drawn too, not just the text.
    view: pixelStats(img, { x0: 0.7, y0: 0.15, x1: 1, y1: 0.95 }),
  };
}

function assertDrawn(stats, what) {
  for (const [part, s] of Object.entries(stats)) {
    assert.ok(
      s.std > MIN_STD && s.colours > MIN_COLOURS,
      `${what} (${part}) looks blank: luma std ${s.std.toFixed(1)}, ${s.colours} colours`,
    );
  }
}

function assertMatrixClose(actual, expected, tol, what) {
  assert.equal(actual.length, 4, `${what}: 4 rows`);
  for (let i = 0; i < 4; i++) {
    for (let j = 0; j < 4; j++) {
      assert.ok(
        Math.abs(actual[i][j] - expected[i][j]) <= tol,
        `${what}: M_${i}${j} = ${actual[i][j]}, expected ${expected[i][j]} (± ${tol})`,
      );
    }
  }
}

describe(`Mat4 Lab in Chromium (${GPU})`, () => {
  it("the demo page draws every widget and the iframe, with the expected backend and no console errors", TIMEOUT, async () => {
    const { page, log } = await browser.open("index.html");
    await waitForWidget(page, "#widget-z");
    // The iframe, far below, starts only when it comes near the viewport.
    const embedFrame = page.frame({ url: /embed\.html/ });
    assert.equal(await embedFrame.evaluate(() => performance.getEntriesByName("mat4lab start").length), 0, "the iframe below the fold has not started");
    for (const id of ["widget-tilted", "widget-api"]) await waitForWidget(page, `#${id}`);
    await page.evaluate(() => document.getElementById("embed").scrollIntoView({ block: "center" }));
    const frame = page.frameLocator("#embed");
    await frame.locator("#mat4lab canvas").waitFor({ timeout: 60_000 });
    await waitForFirstFrames(embedFrame);
    await page.waitForTimeout(300);

    const info = await page.evaluate(() =>
      ["widget-z", "widget-tilted", "widget-api"].map((id) => {
        const w = document.getElementById(id).mat4lab;
        return { id, backend: w?.backend, firstFrameMs: w?.firstFrameMs };
      }),
    );
    for (const w of info) assert.equal(w.backend, GPU, `#${w.id} renders with ${w.backend}, expected ${GPU}`);
    const embedBackend = await embedFrame.evaluate(() => document.getElementById("mat4lab").mat4lab.backend);
    assert.equal(embedBackend, GPU, "the iframe's backend");

    for (const id of ["widget-z", "widget-tilted", "widget-api"]) {
      assertDrawn(await drawnStats(page.locator(`#${id} canvas`)), `#${id}`);
    }
    assertDrawn(await drawnStats(page.locator("#embed")), "the embed.html iframe");

    // Start turns (web/src/turns.ts, startTurn()): on both backends the page's
    // first widget starts alone, the iframe's included, and the others after its
    // first frame. Each start is a User Timing mark; times are made absolute with
    // each document's timeOrigin.
    const marks = (f) =>
      f.evaluate(() => ({
        origin: performance.timeOrigin,
        starts: performance.getEntriesByName("mat4lab start").map((m) => m.startTime),
        firstFrames: [...document.querySelectorAll(".mat4lab-host")].map((el) => el.mat4lab?.firstFrameMs),
      }));
    const outer = await marks(page);
    const inner = await marks(embedFrame);
    const starts = [...outer.starts.map((t) => outer.origin + t), ...inner.starts.map((t) => inner.origin + t)];
    assert.equal(starts.length, 4, `one "mat4lab start" mark per widget (3 inline, 1 in the iframe): ${starts.length}`);
    const firstFrames = [...outer.firstFrames.map((t) => outer.origin + t), ...inner.firstFrames.map((t) => inner.origin + t)];
    assert.equal(firstFrames.length, 4, "a first frame for each widget");
    const firstDrawn = Math.min(...firstFrames);
    const startedBeforeIt = starts.filter((t) => t < firstDrawn).length;
    assert.equal(startedBeforeIt, 1, `widgets whose start began before the page's first frame: ${startedBeforeIt}, expected only the first one`);

    timings.demo_page_first_frame_ms = Math.round(info[0].firstFrameMs);
    timings.demo_page_last_first_frame_ms = Math.round(Math.max(...info.map((w) => w.firstFrameMs)));
    assert.deepEqual(log.foreign, [], "requests that left the origin");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("embed.html on its own fills the page from its query string", TIMEOUT, async () => {
    const { page, log } = await browser.open("embed.html?lesson=axis-angle&axis=0,0,1&angle=30deg");
    await waitForWidget(page, "#mat4lab");
    const r = await page.evaluate(() => {
      const w = document.getElementById("mat4lab").mat4lab;
      return { m: w.matrix(), messages: w.messages, firstFrameMs: w.firstFrameMs, backend: w.backend };
    });
    assert.equal(r.backend, GPU);
    assert.deepEqual(r.messages, []);
    assertMatrixClose(r.m, rodrigues([0, 0, 1], Math.PI / 6), 1e-12, "embed 0,0,1 30deg");
    const size = await page.locator("#mat4lab canvas").boundingBox();
    assert.ok(size.width >= 1100 && size.height >= 800, `the canvas fills the page: ${size.width}×${size.height}`);
    assertDrawn(await drawnStats(page.locator("#mat4lab canvas")), "embed.html");
    timings.embed_first_frame_ms = Math.round(r.firstFrameMs);
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("mount() + matrix() give Rodrigues' matrix, by rows, for axis (0,0,1) and 30deg", TIMEOUT, async () => {
    const { page, log } = await browser.open("index.html");
    await mountFresh(page, "t-rodrigues", { lesson: "axis-angle", axis: [0, 0, 1], angle: "30deg" });
    const [fresh, auto, tilted] = await page.evaluate(() =>
      ["t-rodrigues", "widget-z", "widget-tilted"].map((id) => document.getElementById(id).mat4lab?.matrix()),
    );
    const c = Math.cos(Math.PI / 6), s = Math.sin(Math.PI / 6);
    const expected = [
      [c, -s, 0, 0],
      [s, c, 0, 0],
      [0, 0, 1, 0],
      [0, 0, 0, 1],
    ];
    // Tolerance: a few ulps of the f64 products in Rodrigues' sum.
    assertMatrixClose(fresh, expected, 1e-12, "mount({ axis: [0,0,1], angle: '30deg' })");
    // Row order: M_01 = -sin α (a counter-clockwise turn about z), not +sin α.
    assert.ok(fresh[0][1] < 0 && fresh[1][0] > 0, "matrix() is by rows");
    // data-axis="0 0 1" data-angle="30deg" is the same widget through data-*.
    assertMatrixClose(auto, expected, 1e-12, "auto-mounted #widget-z");
    assertMatrixClose(tilted, rodrigues([1, 1, 1], (2 * Math.PI) / 3), 1e-12, "#widget-tilted (1,1,1), 120deg");
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  it("set() with a bad angle throws an Error naming 'angle' and changes nothing", TIMEOUT, async () => {
    const { page, log } = await browser.open("index.html");
    await mountFresh(page, "t-set", { lesson: "axis-angle", axis: [0, 0, 1], angle: "30deg" });
    const r = await page.evaluate(() => {
      const w = document.getElementById("t-set").mat4lab;
      const out = { before: JSON.stringify(w.state()), matrixBefore: JSON.stringify(w.matrix()) };
      const attempt = (opts) => {
        try {
          w.set(opts);
          return null;
        } catch (e) {
          return { isError: e instanceof Error, message: e.message };
        }
      };
      out.badAngle = attempt({ angle: "45 furlongs" });
      out.afterBadAngle = JSON.stringify(w.state());
      // Atomic: a good angle with a bad axis changes neither.
      out.badAxis = attempt({ angle: "45deg", axis: [0, 0, 0] });
      out.afterBadAxis = JSON.stringify(w.state());
      out.matrixAfter = JSON.stringify(w.matrix());
      out.unknown = attempt({ angel: "45deg" });
      out.good = attempt({ angle: "45deg" });
      out.angleAfterGood = w.state().angle;
      return out;
    });
    assert.ok(r.badAngle?.isError, "set({ angle: '45 furlongs' }) throws an Error");
    assert.match(r.badAngle.message, /'angle'/, "the message names the key");
    assert.ok(r.badAngle.message.length > 20, `the message says what was expected: ${r.badAngle.message}`);
    assert.equal(r.afterBadAngle, r.before, "state() unchanged after the bad angle");
    assert.match(r.badAxis?.message ?? "", /'axis'/);
    assert.equal(r.afterBadAxis, r.before, "state() unchanged after a partly bad set()");
    assert.equal(r.matrixAfter, r.matrixBefore, "matrix() unchanged");
    assert.match(r.unknown?.message ?? "", /angel/, "an unknown key is named");
    assert.equal(r.good, null, "a good set() does not throw");
    assert.ok(Math.abs(r.angleAfterGood - Math.PI / 4) < 1e-15, "a good set() applies");
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  it("on('change') fires for the student's edits (not for set()), and its unsubscribe works", TIMEOUT, async () => {
    // One still widget on its own page: frames come quickly even on a software rasterizer.
    const { page, log } = await browser.open("embed.html?lesson=axis-angle&animate=false");
    const prepare = async () => {
      await waitForWidget(page, "#mat4lab");
      await page.evaluate(() => {
        const w = document.getElementById("mat4lab").mat4lab;
        window.__changes = [];
        window.__off = w.on("change", (s) => window.__changes.push(s));
        w.set({ angle: "10deg" });
      });
      await page.waitForTimeout(300);
      assert.equal(await page.evaluate(() => window.__changes.length), 0, "set() does not fire change");
      await page.evaluate(() => document.querySelector("#mat4lab canvas").focus());
    };
    // A student's edit, by keyboard as a student without a mouse would: the k-th
    // control after k Tabs, then Enter, until one changes an option (Play/Pause
    // is second today, after the lesson picker). Each try starts on a fresh page.
    await prepare();
    for (const k of [2, 1, 3, 4, 5, 6]) {
      for (let t = 0; t < k; t++) await pressKey(page, "Tab");
      await pressKey(page, "Enter");
      await page.waitForTimeout(500);
      if ((await page.evaluate(() => window.__changes.length)) > 0) break;
      await page.reload();
      await prepare();
    }
    const [first, now] = await page.evaluate(() => [window.__changes[0], document.getElementById("mat4lab").mat4lab.state()]);
    assert.ok(first, "a keyboard edit in the widget fired change");
    assert.deepEqual(first, now, "the change carries the new state");
    assert.ok(Math.abs(first.angle - (10 * Math.PI) / 180) < 1e-15, "including what set() had set");
    await page.evaluate(() => window.__off());
    await page.keyboard.press("Enter");
    await page.waitForTimeout(500);
    assert.equal(await page.evaluate(() => window.__changes.length), 1, "no calls after unsubscribing");
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  it("a bad mount() option keeps its default, shows a message naming it, and warns in the console", TIMEOUT, async () => {
    const { page, log } = await browser.open("index.html");
    const messages = await mountFresh(page, "t-bad", { lesson: "axis-angle", angle: "45 furlongs", axis: "0 0 1" });
    assert.equal(messages.length, 1, `one message: ${messages}`);
    assert.match(messages[0], /'angle'/);
    await mountFresh(page, "t-good", { lesson: "axis-angle", axis: "0 0 1" });
    const r = await page.evaluate(() => {
      const el = document.getElementById("t-bad");
      return {
        state: el.mat4lab.state(),
        clean: document.getElementById("t-good").mat4lab.state(),
        status: el.querySelector(".mat4lab-messages")?.textContent ?? "",
      };
    });
    // The default as the widget holds it (30°; the UI stores 30·π/180, one ulp from π/6).
    assert.deepEqual(r.state, r.clean, "the bad angle is replaced by the default, the rest applies");
    assert.ok(Math.abs(r.state.angle - Math.PI / 6) < 1e-15, "the default angle is 30°");
    assert.match(r.status, /'angle'/, "the element carries the message");
    assert.ok(log.warnings.some((w) => /'angle'/.test(w)), `a console warning names 'angle': ${log.warnings}`);
    assert.deepEqual(log.errors, [], "a bad option is not a console error");
    await page.close();
  });

  it("state() reproduces the view bit for bit, and destroy() frees the canvas", TIMEOUT, async () => {
    const { page, log } = await browser.open("index.html");
    await mountFresh(page, "t-state", { lesson: "axis-angle" });
    await page.evaluate(() => document.getElementById("t-state").mat4lab.set({ angle: 0.1 + 0.2, axis: [1 / 3, 2 / 7, 1e-5] }));
    const state = await page.evaluate(() => document.getElementById("t-state").mat4lab.state());
    await mountFresh(page, "t-twin", state);
    const r = await page.evaluate(() => {
      const a = document.getElementById("t-state").mat4lab;
      const b = document.getElementById("t-twin").mat4lab;
      const out = {
        sameState: JSON.stringify(a.state()) === JSON.stringify(b.state()),
        sameMatrix: JSON.stringify(a.matrix()) === JSON.stringify(b.matrix()),
        angle: b.state().angle,
      };
      a.destroy();
      const el = document.getElementById("t-state");
      out.canvasGone = el.querySelector("canvas") === null;
      out.handleGone = el.mat4lab === undefined;
      try {
        a.matrix();
        out.afterDestroy = "no error";
      } catch (e) {
        out.afterDestroy = e.message;
      }
      a.destroy(); // idempotent
      return out;
    });
    assert.ok(r.sameState, "the twin's state() equals the original's");
    assert.ok(r.sameMatrix, "the twin's matrix() equals the original's, exactly");
    assert.equal(r.angle, 0.1 + 0.2, "0.30000000000000004 survives bit for bit");
    assert.ok(r.canvasGone && r.handleGone, "destroy() removes the canvas and the handle");
    assert.notEqual(r.afterDestroy, "no error", "a destroyed handle refuses calls");
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  it("without WebGPU and WebGL2 the element explains why, and the console says so", TIMEOUT, async () => {
    const page = await browser.context.newPage();
    // Take both APIs away before any script runs.
    await page.addInitScript(() => {
      Object.defineProperty(Navigator.prototype, "gpu", { get: () => undefined });
      const getContext = HTMLCanvasElement.prototype.getContext;
      HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
        return /webgl|webgpu/.test(kind) ? null : getContext.call(this, kind, ...rest);
      };
    });
    const log = watch(page);
    await page.goto(BASE + "index.html");
    await waitForWidget(page, "#widget-z");
    const text = await page.locator("#widget-z .mat4lab-error").textContent();
    assert.match(text, /WebGPU/);
    assert.match(text, /WebGL2/);
    assert.equal(await page.locator("#widget-z canvas").count(), 0, "no blank canvas is left behind");
    assert.ok(log.errors.some((e) => /Mat4 Lab could not start/.test(e)), `console says why: ${log.errors}`);
    await page.close();
  });
});
