// Print (issue #34, item 7): web/course.html under print media. Each widget
// prints its accessibility mirror (lesson title, the result matrix as a table,
// the checks) and an image of its last frame in place of the canvas (which
// printed as an empty box), and no widget is cut across two pages. Chromium's
// page.pdf() fires `beforeprint`; the print media query changes under
// emulateMedia. Writes tests/output/print-<gpu>.png (the page as printed, one
// long sheet) and print-<gpu>.pdf.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { browserForTests, waitForFirstFrames, waitForWidget, decodePng, pixelStats, GPU, OUTPUT } from "./lib.mjs";

const TIMEOUT = { timeout: 300_000 };
// A4 with 1 cm margins, in CSS px (96 per inch): the printable width and height.
const MM = 96 / 25.4;
const PAGE = { width: Math.floor(190 * MM), height: Math.floor(277 * MM) };

const browser = browserForTests();

const countPrints = () => {
  window.__beforeprint = 0;
  addEventListener("beforeprint", () => window.__beforeprint++);
};

describe(`Print of the course page in Chromium (${GPU})`, () => {
  it("each widget prints its title, matrix table, checks and an image of its view, none cut across pages", TIMEOUT, async () => {
    const { page, log } = await browser.open("course.html", { init: countPrints });
    // The printable width, so that the layout measured below is the printed one.
    await page.setViewportSize({ width: PAGE.width, height: 900 });
    const ids = await page.evaluate(() => [...document.querySelectorAll("[data-mat4lab]")].map((el) => el.id));
    assert.equal(ids.length, 7, "the course page's inline widgets");
    for (const id of ids) await waitForWidget(page, `#${id}`);
    await page.evaluate(() => document.querySelector("iframe").scrollIntoView({ block: "center" }));
    const iframe = page.frame({ url: /embed\.html/ });
    await waitForFirstFrames(iframe);

    // What a print at this moment gets (Ctrl+P: laid out right after
    // beforeprint, before any frame). Read now, outside a frame, the canvas is
    // transparent on both backends (no drawing buffer kept), so each widget
    // already holds a copy of its last frame, taken right after that frame was
    // painted, and puts it into the page in beforeprint, in the same task.
    const ahead = await page.evaluate((ids) => {
      const uniform = (source) => {
        const p = document.createElement("canvas").getContext("2d");
        p.canvas.width = p.canvas.height = 8;
        p.drawImage(source, 0, 0, 8, 8);
        const d = new Uint32Array(p.getImageData(0, 0, 8, 8).data.buffer);
        return d.every((x) => x === d[0]) ? d[0].toString(16) : "drawn";
      };
      const direct = ids.map((id) => uniform(document.querySelector(`#${id} > canvas.mat4lab-canvas`)));
      const before = document.querySelectorAll(".mat4lab-print-view").length;
      dispatchEvent(new Event("beforeprint"));
      const copies = ids.map((id) => {
        const copy = document.querySelector(`#${id} > canvas.mat4lab-print-view`);
        return copy ? uniform(copy) : "none";
      });
      dispatchEvent(new Event("afterprint"));
      return { direct, before, copies, after: document.querySelectorAll(".mat4lab-print-view").length };
    }, ids);
    assert.deepEqual(ahead.direct, ids.map(() => "0"), `the ${GPU} canvases read outside a frame: transparent`);
    assert.deepEqual(ahead.copies, ids.map(() => "drawn"), "in beforeprint, each widget's copy of its last frame");
    assert.deepEqual([ahead.before, ahead.after], [0, 0], "the copies are in the page only while it prints");

    await page.emulateMedia({ media: "print" });
    // Every widget has its image (taken after a frame, before the print asked).
    await page.waitForFunction((ids) => ids.every((id) => document.querySelector(`#${id} > canvas.mat4lab-print-view`)?.width > 0), ids, { timeout: 60_000 });

    const printed = await page.evaluate((ids) => {
      const visible = (el) => {
        const s = getComputedStyle(el);
        const r = el.getBoundingClientRect();
        return s.display !== "none" && s.visibility !== "hidden" && s.clip !== "rect(0px, 0px, 0px, 0px)" && r.width > 20 && r.height > 5;
      };
      return ids.map((id) => {
        const el = document.getElementById(id);
        const mirror = el.querySelector(":scope > .mat4lab-mirror");
        const img = el.querySelector(":scope > canvas.mat4lab-print-view");
        const r = el.getBoundingClientRect();
        return {
          id,
          lesson: el.mat4lab.state().lesson,
          matrix: el.mat4lab.matrix(),
          heading: mirror.querySelector("p").textContent,
          headingVisible: visible(mirror.querySelector("p")),
          mirrorVisible: visible(mirror),
          hidden: !!mirror.querySelector(".mat4lab-mirror-hidden") && visible(mirror.querySelector(".mat4lab-mirror-hidden")),
          cells: [...mirror.querySelectorAll("table.mat4lab-mirror-matrix tbody td")].map((td) => Number(td.textContent)),
          tableVisible: !!mirror.querySelector("table") && visible(mirror.querySelector("table")),
          checks: [...mirror.querySelectorAll(".mat4lab-mirror-checks li")].map((li) => li.textContent),
          checksVisible: !!mirror.querySelector(".mat4lab-mirror-checks") && visible(mirror.querySelector(".mat4lab-mirror-checks")),
          canvasDisplay: getComputedStyle(el.querySelector("canvas.mat4lab-canvas")).display,
          imgVisible: visible(img),
          imgSize: [img.width, img.height],
          breakInside: getComputedStyle(el).breakInside,
          top: r.top + scrollY,
          bottom: r.bottom + scrollY,
        };
      });
    }, ids);

    for (const w of printed) {
      assert.match(w.heading, /^Lesson: .+\.$/, `#${w.id}: the lesson title`);
      assert.ok(w.mirrorVisible && w.headingVisible, `#${w.id}: the mirror prints`);
      assert.equal(w.canvasDisplay, "none", `#${w.id}: the canvas is hidden`);
      if (w.hidden) {
        // An open entries task: the result would give the answer away, on paper as on screen.
        assert.deepEqual([w.cells.length, w.checks.length], [0, 0], `#${w.id}: an open task's result stays hidden`);
      } else {
        assert.ok(w.tableVisible, `#${w.id}: the matrix table prints`);
        const expected = w.matrix.flat();
        assert.equal(w.cells.length, 16, `#${w.id}: 16 entries`);
        w.cells.forEach((x, k) => assert.ok(Math.abs(x - expected[k]) <= 1e-5 * Math.max(1, Math.abs(expected[k])), `#${w.id}: M_${(k / 4) | 0}${k % 4} = ${x}, matrix() says ${expected[k]}`));
        assert.ok(w.checks.length > 0 && w.checksVisible, `#${w.id}: the checks print (${w.checks})`);
        for (const c of w.checks) assert.match(c, /^det.* = -?\d|: residual /, `#${w.id}: a check`);
      }
      assert.equal(w.breakInside, "avoid", `#${w.id}: break-inside`);
      // Both backends give an image: the canvas is copied right after a frame is painted.
      assert.ok(w.imgVisible, `#${w.id}: the image of the view prints (${w.imgSize})`);
      const s = pixelStats(decodePng(await page.locator(`#${w.id} > canvas.mat4lab-print-view`).screenshot()));
      assert.ok(s.std > 8 && s.colours > 64, `#${w.id}: the printed view looks blank: luma std ${s.std.toFixed(1)}, ${s.colours} colours`);
    }

    // The iframe's widget (embed.html) prints the same, within the frame's printed height.
    await iframe.waitForFunction(() => document.querySelector("#mat4lab > canvas.mat4lab-print-view")?.width > 0, null, { timeout: 60_000 });
    const framed = await iframe.evaluate(() => {
      const el = document.getElementById("mat4lab");
      const view = el.querySelector(":scope > canvas.mat4lab-print-view").getBoundingClientRect();
      return {
        cells: [...el.querySelectorAll(".mat4lab-mirror table tbody td")].map((td) => Number(td.textContent)),
        matrix: el.mat4lab.matrix().flat(),
        canvas: getComputedStyle(el.querySelector("canvas.mat4lab-canvas")).display,
        view: [view.top, view.bottom, view.height],
        innerHeight,
      };
    });
    assert.equal(framed.canvas, "none", "the iframe's canvas is hidden");
    assert.equal(framed.cells.length, 16, "the iframe's matrix table");
    framed.cells.forEach((x, k) => assert.ok(Math.abs(x - framed.matrix[k]) <= 1e-5 * Math.max(1, Math.abs(framed.matrix[k])), `iframe: M_${(k / 4) | 0}${k % 4}`));
    assert.ok(framed.view[2] > 100 && framed.view[1] <= framed.innerHeight, `the iframe's view image fits its frame: ${framed.view}, frame ${framed.innerHeight} px`);

    assert.deepEqual(printed.filter((w) => w.hidden).map((w) => w.id), ["w-multiply", "w-inverse", "w-axis-angle"], "the widgets with an open entries task");

    // The layout, paginated as print does (A4, the width above): no widget is
    // taller than a page, and none starts on one page and ends on the next
    // once the widgets before it moved to new pages (break-inside: avoid).
    let shift = 0;
    for (const w of printed) {
      const height = w.bottom - w.top;
      assert.ok(height <= PAGE.height, `#${w.id} is ${height} px tall, a page ${PAGE.height}`);
      const top = w.top + shift;
      const split = Math.floor(top / PAGE.height) !== Math.floor((top + height - 1) / PAGE.height);
      if (split) shift += PAGE.height - (top % PAGE.height);
    }

    await mkdir(OUTPUT, { recursive: true });
    await writeFile(join(OUTPUT, `print-${GPU}.png`), await page.screenshot({ fullPage: true }));
    const before = await page.evaluate(() => window.__beforeprint);
    const pdf = await page.pdf({ format: "A4", margin: { top: "1cm", bottom: "1cm", left: "1cm", right: "1cm" } });
    await writeFile(join(OUTPUT, `print-${GPU}.pdf`), pdf);
    assert.equal(await page.evaluate(() => window.__beforeprint), before + 1, "page.pdf() fires beforeprint");
    const pages = (pdf.toString("latin1").match(/\/Type\s*\/Page[^s]/g) ?? []).length;
    const docHeight = await page.evaluate(() => document.documentElement.scrollHeight);
    const atLeast = Math.ceil((docHeight + shift) / PAGE.height);
    assert.ok(pages >= atLeast - 1 && pages <= atLeast + 1, `PDF pages ${pages}, the paginated layout needs ${atLeast}`);
    // After the print: the copies leave the page.
    await page.emulateMedia({ media: "screen" });
    // (The media query's change event comes with the next rendering update.)
    await page.waitForFunction(() => document.querySelectorAll(".mat4lab-print-view").length === 0, null, { timeout: 10_000 });
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });
});
