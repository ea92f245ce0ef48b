// The short soak (issue #8), for one graphics backend (MAT4LAB_GPU): 20
// animating widgets on one page, all on screen (see soak.mjs), for 20 s. The
// 5-minute soak with the bound (10% after the first minute) is in
// `cargo xtask bench` (BENCHMARKS.md). Here the first sample is at 5 s and the
// bound is looser, 20%, for both the JS heap and the wasm memory: 15 s is too
// short to tell a slow leak from the last warm-up allocations, but a leak per
// frame (20 widgets × ~2 frames/s on SwiftShader) still crosses it.
//
// Also asserted: every widget answers matrix() at the end, every widget that
// is not paused drew during the soak, only WebGL2 pauses widgets and then no
// more than 20 − 16 (the browser's WebGL context limit), no widget restarted
// (no loop of lost contexts), no console errors.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, BASE, GPU } from "./lib.mjs";
import { soak, SOAK_WIDGETS } from "./soak.mjs";

const SECONDS = 20;
const FIRST_AT = 5;
const BOUND_PCT = 20;
const GL_CONTEXT_LIMIT = 16;
const browser = browserForTests();

describe(`soak, short (${GPU})`, () => {
  it(`${SOAK_WIDGETS} animating widgets for ${SECONDS} s: memory within ${BOUND_PCT}%, every widget answers`, { timeout: 300_000 }, async () => {
    const r = await soak(browser.context, BASE, { seconds: SECONDS, firstAt: FIRST_AT });
    const { first, end } = r;
    const figures = `JS heap ${first.jsHeap} → ${end.jsHeap} B (${r.jsHeapChangePct.toFixed(1)}%), wasm ${first.wasm} → ${end.wasm} B (${r.wasmChangePct.toFixed(1)}%)`;
    console.log(`soak (${GPU}): ${figures}`);
    assert.equal(end.backend, GPU);
    assert.ok(Math.abs(r.jsHeapChangePct) <= BOUND_PCT, `JS heap within ${BOUND_PCT}%: ${figures}`);
    assert.ok(Math.abs(r.wasmChangePct) <= BOUND_PCT, `wasm memory within ${BOUND_PCT}%: ${figures}`);
    assert.equal(r.matrices.filter((m) => m !== null).length, SOAK_WIDGETS, "every widget answers matrix() with 4 rows of finite numbers");
    assert.ok(end.onScreen.every(Boolean), `every widget is on screen: ${end.onScreen}`);
    const paused = end.paused.filter(Boolean).length;
    if (GPU === "webgl2") assert.ok(paused <= SOAK_WIDGETS - GL_CONTEXT_LIMIT, `at most ${SOAK_WIDGETS - GL_CONTEXT_LIMIT} paused: ${paused}`);
    else assert.equal(paused, 0, "no widget paused on WebGPU");
    const stuck = end.frames.map((f, i) => (!end.paused[i] && f <= first.frames[i] ? i : -1)).filter((i) => i >= 0);
    assert.deepEqual(stuck, [], `widgets that drew no frame between the samples (frames ${first.frames} → ${end.frames})`);
    assert.deepEqual(end.restarts, Array(SOAK_WIDGETS).fill(0), "no widget restarted");
    assert.deepEqual(r.errors, [], "no console errors");
  });
});
