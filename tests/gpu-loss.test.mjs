// A lost GPU (issue #8), for one graphics backend (MAT4LAB_GPU): the widget
// starts again in the same element, with its state, without a page reload.
//
// How the loss is forced: WebGPU — an init script wraps
// GPUAdapter.prototype.requestDevice before the loader runs, so the test holds
// every widget's GPUDevice and calls destroy() on one; WebGL2 —
// WEBGL_lose_context.loseContext() on the widget's canvas.
//
// Asserted: the widget draws again (a new first frame after the loss, more UI
// passes, non-blank pixels), matrix() and state() are those it had before (after
// a set() that changed them), it still answers set(), the notice is shown, the
// page was not reloaded (a window variable survives). On WebGL2 the other widget
// of the page (a context of its own) is left alone; on WebGPU the two widgets
// share one device, so both restart, each with its own state. destroy() frees
// the GPU: the WebGL context at once, the shared WebGPU device with the last
// widget on it (not before).
//
// And the browser's WebGL context limit: with 17 widgets on a page, WebGL2
// (16 contexts per page) pauses the one whose context the browser dropped,
// with its state and API, instead of restarting widgets in a loop; a click
// resumes it (and pauses the next oldest). WebGPU has no such limit: all 17 draw.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, mountInSandbox, watch, BASE, GPU, decodePng, pixelStats } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const browser = browserForTests();

/** Init script: keeps every GPUDevice the page creates in window.__devices. */
const CAPTURE_DEVICES = () => {
  window.__devices = [];
  if (typeof GPUAdapter !== "function") return;
  const request = GPUAdapter.prototype.requestDevice;
  GPUAdapter.prototype.requestDevice = async function (...args) {
    const device = await request.apply(this, args);
    window.__devices.push(device);
    return device;
  };
};

describe(`a lost GPU (${GPU})`, () => {
  it("restarts the widget in place with its state, without a reload", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html", { init: CAPTURE_DEVICES });
    await mountInSandbox(page, [
      { id: "lost", height: "380px", options: { lesson: "axis-angle", animate: false, persist: false } },
      { id: "other", height: "380px", options: { lesson: "homogeneous", animate: false, persist: false } },
    ]);
    assert.equal(await page.evaluate(() => document.getElementById("lost").mat4lab.backend), GPU);

    // A state that differs from the one it started with.
    const initial = await page.evaluate(() => document.getElementById("lost").mat4lab.state());
    const before = await page.evaluate(() => {
      const w = document.getElementById("lost").mat4lab;
      w.set({ axis: [1, 2, 2], angle: "50deg" });
      window.__notReloaded = "still the same page";
      const other = document.getElementById("other").mat4lab;
      return { state: w.state(), matrix: w.matrix(), other: other.state(), otherMatrix: other.matrix() };
    });
    assert.notDeepEqual(before.state, initial, "set() changed the state");

    const lostAt = await page.evaluate((gpu) => {
      const el = document.getElementById("lost");
      const t = performance.now();
      window.__framesBefore = el.mat4lab.stats.frames;
      window.__oldCanvas = el.querySelector("canvas.mat4lab-canvas");
      if (gpu === "webgpu") {
        // The widgets of a page share one WebGPU device.
        if (window.__devices.length !== 1) throw new Error(`expected 1 shared GPU device, captured ${window.__devices.length}`);
        window.__devices[0].destroy();
      } else {
        const ext = window.__oldCanvas.getContext("webgl2")?.getExtension("WEBGL_lose_context");
        if (!ext) throw new Error("no WEBGL_lose_context on the widget's canvas");
        ext.loseContext();
      }
      return t;
    }, GPU);

    // It starts again and draws (on WebGPU the other widget too: same device).
    await page.waitForFunction(
      ([t, gpu]) => {
        const w = document.getElementById("lost").mat4lab;
        const other = document.getElementById("other").mat4lab;
        const otherBack = gpu !== "webgpu" || (other.stats.restarts === 1 && !other.stats.restarting && other.firstFrameMs > t);
        return w.stats.restarts === 1 && !w.stats.restarting && w.firstFrameMs > t && w.stats.frames > window.__framesBefore && otherBack;
      },
      [lostAt, GPU],
      { timeout: 60_000 },
    );
    const after = await page.evaluate(() => {
      const el = document.getElementById("lost");
      const w = el.mat4lab;
      const canvases = el.querySelectorAll("canvas.mat4lab-canvas");
      return {
        state: w.state(),
        matrix: w.matrix(),
        notice: el.querySelector(":scope > .mat4lab-notice")?.textContent ?? null,
        canvases: canvases.length,
        newCanvas: canvases[0] !== window.__oldCanvas,
        oldCanvasGone: !window.__oldCanvas.isConnected,
        notReloaded: window.__notReloaded,
        navigations: performance.getEntriesByType("navigation").length,
        other: document.getElementById("other").mat4lab.stats.restarts,
      };
    });
    assert.deepEqual(after.state, before.state, "state() is the one from before the loss");
    assert.deepEqual(after.matrix, before.matrix, "matrix() is the one from before the loss");
    assert.equal(after.notice, "Graphics were reset; your matrix was kept");
    assert.equal(after.canvases, 1, "one canvas in the element");
    assert.ok(after.newCanvas && after.oldCanvasGone, "the lost canvas was replaced");
    assert.equal(after.notReloaded, "still the same page", "no page reload");
    assert.equal(after.navigations, 1);
    if (GPU === "webgpu") assert.equal(after.other, 1, "the other widget, on the same device, restarted too");
    else assert.equal(after.other, 0, "the other widget was not restarted");

    // Pixels: the restarted widget draws its lesson, not a blank canvas.
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 300)))));
    const img = decodePng(await page.locator("#lost canvas.mat4lab-canvas").screenshot());
    const stats = pixelStats(img);
    assert.ok(stats.std > 10 && stats.colours > 50, `the restarted widget draws (luma std ${stats.std.toFixed(1)}, ${stats.colours} colours)`);

    // It still answers set(), and the other widget is as it was.
    const later = await page.evaluate(() => {
      const w = document.getElementById("lost").mat4lab;
      w.set({ angle: "10deg" });
      const other = document.getElementById("other").mat4lab;
      return { angle: w.state().angle, other: other.state(), otherMatrix: other.matrix() };
    });
    assert.ok(Math.abs(later.angle - (10 * Math.PI) / 180) < 1e-15, `set() after the restart: angle ${later.angle}`);
    assert.deepEqual(later.other, before.other, "the other widget's state");
    assert.deepEqual(later.otherMatrix, before.otherMatrix, "the other widget's matrix");
    // destroy() gives the GPU back: the WebGL context at once; the shared WebGPU
    // device (a new one since the loss) when its last widget is destroyed.
    const freed = await page.evaluate(async (gpu) => {
      const el = document.getElementById("other");
      const canvas = el.querySelector("canvas.mat4lab-canvas");
      el.mat4lab.destroy();
      if (gpu !== "webgpu") return { first: canvas.getContext("webgl2")?.isContextLost() ? "destroyed" : "still live" };
      if (window.__devices.length !== 2) return { first: `${window.__devices.length} devices captured, expected 2` };
      const device = window.__devices[1];
      const wait = (ms) => new Promise((r) => setTimeout(() => r({ reason: `still live after ${ms} ms` }), ms));
      const first = (await Promise.race([device.lost, wait(500)])).reason;
      const lost = document.getElementById("lost").mat4lab;
      const framesBefore = lost.stats.frames;
      lost.set({ angle: "20deg" });
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const stillDraws = lost.stats.frames > framesBefore;
      lost.destroy();
      const last = (await Promise.race([device.lost, wait(5000)])).reason;
      return { first, stillDraws, last };
    }, GPU);
    if (GPU === "webgpu") {
      assert.equal(freed.first, "still live after 500 ms", "destroying one widget keeps the device the other draws with");
      assert.ok(freed.stillDraws, "the other widget still draws after the first one was destroyed");
      assert.equal(freed.last, "destroyed", "destroying the last widget destroys the shared device");
      // A widget mounted after that gets a new device, and draws.
      const again = await page.evaluate(async () => {
        const { mount } = await import("./mat4lab.js");
        const el = document.createElement("div");
        el.id = "again";
        el.style.setProperty("height", "380px");
        document.getElementById("sandbox").append(el);
        const w = await mount(el, { lesson: "homogeneous", animate: false, persist: false });
        const t0 = performance.now();
        while (w.firstFrameMs === undefined && performance.now() - t0 < 30_000) await new Promise((r) => setTimeout(r, 50));
        return { devices: window.__devices.length, drew: w.firstFrameMs !== undefined, backend: w.backend };
      });
      assert.deepEqual(again, { devices: 3, drew: true, backend: "webgpu" }, "a new widget after the last was destroyed");
    } else {
      assert.equal(freed.first, "destroyed", "destroy() frees the widget's WebGL context");
    }
    assert.ok(
      log.all.some((l) => /Mat4 Lab: its (WebGPU device|WebGL2 context) was lost/.test(l)),
      `the console says why it restarted:\n${log.all.join("\n")}`,
    );
    if (process.env.MAT4LAB_DEBUG) console.log(log.all.join("\n"));
    assert.deepEqual(log.errors, [], "no console errors");
    await page.close();
  });

  it("more widgets than the browser's WebGL contexts: pauses, no restart loop, a click resumes", TIMEOUT, async () => {
    const N = 17;
    const page = await browser.context.newPage();
    const log = watch(page);
    await page.setViewportSize({ width: 1600, height: 1000 });
    await page.goto(BASE + "sandbox.html");
    await page.evaluate(async (n) => {
      const { mount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      main.style.setProperty("display", "grid");
      main.style.setProperty("grid-template-columns", "repeat(6, 250px)");
      main.style.setProperty("max-width", "none");
      for (let i = 0; i < n; i++) {
        const el = document.createElement("div");
        el.id = `w${i}`;
        el.style.setProperty("height", "200px");
        main.append(el);
        // One after the other, so the oldest context is w0's.
        await mount(el, { lesson: "axis-angle", angle: `${i + 1}deg`, animate: false, persist: false });
      }
    }, N);
    const all = () =>
      page.evaluate((n) => [...Array(n).keys()].map((i) => document.getElementById(`w${i}`).mat4lab.stats), N);
    // Let the losses (if any) land, then check nothing keeps restarting.
    await page.waitForTimeout(2000);
    const first = await all();
    await page.waitForTimeout(2000);
    const second = await all();
    const paused = second.map((s, i) => (s.paused ? i : -1)).filter((i) => i >= 0);
    assert.deepEqual(second.map((s) => s.restarts), first.map((s) => s.restarts), "no restart loop");
    assert.deepEqual(second.map((s) => s.restarts), Array(N).fill(0), "no widget restarted");
    const angles = await page.evaluate(
      (n) => [...Array(n).keys()].map((i) => document.getElementById(`w${i}`).mat4lab.state().angle),
      N,
    );
    angles.forEach((a, i) => assert.ok(Math.abs(a - ((i + 1) * Math.PI) / 180) < 1e-15, `w${i} keeps its state`));
    if (GPU === "webgpu") {
      assert.deepEqual(paused, [], "WebGPU: no widget paused");
    } else {
      assert.deepEqual(paused, [0], "WebGL2: the oldest widget is paused");
      assert.match(await page.locator("#w0 > .mat4lab-paused").textContent(), /Paused: .* Click to resume\./);
      // Paused, it still answers.
      assert.equal((await page.evaluate(() => document.getElementById("w0").mat4lab.matrix())).length, 4);
      const t = await page.evaluate(() => performance.now());
      await page.locator("#w0 > .mat4lab-paused").click();
      await page.waitForFunction(
        (t) => {
          const w = document.getElementById("w0").mat4lab;
          return w.stats.restarts === 1 && !w.stats.restarting && !w.stats.paused && w.firstFrameMs > t;
        },
        t,
        { timeout: 60_000 },
      );
      await page.waitForTimeout(1500);
      const after = await all();
      assert.equal(after.filter((s) => s.paused).length, 1, "one widget is paused again (the next oldest)");
      assert.equal(after.reduce((a, s) => a + s.restarts, 0), 1, "and only the clicked one restarted");
      assert.ok(Math.abs((await page.evaluate(() => document.getElementById("w0").mat4lab.state().angle)) - Math.PI / 180) < 1e-15);
    }
    assert.deepEqual(log.errors, [], "no console errors");
    await page.close();
  });
});
