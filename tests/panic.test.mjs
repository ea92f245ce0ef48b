// A panic inside the wasm (issue #8), for one graphics backend (MAT4LAB_GPU):
// the widget that panicked shows the message with a Reload button, the console
// says so, and every other inline widget of the page starts again, with its
// state, on a fresh wasm instance (instantiated from the compiled module: the
// wasm is downloaded once), under the pages' strict CSP; a widget in an iframe
// (its own instance) keeps running, and Reload brings the page back. The panic
// comes from the test-only `__testPanic()` of the handle (not part of the API).

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, mountInSandbox, waitForFirstFrames, watch, waitForWidget, BASE, GPU, glueFile, wasmFile } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const PANIC = /Mat4 Lab stopped after an internal error \(.*a test panic, requested with __testPanic\(\).*\)/s;
const browser = browserForTests();

/** Waits until the widget in `#id` has restarted once and drawn after `t` (performance.now()). */
async function waitForRestart(page, ids, t) {
  await page.waitForFunction(
    ([ids, t]) =>
      ids.every((id) => {
        const w = document.getElementById(id).mat4lab;
        return w.stats.restarts === 1 && !w.stats.restarting && w.firstFrameMs > t;
      }),
    [ids, t],
    { timeout: 60_000 },
  );
}

/** Makes the widget in `#id` panic (its test hook); returns performance.now() from just before. */
async function panicNow(page, id) {
  return page.evaluate((id) => {
    const t = performance.now();
    document.getElementById(id).mat4lab.__testPanic();
    return t;
  }, id);
}

describe(`a panic (${GPU})`, () => {
  it("is shown in the widget that panicked; the page's other widgets restart with their state", TIMEOUT, async () => {
    const page = await browser.context.newPage();
    const log = watch(page);
    const wasmRequests = [];
    const glueRequests = [];
    page.on("request", (r) => {
      const path = new URL(r.url()).pathname;
      if (wasmFile().test(path)) wasmRequests.push(r.url());
      else if (glueFile().test(path)) glueRequests.push(r.url());
    });
    await page.goto(BASE + "sandbox.html");
    await mountInSandbox(page, [
      { id: "a", height: "260px", options: { lesson: "axis-angle", animate: false, persist: false } },
      { id: "b", height: "260px", options: { lesson: "axis-angle", animate: false, persist: false } },
      { id: "c", height: "260px", options: { lesson: "homogeneous", animate: false, persist: false } },
    ]);
    // A distinct state in each.
    const before = await page.evaluate(() => {
      const get = (id) => document.getElementById(id).mat4lab;
      get("a").set({ axis: [1, 0, 0], angle: "20deg" });
      get("b").set({ axis: [0, 1, 0], angle: "40deg" });
      get("c").set({ axis: [0, 0, 1], angle: "60deg", translation: [1, 2, 3] });
      window.__notReloaded = true;
      const out = {};
      for (const id of ["a", "b", "c"]) out[id] = { state: get(id).state(), matrix: get(id).matrix() };
      return out;
    });
    assert.notDeepEqual(before.a.state, before.b.state);
    assert.notDeepEqual(before.a.matrix, before.c.matrix);

    const t = await panicNow(page, "b");
    await page.waitForSelector("#b > .mat4lab-error > button.mat4lab-reload", { timeout: 30_000 });
    assert.match(await page.locator("#b > .mat4lab-error").textContent(), PANIC);
    assert.equal(await page.locator("#b > .mat4lab-error > button.mat4lab-reload").textContent(), "Reload");
    assert.equal(await page.locator("#b canvas.mat4lab-canvas").count(), 0, "no frozen canvas is left in the widget that panicked");
    assert.ok(log.errors.some((e) => PANIC.test(e)), `the console has the message:\n${log.errors.join("\n")}`);
    const crashed = await page.evaluate(() => {
      try {
        document.getElementById("b").mat4lab.matrix();
        return "answered";
      } catch (e) {
        return e.message;
      }
    });
    assert.match(crashed, PANIC, "the crashed widget's methods throw its message");

    // The other two draw again, on a fresh instance, with their state.
    await waitForRestart(page, ["a", "c"], t);
    const after = await page.evaluate(() => {
      const out = {};
      for (const id of ["a", "c"]) {
        const el = document.getElementById(id);
        out[id] = {
          state: el.mat4lab.state(),
          matrix: el.mat4lab.matrix(),
          error: el.querySelector(".mat4lab-error") !== null,
          canvases: el.querySelectorAll("canvas.mat4lab-canvas").length,
          notice: el.querySelector(":scope > .mat4lab-notice")?.textContent ?? null,
        };
      }
      out.notReloaded = window.__notReloaded === true;
      return out;
    });
    for (const id of ["a", "c"]) {
      assert.deepEqual(after[id].state, before[id].state, `${id}: state() unchanged`);
      assert.deepEqual(after[id].matrix, before[id].matrix, `${id}: matrix() unchanged`);
      assert.equal(after[id].error, false, `${id}: no error shown`);
      assert.equal(after[id].canvases, 1, `${id}: one canvas`);
      assert.match(after[id].notice ?? "", /restarted this widget after an error in another one; your matrix was kept/);
    }
    assert.ok(after.notReloaded, "no page reload");
    // They draw: frames keep coming after a set().
    const framesBefore = await page.evaluate(() => ["a", "c"].map((id) => document.getElementById(id).mat4lab.stats.frames));
    const answered = await page.evaluate(() => {
      const a = document.getElementById("a").mat4lab;
      const c = document.getElementById("c").mat4lab;
      a.set({ angle: "90deg" });
      c.set({ translation: [4, 5, 6] });
      return { a: a.matrix(), c: c.matrix() };
    });
    // Rotation by 90° about x: row 1 is (0, 0, -1, 0) up to rounding.
    assert.ok(Math.abs(answered.a[1][2] + 1) < 1e-12, `a answers set(): ${JSON.stringify(answered.a)}`);
    assert.deepEqual([answered.c[0][3], answered.c[1][3], answered.c[2][3]], [4, 5, 6], "c answers set()");
    await page.waitForFunction(
      (before) => ["a", "c"].every((id, i) => document.getElementById(id).mat4lab.stats.frames > before[i]),
      framesBefore,
      { timeout: 30_000 },
    );

    // One download of the wasm; the glue imported again for the fresh instance.
    assert.equal(wasmRequests.length, 1, `the wasm is downloaded once: ${wasmRequests.join(", ")}`);
    assert.ok(glueRequests.some((u) => /\?instance=1$/.test(u)), `the glue is imported again: ${glueRequests.join(", ")}`);
    // A second panic, on the fresh instance: the same again, on a third one.
    const t2 = await panicNow(page, "a");
    await page.waitForSelector("#a > .mat4lab-error > button.mat4lab-reload", { timeout: 30_000 });
    await page.waitForFunction(
      (t) => {
        const w = document.getElementById("c").mat4lab;
        return w.stats.restarts === 2 && !w.stats.restarting && w.firstFrameMs > t;
      },
      t2,
      { timeout: 60_000 },
    );
    const c = await page.evaluate(() => document.getElementById("c").mat4lab.matrix());
    assert.deepEqual(c, answered.c, "c keeps its state through a second restart");
    assert.ok(glueRequests.some((u) => /\?instance=2$/.test(u)), `a third instance: ${glueRequests.join(", ")}`);
    assert.equal(wasmRequests.length, 1, "still one wasm download");

    assert.deepEqual(log.errors.filter((e) => /Content Security Policy|Refused to/.test(e)), [], "nothing refused by the CSP");
    assert.deepEqual(log.foreign, [], "requests that left the origin");
    await page.close();
  });

  it("leaves other inline widgets and iframes running on the demo page; Reload restarts it", TIMEOUT, async () => {
    const { page, log } = await browser.open("index.html");
    await waitForWidget(page, "#widget-z");
    await waitForWidget(page, "#widget-tilted");
    await page.evaluate(() => document.getElementById("embed").scrollIntoView());
    const frame = page.frame({ url: /embed\.html/ });
    assert.ok(frame, "the demo page has its iframe");
    await waitForFirstFrames(frame);
    const tilted = await page.evaluate(() => document.getElementById("widget-tilted").mat4lab.state());

    // Off-screen widgets draw no frames, so bring the one that will panic back.
    await page.evaluate(() => document.getElementById("widget-z").scrollIntoView({ block: "center" }));
    const t = await panicNow(page, "widget-z");
    await page.waitForSelector("#widget-z > .mat4lab-error > button.mat4lab-reload", { timeout: 30_000 });
    assert.match(await page.locator("#widget-z > .mat4lab-error").textContent(), PANIC);
    assert.ok(log.errors.some((e) => PANIC.test(e)), `the console says so: ${log.errors.join("\n")}`);

    // The other inline widget restarts (it draws once it is on screen).
    await page.evaluate(() => document.getElementById("widget-tilted").scrollIntoView({ block: "center" }));
    await waitForRestart(page, ["widget-tilted"], t);
    assert.deepEqual(await page.evaluate(() => document.getElementById("widget-tilted").mat4lab.state()), tilted);
    assert.equal(await page.locator("#widget-tilted > .mat4lab-error").count(), 0);

    // The iframe's widget has its own wasm instance: it still answers.
    const embedded = await frame.evaluate(() => {
      const el = document.getElementById("mat4lab");
      return { matrix: el.mat4lab?.matrix(), failed: el.classList.contains("mat4lab-failed"), restarts: el.mat4lab?.stats.restarts };
    });
    assert.equal(embedded.failed, false, "the iframe's widget is not taken down");
    assert.equal(embedded.restarts, 0, "nor restarted");
    assert.equal(embedded.matrix?.length, 4, "the iframe's widget still computes");

    // Reload starts everything again.
    await page.evaluate(() => document.getElementById("widget-z").scrollIntoView({ block: "center" }));
    await Promise.all([page.waitForEvent("load"), page.locator("#widget-z > .mat4lab-error > button").click()]);
    await waitForWidget(page, "#widget-z");
    assert.equal(await page.locator("#widget-z > .mat4lab-error").count(), 0);
    assert.ok(await page.evaluate(() => document.getElementById("widget-z").mat4lab.matrix().length === 4));
    await page.close();
  });

  it("on the strict-CSP course page: one widget down, the six others restart, on screen or not", TIMEOUT, async () => {
    const { page, log } = await browser.open("course.html");
    const ids = await page.evaluate(() => [...document.querySelectorAll("[data-mat4lab]")].map((el) => el.id));
    assert.equal(ids.length, 7, "the course page has seven inline widgets");
    for (const id of ids) await waitForWidget(page, `#${id}`);
    const states = await page.evaluate((ids) => ids.map((id) => document.getElementById(id).mat4lab.state()), ids);
    const culprit = "w-axis-angle";
    await page.evaluate((id) => document.getElementById(id).scrollIntoView({ block: "center" }), culprit);
    const t = await panicNow(page, culprit);
    await page.waitForSelector(`#${culprit} > .mat4lab-error > button.mat4lab-reload`, { timeout: 30_000 });
    assert.match(await page.locator(`#${culprit} > .mat4lab-error`).textContent(), PANIC);
    const others = ids.filter((id) => id !== culprit);
    // Each restarts (off-screen ones too), and draws once scrolled into view.
    await page.waitForFunction(
      (others) => others.every((id) => document.getElementById(id).mat4lab.stats.restarts === 1 && !document.getElementById(id).mat4lab.stats.restarting),
      others,
      { timeout: 60_000 },
    );
    for (const id of others) {
      await page.evaluate((id) => document.getElementById(id).scrollIntoView({ block: "center" }), id);
      await waitForRestart(page, [id], t);
    }
    const after = await page.evaluate((ids) => ids.map((id) => document.getElementById(id).mat4lab.state()), others);
    assert.deepEqual(after, states.filter((_, i) => ids[i] !== culprit), "every other widget kept its state");
    assert.deepEqual(log.errors.filter((e) => /Content Security Policy|Refused to/.test(e)), [], "nothing refused by the CSP");
    assert.deepEqual(log.foreign, [], "requests that left the origin");
    await page.close();
  });
});
