// The high-contrast theme (#34) in Chromium, for one graphics backend:
// `theme: "auto"` follows the page's `prefers-contrast: more` (and its
// changes), an author's theme wins, and `state()` keeps `auto`.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, mountInSandbox, decodePng, GPU } from "./lib.mjs";

const TIMEOUT = { timeout: 120_000 };
const browser = browserForTests(GPU);

/** The share of pure black pixels in the widget's left panel (the high-contrast panel fill). */
async function blackShare(page, id) {
  const img = decodePng(await page.locator(`#${id} canvas`).screenshot());
  let black = 0, all = 0;
  for (let y = Math.floor(img.height * 0.2); y < img.height * 0.9; y += 4) {
    for (let x = 2; x < img.width * 0.3; x += 4) {
      const k = (y * img.width + x) * 4;
      all++;
      if (img.pixels[k] === 0 && img.pixels[k + 1] === 0 && img.pixels[k + 2] === 0) black++;
    }
  }
  return black / all;
}

/** Waits until the widget has drawn a few more frames. */
async function settle(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 400)))));
}

describe(`high contrast in Chromium (${GPU})`, () => {
  it("auto follows prefers-contrast, an author's theme wins, state() keeps auto", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.emulateMedia({ contrast: "more" });
    await mountInSandbox(page, [
      { id: "auto", options: { lesson: "inverse", animate: false } },
      { id: "light", options: { lesson: "inverse", theme: "light" } },
    ]);
    await settle(page);
    const auto = await blackShare(page, "auto");
    assert.ok(auto > 0.6, `the auto widget's panel is black under prefers-contrast: more (${auto.toFixed(2)})`);
    const light = await blackShare(page, "light");
    assert.ok(light < 0.05, `an author's light theme stays light (${light.toFixed(2)})`);
    const state = await page.evaluate(() => document.getElementById("auto").mat4lab.state().theme);
    assert.equal(state, "auto");
    // The preference changes while the page is open: the widget follows.
    await page.emulateMedia({ contrast: "no-preference" });
    await settle(page);
    const after = await blackShare(page, "auto");
    assert.ok(after < 0.05, `back to the normal theme (${after.toFixed(2)})`);
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });
});
