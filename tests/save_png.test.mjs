// "Save view as PNG" on the web (issue #4): from the widget's Settings menu,
// by keyboard as a student without a mouse would, the browser downloads
// mat4lab-view.png, encoded by the canvas (no encoder in the wasm): a real PNG
// of the 3D view's size, not blank. Run by `cargo xtask test` per backend.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { mkdir, readFile, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { browserForTests, watch, waitForWidget, decodePng, pixelStats, BASE, GPU, OUTPUT } from "./lib.mjs";

const TIMEOUT = { timeout: 300_000 };

const browser = browserForTests();

describe(`Save view as PNG in Chromium (${GPU})`, () => {
  it("the Settings menu's Save view as PNG downloads the 3D view as mat4lab-view.png", TIMEOUT, async () => {
    const page = await browser.context.newPage();
    const log = watch(page);
    const open = async () => {
      await page.goto(BASE + "embed.html?lesson=axis-angle&animate=false&axis=1,1,0&angle=40deg");
      await waitForWidget(page, "#mat4lab");
      await page.evaluate(() => document.querySelector("#mat4lab canvas").focus());
    };
    // egui handles one key per frame at worst: after each key wait for two UI passes.
    const press = async (key) => {
      const frames = () => page.evaluate(() => document.getElementById("mat4lab").mat4lab.stats.frames);
      const before = await frames();
      await page.keyboard.press(key);
      for (let t = 0; t < 30 && (await frames()) < before + 2; t++) await page.waitForTimeout(100);
      await page.waitForTimeout(100);
    };
    // The top bar: lesson picker, Play, Reset view, Settings (the 4th control).
    // In the menu: Auto, Light, Dark, Degrees, Radians, then Save view as PNG.
    // Tried from a fresh page at a few positions, in case the order shifts by one.
    let download;
    for (const k of [4, 5, 3]) {
      await open();
      // A software WebGL2 reads the frame back slowly on a loaded machine.
      const waiting = page.waitForEvent("download", { timeout: 40_000 }).catch(() => undefined);
      for (let t = 0; t < k; t++) await press("Tab");
      await press("Enter");
      for (let t = 0; t < 6; t++) await press("Tab");
      await press("Enter");
      download = await waiting;
      if (download) break;
    }
    assert.ok(download, `a download started; console: ${log.all.join("\n")}`);
    assert.equal(download.suggestedFilename(), "mat4lab-view.png");
    const bytes = await readFile(await download.path());
    // Kept for a look: tests/output/saved-view-<backend>.png.
    await mkdir(OUTPUT, { recursive: true });
    await writeFile(join(OUTPUT, `saved-view-${GPU}.png`), bytes);
    const png = decodePng(bytes);
    // The 3D view is the right part of the widget, below the top bar.
    const canvas = await page.locator("#mat4lab canvas").boundingBox();
    const dpr = await page.evaluate(() => window.devicePixelRatio);
    assert.ok(png.width > 0.2 * canvas.width * dpr && png.width < canvas.width * dpr, `width ${png.width} of ${canvas.width * dpr}`);
    assert.ok(png.height > 0.5 * canvas.height * dpr && png.height < canvas.height * dpr, `height ${png.height} of ${canvas.height * dpr}`);
    const s = pixelStats(png);
    assert.ok(s.std > 8 && s.colours > 64, `the saved view looks blank: luma std ${s.std.toFixed(1)}, ${s.colours} colours`);
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });
});
