// "Save view as PNG" on the web (issue #4): from the widget's Settings menu,
// by keyboard as a student without a mouse would, the browser downloads
// mat4lab-view.png, encoded by the canvas (no encoder in the wasm): a real PNG
// of the 3D view's size, not blank. Run by `cargo xtask test` per backend.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { mkdir, readFile, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { browserForTests, waitForWidget, pressKey, decodePng, pixelStats, GPU, OUTPUT } from "./lib.mjs";

const TIMEOUT = { timeout: 420_000 };

const browser = browserForTests();

describe(`Save view as PNG in Chromium (${GPU})`, () => {
  it("the Settings menu's Save view as PNG downloads the 3D view as mat4lab-view.png", TIMEOUT, async (test) => {
    const said = (log, text) => log.all.some((l) => l.includes(text));
    // Waits until a console line contains `text`; false after `ms`.
    const logged = async (page, log, text, ms) => {
      for (let waited = 0; waited < ms && !said(log, text); waited += 100) await page.waitForTimeout(100);
      return said(log, text);
    };
    // The top bar: lesson picker, Play, Reset view, Settings (the 4th control).
    // In the menu: Auto, Light, Dark, Degrees, Radians, then Save view as PNG
    // (the 6th). Each attempt starts from a fresh page; the later ones shift
    // the counts by one, in case the order shifts. Each records what went
    // wrong: Save never pressed (the app writes "saving the 3D view" to the
    // console when it is), the screenshot never read back (no "downloading
    // the view" line), or no download event after the app's link click.
    let page, log, download;
    const attempts = [];
    const began = Date.now();
    for (const [toSettings, toSave] of [[4, 6], [5, 6], [3, 6], [4, 5], [4, 7]]) {
      // Within the test's time: 3 minutes of attempts, and one more may take 2.
      if (Date.now() - began > 180_000) {
        attempts.push("no time left for more attempts");
        break;
      }
      await page?.close();
      ({ page, log } = await browser.open("embed.html?lesson=axis-angle&animate=false&axis=1,1,0&angle=40deg"));
      await waitForWidget(page, "#mat4lab");
      await page.evaluate(() => document.querySelector("#mat4lab canvas").focus());
      const waiting = page.waitForEvent("download", { timeout: 90_000 }).catch(() => undefined);
      for (let t = 0; t < toSettings; t++) await pressKey(page, "Tab");
      await pressKey(page, "Enter");
      for (let t = 0; t < toSave; t++) await pressKey(page, "Tab");
      await pressKey(page, "Enter");
      const tried = `${toSettings} Tabs to Settings, ${toSave} to Save`;
      if (!(await logged(page, log, "saving the 3D view as PNG", 10_000))) {
        const shot = join(OUTPUT, `save-png-missed-${GPU}-${toSettings}-${toSave}.png`);
        await page.screenshot({ path: shot }); // Playwright makes the directory.
        attempts.push(`${tried}: Save view as PNG was not pressed (screenshot ${shot})`);
        continue;
      }
      // A software WebGL2 reads the frame back slowly on a loaded machine.
      download = await waiting;
      if (download) break;
      const why = said(log, "downloading the view")
        ? "the app clicked its download link, and the browser reported no download"
        : "the app never had the picture to download (the readback did not come)";
      attempts.push(`${tried}: Save was pressed but ${why}; console:\n${log.all.join("\n")}`);
    }
    // Missed attempts before a download are shown too (node:test's diagnostics).
    for (const a of attempts) test.diagnostic(a);
    assert.ok(download, `a download started; the attempts:\n${attempts.join("\n")}`);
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
