// A panic inside the wasm (issue #8), for one graphics backend (MAT4LAB_GPU):
// every widget sharing the instance shows the message with a Reload button,
// the console says so, a widget in an iframe (its own instance) keeps running,
// and Reload brings the page back. The panic comes from the test-only
// `__testPanic()` of the handle (not part of the API).

import { describe, it, before, after } from "node:test";
import assert from "node:assert/strict";
import { launch, watch, waitForWidget, BASE, GPU } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
let browser;

before(async () => {
  browser = await launch(GPU);
});
after(async () => {
  await browser?.close();
});

describe(`a panic (${GPU})`, () => {
  it("is shown in every widget with a Reload button, and leaves iframes running", TIMEOUT, async () => {
    const page = await browser.context.newPage();
    const log = watch(page);
    await page.goto(BASE + "index.html");
    await waitForWidget(page, "#widget-z");
    await waitForWidget(page, "#widget-tilted");
    await page.evaluate(() => document.getElementById("embed").scrollIntoView());
    const frame = page.frame({ url: /embed\.html/ });
    assert.ok(frame, "the demo page has its iframe");
    await frame.waitForFunction(() => document.getElementById("mat4lab")?.mat4lab?.firstFrameMs !== undefined, null, {
      timeout: 60_000,
    });

    // Off-screen widgets draw no frames, so bring the one that will panic back.
    await page.evaluate(() => document.getElementById("widget-z").scrollIntoView({ block: "center" }));
    await page.evaluate(() => document.getElementById("widget-z").mat4lab.__testPanic());
    await page.waitForFunction(
      () => ["widget-z", "widget-tilted"].every((id) => document.querySelector(`#${id} > .mat4lab-error button`)),
      null,
      { timeout: 30_000 },
    );
    for (const id of ["widget-z", "widget-tilted"]) {
      const box = page.locator(`#${id} > .mat4lab-error`);
      assert.match(await box.textContent(), /Mat4 Lab stopped after an internal error \(.*a test panic, requested with __testPanic\(\).*\)/s);
      assert.equal(await page.locator(`#${id} > .mat4lab-error > button.mat4lab-reload`).textContent(), "Reload");
      assert.equal(await page.locator(`#${id} canvas.mat4lab-canvas`).count(), 0, `${id}: no frozen canvas is left`);
    }
    assert.ok(
      log.errors.some((e) => /Mat4 Lab stopped after an internal error/.test(e)),
      `the console says so: ${log.errors.join("\n")}`,
    );

    // The iframe's widget has its own wasm instance: it still answers.
    const embedded = await frame.evaluate(() => {
      const el = document.getElementById("mat4lab");
      return { matrix: el.mat4lab?.matrix(), failed: el.classList.contains("mat4lab-failed") };
    });
    assert.equal(embedded.failed, false, "the iframe's widget is not taken down");
    assert.equal(embedded.matrix?.length, 4, "the iframe's widget still computes");

    // Reload starts everything again.
    await Promise.all([page.waitForEvent("load"), page.locator("#widget-z > .mat4lab-error > button").click()]);
    await waitForWidget(page, "#widget-z");
    assert.equal(await page.locator("#widget-z > .mat4lab-error").count(), 0);
    assert.ok(await page.evaluate(() => document.getElementById("widget-z").mat4lab.matrix().length === 4));
    await page.close();
  });
});
