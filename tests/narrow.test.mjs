// The narrow layout on a phone (360 × 740, touch): `embed.html` filling the viewport and a `data-mat4lab` element of a
// narrow page put the 3D view above the panel at the full width, with the
// model large in it; an element without a height gets one for its width.
// Screenshots are kept in tests/output/narrow-<gpu>-*.png.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { browserForTests, waitForFirstFrames, waitForWidget, watch, decodePng, pixelStats, BASE, OUTPUT, GPU } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const PHONE = { width: 360, height: 740 };

// One device pixel per CSS pixel: Chromium's emulated device scale sets
// devicePixelRatio but not a ResizeObserver's devicePixelContentBoxSize,
// which eframe sizes the canvas by, so at an emulated 2 egui would lay out a
// canvas of half the width (a real phone reports both at its scale).
const browser = browserForTests(GPU, {
  contextOptions: { viewport: PHONE, isMobile: true, hasTouch: true, deviceScaleFactor: 1 },
});

/** Keeps a screenshot in the test output. */
async function keep(name, png) {
  await mkdir(OUTPUT, { recursive: true });
  await writeFile(join(OUTPUT, `narrow-${GPU}-${name}.png`), png);
}

/**
 * The model's faces in `img` (decoded): the pixels of its warm colours (the
 * orange and yellow of the F, lit or shaded; not the red axis, the grey grid
 * or the text), with their count and bounding box as fractions of the image,
 * above and below the fraction `split` of its height.
 */
function modelPixels(img, split) {
  const part = () => ({ n: 0, x0: 1, x1: 0, y0: 1, y1: 0, sy: 0 });
  const top = part(), bottom = part();
  for (let y = 0; y < img.height; y++) {
    for (let x = 0; x < img.width; x++) {
      const i = (y * img.width + x) * 4;
      const r = img.pixels[i], g = img.pixels[i + 1], b = img.pixels[i + 2];
      if (!(r > 150 && g > 90 && r - b > 90)) continue;
      const p = y < split * img.height ? top : bottom;
      p.n++;
      p.sy += y / img.height;
      p.x0 = Math.min(p.x0, x / img.width);
      p.x1 = Math.max(p.x1, x / img.width);
      p.y0 = Math.min(p.y0, y / img.height);
      p.y1 = Math.max(p.y1, y / img.height);
    }
  }
  for (const p of [top, bottom]) p.cy = p.n > 0 ? p.sy / p.n : 0;
  top.fraction = top.n / (img.width * img.height * split);
  bottom.fraction = bottom.n / (img.width * img.height * (1 - split));
  return { top, bottom };
}

/**
 * Asserts the narrow layout in the screenshot `img` of a widget: the model is
 * large in the top half, across the middle of the width (not in a strip at
 * the right, as side by side gave), and the panel below has none of it.
 */
function assertViewOnTop(img, what) {
  const { top, bottom } = modelPixels(img, 0.5);
  const detail = `${what}: model pixels ${JSON.stringify({ top, bottom })}`;
  assert.ok(top.fraction > 0.01, `the model is small or missing in the top half; ${detail}`);
  assert.ok(top.x1 - top.x0 > 0.15, `the model is narrow; ${detail}`);
  const centre = (top.x0 + top.x1) / 2;
  assert.ok(centre > 0.25 && centre < 0.75, `the model is not in the middle of the width; ${detail}`);
  assert.ok(bottom.fraction < top.fraction / 10, `the panel shows the model; ${detail}`);
  const panel = pixelStats(img, { x0: 0, y0: 0.6, x1: 1, y1: 0.95 });
  assert.ok(panel.std > 8 && panel.colours > 64, `${what}: the panel below looks blank (${JSON.stringify(panel)})`);
}

describe(`narrow layouts on ${GPU}`, () => {
  it("embed.html?lesson=inverse on a 360 × 740 phone: the view above the panel, the model large", TIMEOUT, async () => {
    const { page, log } = await browser.open("embed.html?lesson=inverse&persist=false");
    await waitForFirstFrames(page);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 300)))));
    const backend = await page.evaluate(() => document.getElementById("mat4lab").mat4lab.backend);
    assert.equal(backend, GPU);
    const canvas = page.locator("#mat4lab canvas.mat4lab-canvas");
    const box = await canvas.boundingBox();
    assert.deepEqual([box.x, box.y, box.width, box.height], [0, 0, PHONE.width, PHONE.height], "the canvas fills the viewport");
    const png = await canvas.screenshot();
    await keep("embed-inverse", png);
    const img = decodePng(png);
    assert.equal(img.width, PHONE.width);
    assertViewOnTop(img, "embed.html?lesson=inverse");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("every lesson at 360 × 740 and 390 × 844: the model whole and large in the view on top", TIMEOUT, async () => {
    const lessons = ["multiply", "homogeneous", "inverse", "basis", "axis-angle", "explore"];
    for (const size of [PHONE, { width: 390, height: 844 }]) {
      for (const lesson of lessons) {
        const what = `${lesson} at ${size.width} × ${size.height}`;
        const page = await browser.context.newPage();
        const log = watch(page);
        await page.setViewportSize(size);
        await page.goto(`${BASE}embed.html?lesson=${lesson}&animate=false&persist=false`);
        await waitForFirstFrames(page);
        await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 300)))));
        const png = await page.locator("#mat4lab canvas.mat4lab-canvas").screenshot();
        await keep(`${lesson}-${size.width}x${size.height}`, png);
        const img = decodePng(png);
        assert.equal(img.width, size.width, what);
        assertViewOnTop(img, what);
        // Whole: clear of the sides, and of the view's lower edge (45 % of
        // the height under the top bar ends near 48 % of the widget).
        const { top } = modelPixels(img, 0.5);
        assert.ok(top.x0 > 0.01 && top.x1 < 0.99 && top.y1 < 0.46, `${what}: the model touches the view's edge ${JSON.stringify(top)}`);
        assert.deepEqual(log.errors, [], `${what}: console errors`);
        await page.close();
      }
    }
  });

  it("a data-mat4lab element on a narrow page gets a height for its width, and the narrow layout", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.evaluate(async () => {
      const { autoMount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      el.id = "narrow";
      el.dataset.mat4lab = "";
      el.dataset.lesson = "axis-angle";
      el.dataset.animate = "false";
      el.dataset.persist = "false";
      document.getElementById("sandbox").append(el);
      autoMount();
    });
    await waitForWidget(page, "#narrow");
    const size = () => page.evaluate(() => {
      const el = document.getElementById("narrow");
      return { width: el.clientWidth, height: el.clientHeight, viewport: innerHeight };
    });
    const first = await size();
    // The page's padding leaves 312 px of its 360: 1.8 × 312 = 562, under 90 % of 740.
    assert.equal(first.width, 312, `the element's width ${JSON.stringify(first)}`);
    assert.equal(first.height, Math.round(Math.max(540, Math.min(1.8 * first.width, 760, 0.9 * first.viewport))));
    assert.ok(first.height > 540, `a narrow element is taller than the 540 px of a wide one: ${JSON.stringify(first)}`);
    const png = await page.locator("#narrow canvas.mat4lab-canvas").screenshot();
    await keep("data-axis-angle", png);
    assertViewOnTop(decodePng(png), "data-mat4lab axis-angle");
    // Wider than the narrow layout (the page scrolls sideways): the 540 px of
    // a wide widget; narrow again, the height for the width again.
    await page.evaluate(() => document.getElementById("narrow").style.setProperty("width", "600px"));
    await page.waitForFunction(() => document.getElementById("narrow").clientHeight === 540, null, { timeout: 10_000 });
    await page.evaluate(() => document.getElementById("narrow").style.removeProperty("width"));
    await page.waitForFunction((h) => document.getElementById("narrow").clientHeight === h, first.height, { timeout: 10_000 });
    // An author's height is kept.
    const authored = await page.evaluate(async () => {
      const { autoMount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      el.id = "authored";
      el.dataset.mat4lab = "";
      el.dataset.lesson = "inverse";
      el.dataset.persist = "false";
      el.style.setProperty("height", "420px");
      document.getElementById("sandbox").append(el);
      await autoMount();
      return el.clientHeight;
    });
    assert.equal(authored, 420, "an author-given height");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });
  it("on the phone, after a tap: two fingers pinch the model larger and slide it, one finger orbits (CDP touch)", TIMEOUT, async () => {
    const { page, log } = await browser.open("embed.html?lesson=axis-angle&animate=false&persist=false");
    await waitForFirstFrames(page);
    const cdp = await page.context().newCDPSession(page);
    const canvas = page.locator("#mat4lab canvas.mat4lab-canvas");
    const box = await canvas.boundingBox();
    // The 3D view is the top part of the narrow layout.
    const [cx, cy] = [box.x + box.width * 0.5, box.y + box.height * 0.27];
    const settle = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 400)))));
    const model = async (name) => {
      await settle();
      const png = await canvas.screenshot();
      await keep(`touch-${name}`, png);
      return modelPixels(decodePng(png), 0.5).top;
    };
    const touches = async (type, points) => {
      await cdp.send("Input.dispatchTouchEvent", { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
      await page.waitForTimeout(30);
    };
    // A tap gives the widget the focus (before it, touches scroll the page).
    await touches("touchStart", [[cx, cy]]);
    await touches("touchEnd", []);
    await page.waitForFunction(() => document.getElementById("mat4lab").contains(document.activeElement), null, { timeout: 5_000 });
    const start = await model("start");
    // Pinch out: two fingers from 40 px apart to 60 px apart (the model stays inside the view).
    await touches("touchStart", [[cx - 20, cy], [cx + 20, cy]]);
    for (let k = 1; k <= 10; k++) await touches("touchMove", [[cx - 20 - k, cy], [cx + 20 + k, cy]]);
    await touches("touchEnd", []);
    const pinched = await model("pinched");
    assert.ok(pinched.n > start.n * 1.3, `a pinch out makes the model larger: ${start.n} → ${pinched.n} pixels`);
    // Two fingers slide down together: the model moves down, keeping its size.
    await touches("touchStart", [[cx - 40, cy - 40], [cx + 40, cy - 40]]);
    for (let k = 1; k <= 8; k++) await touches("touchMove", [[cx - 40, cy - 40 + 6 * k], [cx + 40, cy - 40 + 6 * k]]);
    await touches("touchEnd", []);
    const slid = await model("slid");
    const mid = (p) => p.cy;
    assert.ok(mid(slid) > mid(pinched) + 0.02, `a two-finger slide moves the model down: ${mid(pinched)} → ${mid(slid)}`);
    assert.ok(Math.abs(slid.n - pinched.n) < pinched.n * 0.25, `a slide keeps the size: ${pinched.n} → ${slid.n}`);
    // One finger across: an orbit turns the model (its outline changes), the page stays.
    await touches("touchStart", [[cx - 60, cy]]);
    for (let k = 1; k <= 10; k++) await touches("touchMove", [[cx - 60 + 12 * k, cy]]);
    await touches("touchEnd", []);
    const orbited = await model("orbited");
    const changed = Math.abs(orbited.x0 - slid.x0) + Math.abs(orbited.x1 - slid.x1) + Math.abs(orbited.n - slid.n) / slid.n;
    assert.ok(changed > 0.05, `one finger orbits: ${JSON.stringify({ slid, orbited })}`);
    assert.equal(await page.evaluate(() => window.scrollY), 0, "the page did not scroll");
    const passive = /Unable to preventDefault inside passive event listener/;
    assert.deepEqual(log.errors.filter((e) => !passive.test(e)), [], "console errors");
    await page.close();
  });
});
