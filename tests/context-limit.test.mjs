// The browser's WebGL context limit as it really is (issue #34, item 8):
// Chromium on Android keeps 8 live WebGL contexts, not the desktop's 16. Here
// Chromium runs with `--max-active-webgl-contexts=4` and eight widgets on
// screen (a 4 × 2 grid).
//
// WebGL2: the loader learns the limit from the browser's first eviction and
// pauses past it: every widget keeps its state and answers matrix(), state()
// and set() (paused too), at most 4 hold a live context and draw at once (the
// loader's `stats.paused` and the canvases' `isContextLost()`), the rest show
// the paused notice; nothing restarts in a loop (restarts counted over 120
// animation frames, twice). A click on a paused widget makes it draw a new
// first frame and pauses another; with a viewport that shows one row, the
// paused widgets that scroll into view take the contexts of the row that left
// it, and draw.
//
// WebGPU has no such limit (one device for the page's widgets, whatever the
// flag): all eight draw, none pauses, none restarts.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, watch, BASE, GPU } from "./lib.mjs";

const LIMIT = 4;
const N = 8;
const TIMEOUT = { timeout: 240_000 };
const browser = browserForTests(GPU, {
  contextOptions: { args: [`--max-active-webgl-contexts=${LIMIT}`], viewport: { width: 1600, height: 1000 } },
});

const deg = (a) => (a * Math.PI) / 180;

/** Every widget: the loader's stats, its context, its notice and what its API answers. */
function snapshot(page) {
  return page.evaluate((n) => {
    const h = innerHeight;
    return [...Array(n).keys()].map((i) => {
      const el = document.getElementById(`w${i}`);
      const w = el.mat4lab;
      const canvas = el.querySelector("canvas.mat4lab-canvas");
      const gl = w.backend === "webgl2" ? canvas?.getContext("webgl2") : null;
      const r = el.getBoundingClientRect();
      return {
        ...w.stats,
        contextLive: w.backend === "webgl2" ? !!gl && !gl.isContextLost() : null,
        notice: el.querySelector(":scope > .mat4lab-paused")?.textContent ?? null,
        firstFrameMs: w.firstFrameMs,
        angle: w.state().angle,
        rows: w.matrix().length,
        inView: r.bottom > 0 && r.top < h,
      };
    });
  }, N);
}

/** Waits `n` animation frames of the page (not a time). */
const frames = (page, n = 120) =>
  page.evaluate(
    (n) =>
      new Promise((resolve) => {
        let k = 0;
        const step = () => (++k >= n ? resolve() : requestAnimationFrame(step));
        requestAnimationFrame(step);
      }),
    n,
  );

/** Waits until the widgets `ids` draw (not paused, not restarting, a first frame after `since[i]`). */
async function waitDrawing(page, ids, since = {}) {
  await page.waitForFunction(
    ([ids, since]) =>
      ids.every((i) => {
        const w = document.getElementById(`w${i}`).mat4lab;
        return !w.stats.paused && !w.stats.restarting && w.firstFrameMs !== undefined && w.firstFrameMs > (since[i] ?? -1);
      }),
    [ids, since],
    { timeout: 90_000 },
  );
}

/** Asserts the limit: at most LIMIT draw, each of those with a live context; the others paused, notice shown. */
function assertLimit(snap, what) {
  const drawing = snap.map((s, i) => (!s.paused ? i : -1)).filter((i) => i >= 0);
  assert.ok(drawing.length <= LIMIT, `${what}: at most ${LIMIT} draw, not ${drawing} (paused: ${snap.map((s) => s.paused)})`);
  const live = snap.filter((s) => s.contextLive).length;
  assert.ok(live <= LIMIT, `${what}: at most ${LIMIT} live WebGL contexts, not ${live}`);
  for (const [i, s] of snap.entries()) {
    if (s.paused) {
      assert.match(s.notice ?? "", /^Paused: .* Click to resume\.$/, `${what}: w${i} paused shows the notice`);
      assert.equal(s.contextLive, false, `${what}: w${i} paused holds no context`);
    } else {
      assert.equal(s.notice, null, `${what}: w${i} draws, no paused notice`);
      assert.equal(s.contextLive, true, `${what}: w${i} draws with a live context`);
    }
  }
  return drawing;
}

describe(`the WebGL context limit, ${LIMIT} contexts, ${N} widgets (${GPU})`, () => {
  const name =
    GPU === "webgl2"
      ? "pauses past the limit with state and API, no restart loop; a click and scrolling resume"
      : "WebGPU: all eight draw, none pauses, none restarts";
  it(name, TIMEOUT, async () => {
    const page = await browser.context.newPage();
    const log = watch(page);
    await page.goto(BASE + "sandbox.html");
    await page.evaluate(async (n) => {
      const { mount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      main.style.setProperty("display", "grid");
      main.style.setProperty("grid-template-columns", "repeat(4, 300px)");
      main.style.setProperty("gap", "40px");
      main.style.setProperty("max-width", "none");
      for (let i = 0; i < n; i++) {
        const el = document.createElement("div");
        el.id = `w${i}`;
        el.style.setProperty("height", "420px");
        main.append(el);
        // One after the other, so the browser's oldest context is w0's.
        await mount(el, { lesson: "axis-angle", angle: `${i + 1}deg`, animate: false, persist: false });
      }
      const spacer = document.createElement("div");
      spacer.style.setProperty("height", "3000px");
      spacer.style.setProperty("grid-column", "1 / -1");
      main.append(spacer);
    }, N);
    // Started: every widget drew its first frame or is paused.
    await page.waitForFunction(
      (n) =>
        [...Array(n).keys()].every((i) => {
          const w = document.getElementById(`w${i}`).mat4lab;
          return !w.stats.restarting && (w.stats.paused || w.firstFrameMs !== undefined);
        }),
      N,
      { timeout: 90_000 },
    );
    const angles = [...Array(N).keys()].map((i) => deg(i + 1));
    /** Every widget keeps its state and answers. */
    const assertState = (snap, what) => {
      for (const [i, s] of snap.entries()) {
        assert.ok(Math.abs(s.angle - angles[i]) < 1e-12, `${what}: w${i} keeps its angle (${s.angle})`);
        assert.equal(s.rows, 4, `${what}: w${i} answers matrix()`);
      }
    };

    // No restart loop: the restarts do not change over two spans of 120 frames.
    await frames(page);
    const first = await snapshot(page);
    await frames(page);
    const start = await snapshot(page);
    assert.deepEqual(start.map((s) => s.restarts), first.map((s) => s.restarts), "no restart loop");
    assert.deepEqual(start.map((s) => s.restarts), Array(N).fill(0), "no widget restarted");
    assert.ok(start.every((s) => s.inView && s.onScreen), "all eight widgets are on screen");
    assertState(start, "started");

    if (GPU !== "webgl2") {
      // WebGPU: one device for all, no WebGL context: all draw, none pauses.
      assert.ok(start.every((s) => !s.paused && s.notice === null && s.firstFrameMs !== undefined), "WebGPU: all eight draw, none paused");
      assert.deepEqual(log.errors, [], "no console errors");
      await page.close();
      return;
    }

    const drawing = assertLimit(start, "started");
    assert.equal(drawing.length, LIMIT, `${LIMIT} widgets draw`);
    assert.ok(
      log.all.some((l) => l.includes(`more widgets than the ${LIMIT} WebGL contexts`)),
      `the console names the limit learned:\n${log.all.join("\n")}`,
    );
    // Paused, the API answers from the core: set() changes state() and matrix().
    const paused = start.map((s, i) => (s.paused ? i : -1)).filter((i) => i >= 0);
    const p = paused[0];
    const changed = await page.evaluate((id) => {
      const w = document.getElementById(id).mat4lab;
      const before = w.matrix();
      w.set({ angle: "33deg" });
      return { angle: w.state().angle, differs: JSON.stringify(w.matrix()) !== JSON.stringify(before), paused: w.stats.paused };
    }, `w${p}`);
    assert.ok(Math.abs(changed.angle - deg(33)) < 1e-12 && changed.differs && changed.paused, `set() on paused w${p}: ${JSON.stringify(changed)}`);
    angles[p] = deg(33);

    // A click on a paused widget: it draws (a new first frame), another pauses.
    const t = await page.evaluate(() => performance.now());
    await page.locator(`#w${p} > .mat4lab-paused`).click();
    await waitDrawing(page, [p], { [p]: t });
    await frames(page);
    const clicked = await snapshot(page);
    const nowDrawing = assertLimit(clicked, "after the click");
    assert.ok(nowDrawing.includes(p), `w${p} draws after the click`);
    assert.equal(clicked.filter((s) => s.paused).length, N - LIMIT, "another widget paused for it");
    assert.equal(clicked[p].restarts, 1, `w${p} restarted once`);
    assert.equal(clicked.reduce((a, s) => a + s.restarts, 0), 1, "only the clicked one restarted");
    assertState(clicked, "after the click");

    // Scrolling: a viewport of one row; the paused widgets that come into view
    // take the contexts of those that left it.
    const rows = [
      [0, 1, 2, 3],
      [4, 5, 6, 7],
    ];
    let restarts = clicked.reduce((a, s) => a + s.restarts, 0);
    for (const [k, row] of [0, 1, 0].entries()) {
      const before = await snapshot(page);
      const t2 = await page.evaluate(() => performance.now());
      const since = Object.fromEntries(rows[row].map((i) => [i, before[i].paused ? t2 : -1]));
      if (k === 0) await page.setViewportSize({ width: 1600, height: 440 });
      await page.evaluate((id) => scrollTo(0, document.getElementById(id).getBoundingClientRect().top + scrollY), `w${rows[row][0]}`);
      await waitDrawing(page, rows[row], since);
      await frames(page);
      const snap = await snapshot(page);
      const what = `row ${row} scrolled into view`;
      assert.ok(rows[row].every((i) => snap[i].inView) && rows[1 - row].every((i) => !snap[i].inView), `${what}: only that row in view`);
      assert.deepEqual(assertLimit(snap, what), rows[row], `${what}: its widgets draw, the others are paused`);
      assertState(snap, what);
      // Each widget that came in paused restarted once; nothing else did.
      const resumed = rows[row].filter((i) => before[i].paused).length;
      const total = snap.reduce((a, s) => a + s.restarts, 0);
      assert.equal(total, restarts + resumed, `${what}: ${resumed} resumed, no other restart`);
      restarts = total;
    }
    // Still bounded after another span.
    await frames(page);
    const last = await snapshot(page);
    assert.equal(last.reduce((a, s) => a + s.restarts, 0), restarts, "no restarts while nothing changes");
    assertLimit(last, "at the end");
    assertState(last, "at the end");
    if (process.env.MAT4LAB_DEBUG) console.log(log.all.join("\n"));
    assert.deepEqual(log.errors, [], "no console errors");
    await page.close();
  });
});
