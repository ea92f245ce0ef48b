// A browser without WebAssembly SIMD (issue #7): the WebGPU and WebGL2 builds
// use SIMD, so the loader must fetch the WebGL2 build without it, and only
// that wasm, and the widget must draw with it. Chromium has SIMD, so an init
// script makes WebAssembly.validate() answer as such a browser would (the
// loader's SIMD probe is its only call). Run for both backends: with WebGPU
// available the no-SIMD browser still gets the WebGL2 build.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, watch, waitForWidget, BASE, GPU, decodePng, pixelStats, wasmFile } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const browser = browserForTests();

describe(`a browser without wasm SIMD (${GPU})`, () => {
  it("gets the WebGL2 build without SIMD, and only that wasm, and it draws", TIMEOUT, async () => {
    const page = await browser.context.newPage();
    const log = watch(page);
    const wasm = [];
    page.on("request", (r) => r.url().endsWith(".wasm") && wasm.push(new URL(r.url()).pathname));
    await page.addInitScript(() => {
      WebAssembly.validate = () => false;
    });
    await page.goto(BASE + "sandbox.html");
    await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      el.id = "w";
      el.className = "widget";
      el.style.setProperty("height", "380px");
      document.getElementById("sandbox").append(el);
      await mount("#w", { lesson: "axis-angle", angle: "40deg", animate: false, persist: false });
    });
    await waitForWidget(page, "#w");
    const got = await page.evaluate(() => {
      const w = document.getElementById("w").mat4lab;
      return { backend: w.backend, angle: w.state().angle, m00: w.matrix()[0][0] };
    });
    assert.equal(got.backend, "webgl2");
    assert.ok(Math.abs(got.angle - (40 * Math.PI) / 180) < 1e-12, `angle ${got.angle}`);
    assert.ok(Number.isFinite(got.m00), `matrix() answers: ${got.m00}`);
    assert.equal(wasm.length, 1, `the one wasm fetched: ${wasm}`);
    assert.match(wasm[0], wasmFile("webgl2_nosimd"), "the WebGL2 build without SIMD");
    const img = decodePng(await page.locator("#w canvas.mat4lab-canvas").screenshot());
    const stats = pixelStats(img);
    assert.ok(stats.std > 10 && stats.colours > 50, `it draws (luma std ${stats.std.toFixed(1)}, ${stats.colours} colours)`);
    assert.ok(
      log.all.some((l) => l.includes("no WebAssembly SIMD here")),
      `the console says why:\n${log.all.join("\n")}`,
    );
    assert.deepEqual(log.errors, [], "no console errors");
    await page.close();
  });
});
