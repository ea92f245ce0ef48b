// End-to-end tests of the embedding contract (issue #5), for one graphics
// backend (MAT4LAB_GPU, as browser.test.mjs): the whole option vocabulary in
// the three ways in, frames of off-screen and idle widgets, the accessibility
// mirror, themes, share links, persistence, loading, and the example course page.
// One browser for the file; the independent groups run on their own pages.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, mountInSandbox, rodrigues, waitForFirstFrames, watch, waitForWidget, decodePng, pixelStats, BASE, GPU, wasmFile } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const DEG = Math.PI / 180;
const measurements = { backend: GPU };
const browser = browserForTests(GPU, { output: () => [`embed-${GPU}.json`, measurements] });

// --- Independent math (tutorial sections 1-5), by rows: m[i][j] is M_ij. ---

const I4 = () => [0, 1, 2, 3].map((i) => [0, 1, 2, 3].map((j) => (i === j ? 1 : 0)));
const mul = (a, b) => a.map((row, i) => b[0].map((_, j) => row.reduce((s, _, k) => s + a[i][k] * b[k][j], 0)));
const transpose = (a) => a[0].map((_, j) => a.map((row) => row[j]));
const cross = ([a, b, c], [x, y, z]) => [b * z - c * y, c * x - a * z, a * y - b * x];
function translation([x, y, z]) {
  const m = I4();
  [m[0][3], m[1][3], m[2][3]] = [x, y, z];
  return m;
}
/** [Rᵀ, −Rᵀ t; 0 1]: the inverse of a rigid T·R (section 3). */
function rigidInverse(tr) {
  const rt = transpose(tr.map((row) => [...row.slice(0, 3), 0]).slice(0, 3).concat([[0, 0, 0, 1]]));
  const t = [tr[0][3], tr[1][3], tr[2][3]];
  const m = rt.map((row) => [...row]);
  for (let i = 0; i < 3; i++) m[i][3] = -(rt[i][0] * t[0] + rt[i][1] * t[1] + rt[i][2] * t[2]);
  return m;
}
/** M = S Rᵀ with R = [u v u×v], S = [a b a×b] (section 4), homogenized. */
function basis(u, v, a, b) {
  const cols = (p, q) => {
    const w = cross(p, q);
    return [0, 1, 2].map((i) => [p[i], q[i], w[i], 0]).concat([[0, 0, 0, 1]]);
  };
  return mul(cols(a, b), transpose(cols(u, v)));
}
const mat = (text) => text.split(";").map((r) => r.trim().split(/[\s,]+/).map(Number));

function assertClose(actual, expected, tol, what) {
  assert.ok(Array.isArray(actual) && actual.length === 4, `${what}: 4 rows, got ${JSON.stringify(actual)}`);
  for (let i = 0; i < 4; i++) {
    for (let j = 0; j < 4; j++) {
      assert.ok(
        Math.abs(actual[i][j] - expected[i][j]) <= tol,
        `${what}: M_${i}${j} = ${actual[i][j]}, expected ${expected[i][j]} (± ${tol})`,
      );
    }
  }
}

// --- The vocabulary: every key of every lesson, in text form (data-*, query) and JSON form (mount()). ---

const u = [0.6, 0.8, 0], v = [-0.8, 0.6, 0], a = [0, 0, 1], b = [1, 0, 0];
const M_TEXT = "1 2 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1";
const N_TEXT = "1 0 0 0.5; 3 1 0 0; 0 0 2 0; 0 0 0 1";
const STEPS = [
  { kind: "axis-angle", axis: "0 0 1", angle: "90deg" },
  { kind: "translate", translation: [1, 2, 3] },
  { kind: "matrix", m: "2 0 0 0; 0 2 0 0; 0 0 2 0; 0 0 0 1" },
  { kind: "inverse", of: { kind: "translate", translation: [0, 1, 0] } },
  { kind: "basis", u: "1 0 0", v: "0 1 0", a: "0 1 0", b: "0 0 1" },
];
/** Every lesson: its keys as text and as JSON, what state() must hold, and matrix() computed here. */
const LESSONS = {
  "axis-angle": {
    text: { axis: "1 2 2", angle: "20deg" },
    json: { axis: [1, 2, 2], angle: "20deg" },
    state: { axis: [1, 2, 2] },
    expected: () => rodrigues([1, 2, 2], 20 * DEG),
  },
  homogeneous: {
    text: { axis: "0,1,0", angle: "pi/3", translation: "1 -2 0.5" },
    json: { axis: [0, 1, 0], angle: "pi/3", translation: [1, -2, 0.5] },
    state: { axis: [0, 1, 0], translation: [1, -2, 0.5] },
    expected: () => mul(translation([1, -2, 0.5]), rodrigues([0, 1, 0], Math.PI / 3)),
  },
  inverse: {
    text: { axis: "1 0 0", angle: "30°", translation: "0 3 -1" },
    json: { axis: [1, 0, 0], angle: "30°", translation: [0, 3, -1] },
    state: { axis: [1, 0, 0], translation: [0, 3, -1] },
    expected: () => rigidInverse(mul(translation([0, 3, -1]), rodrigues([1, 0, 0], 30 * DEG))),
  },
  basis: {
    text: { u: u.join(" "), v: v.join(","), a: a.join(" "), b: b.join(" ") },
    json: { u, v, a, b },
    state: { u, v, a, b },
    expected: () => basis(u, v, a, b),
  },
  multiply: {
    text: { m: M_TEXT, n: N_TEXT, vector: "1 2 3 1" },
    json: { m: mat(M_TEXT), n: mat(N_TEXT), vector: [1, 2, 3, 1] },
    state: { m: mat(M_TEXT), n: mat(N_TEXT), vector: [1, 2, 3, 1] },
    expected: () => mul(mat(M_TEXT), mat(N_TEXT)),
  },
  explore: {
    text: { steps: JSON.stringify(STEPS) },
    json: { steps: STEPS },
    state: {},
    expected: () =>
      [
        rodrigues([0, 0, 1], Math.PI / 2),
        translation([1, 2, 3]),
        mat("2 0 0 0; 0 2 0 0; 0 0 2 0; 0 0 0 1"),
        translation([0, -1, 0]),
        basis([1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 1]),
      ].reduce((composite, step) => mul(step, composite), I4()),
  },
  // k = 6: the order from commonKeys is "ZXZ" (intrinsic): M = Rz(a) Rx(b) Rz(c).
  euler: {
    text: { euler: "30deg 45deg 60deg" },
    json: { euler: ["30deg", "45deg", "60deg"] },
    state: {},
    expected: () => mul(mul(rodrigues([0, 0, 1], 30 * DEG), rodrigues([1, 0, 0], Math.PI / 4)), rodrigues([0, 0, 1], 60 * DEG)),
  },
};
/** The keys of every lesson, in both forms (alternating values across lessons). */
function commonKeys(k) {
  return k % 2 === 0
    ? { text: { theme: "dark", angle_unit: "rad", animate: "false", editable: "false", panels: "matrix checks", euler_order: "ZXZ" },
        json: { theme: "dark", angle_unit: "rad", animate: false, editable: false, panels: ["matrix", "checks"], euler_order: "ZXZ" },
        state: { theme: "dark", angle_unit: "rad", animate: false, editable: false, panels: ["matrix", "checks"], euler_order: "ZXZ" } }
    : { text: { theme: "light", angle_unit: "deg", animate: "true", editable: "true", panels: "view,text", euler_order: "xyz" },
        json: { theme: "light", angle_unit: "deg", animate: true, editable: true, panels: ["view", "text"], euler_order: "xyz" },
        state: { theme: "light", angle_unit: "deg", animate: true, editable: true, panels: ["view", "text"], euler_order: "xyz" } };
}

/** Starts one widget of `lesson` through each way in, on `page`; returns their state() and matrix(). */
async function threeWays(page, lesson, k) {
  const c = LESSONS[lesson];
  const common = commonKeys(k);
  const text = { lesson, ...c.text, ...common.text };
  const json = { lesson, ...c.json, ...common.json, persist: false };
  return page.evaluate(
    async ({ text, json, k }) => {
      const { mount, mountFromQuery, autoMount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      const make = (id) => {
        const el = document.createElement("div");
        el.id = id;
        el.className = "widget";
        main.append(el);
        return el;
      };
      // 1. data-* attributes, auto-mounted.
      const viaData = make(`data-${k}`);
      viaData.dataset.mat4lab = "";
      viaData.dataset.lazy = "false";
      viaData.dataset.persist = "false";
      // As an author writes them: data-angle-unit for the key angle_unit.
      for (const [key, value] of Object.entries(text)) viaData.setAttribute(`data-${key.replaceAll("_", "-")}`, value);
      // 2. mount() with JSON values.
      const viaMount = make(`mount-${k}`);
      // 3. the query string of embed.html.
      const viaQuery = make(`query-${k}`);
      const query = "?" + new URLSearchParams({ ...text, persist: "false" }).toString();
      const [auto, w2, w3] = await Promise.all([autoMount(main), mount(viaMount, json), mountFromQuery(viaQuery, query)]);
      const w1 = auto.find((w) => w.element === viaData);
      const out = [w1, w2, w3].map((w) => ({ state: w.state(), matrix: w.matrix(), messages: w.messages }));
      for (const w of [w1, w2, w3]) w.destroy();
      for (const el of [viaData, viaMount, viaQuery]) el.remove();
      return out;
    },
    { text, json, k },
  );
}

/** An init script: counts every call of the page's requestAnimationFrame (the loader's gate sits on top). */
function countFrames() {
  window.__raf = 0;
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = (cb) => {
    window.__raf++;
    return raf(cb);
  };
}

describe(`Mat4 Lab embedding (${GPU})`, () => {
  it("every option key of every lesson, through data-*, mount() and the query string, gives the same state() and the matrix computed here", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    let k = 0;
    for (const [lesson, c] of Object.entries(LESSONS)) {
      const ways = await threeWays(page, lesson, k);
      const names = ["data-*", "mount()", "query"];
      ways.forEach((w, i) => assert.deepEqual(w.messages, [], `${lesson} via ${names[i]}: no rejected option`));
      // The three ways in are one parser: identical states and matrices, bit for bit.
      assert.equal(JSON.stringify(ways[0].state), JSON.stringify(ways[1].state), `${lesson}: data-* and mount() states`);
      assert.equal(JSON.stringify(ways[2].state), JSON.stringify(ways[1].state), `${lesson}: query and mount() states`);
      assert.equal(JSON.stringify(ways[0].matrix), JSON.stringify(ways[1].matrix), `${lesson}: data-* and mount() matrices`);
      assert.equal(JSON.stringify(ways[2].matrix), JSON.stringify(ways[1].matrix), `${lesson}: query and mount() matrices`);
      // Against independent values.
      const state = ways[1].state;
      assert.equal(state.lesson, lesson);
      for (const [key, value] of Object.entries({ ...c.state, ...commonKeys(k).state })) {
        assert.deepEqual(state[key], value, `${lesson}: state().${key}`);
      }
      if (lesson === "explore") {
        assert.deepEqual(state.steps.map((s) => s.kind), STEPS.map((s) => s.kind), "explore: the steps, in time order");
        assert.ok(Math.abs(state.steps[0].angle - Math.PI / 2) < 1e-15, "explore: a step's angle in radians");
      }
      // Tolerance: a few ulps of f64 sums of products of numbers of size ~1-10.
      assertClose(ways[1].matrix, c.expected(), 1e-12, `${lesson}: matrix()`);
      k++;
    }
    // An angle given as a number of radians is kept bit for bit.
    const angle = await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      document.getElementById("sandbox").append(el);
      const w = await mount(el, { lesson: "inverse", angle: 0.1 + 0.2, persist: false });
      const out = w.state().angle;
      w.destroy();
      return out;
    });
    assert.equal(angle, 0.1 + 0.2);
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("off-screen, idle and paused widgets request no animation frames; prefers-reduced-motion starts still", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html", { init: countFrames });
    const frameCount = () => page.evaluate(() => window.__raf);
    // A lazy widget below the fold, and a still one on screen.
    await page.evaluate(async () => {
      const { mount, autoMount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      const still = document.createElement("div");
      still.id = "still";
      still.className = "widget";
      const spacer = document.createElement("div");
      spacer.id = "spacer";
      spacer.style.setProperty("height", "3000px");
      const later = document.createElement("div");
      later.id = "later";
      later.className = "widget";
      later.dataset.mat4lab = "";
      later.dataset.lesson = "basis";
      main.append(still, spacer, later);
      autoMount(main);
      await mount(still, { lesson: "axis-angle", animate: false, persist: false });
    });
    await waitForFirstFrames(page, "still");
    // Reserved before it starts: the lazy element has its height and a placeholder with a progress bar.
    const lazy = await page.evaluate(() => {
      const el = document.getElementById("later");
      const bar = el.querySelector(".mat4lab-loading progress");
      // Hidden until a download gives it a size (an indeterminate bar would animate).
      return { started: !!el.mat4lab, canvas: !!el.querySelector("canvas"), height: el.clientHeight, progress: bar ? getComputedStyle(bar).visibility : null };
    });
    assert.deepEqual(lazy, { started: false, canvas: false, height: 540, progress: "hidden" }, "the widget below the fold waits");
    // Let the first frames settle (fonts, the 3D pass), then count over 2 s.
    await page.waitForTimeout(1500);
    const idle0 = await frameCount();
    const still0 = await page.evaluate(() => document.getElementById("still").mat4lab.stats);
    await page.waitForTimeout(2000);
    const idle1 = await frameCount();
    const still1 = await page.evaluate(() => document.getElementById("still").mat4lab.stats);
    measurements.idle_page_frames_per_s = (idle1 - idle0) / 2;
    assert.equal(idle1 - idle0, 0, "an idle, paused widget and a not-yet-started one: no requestAnimationFrame calls in 2 s");
    assert.equal(still1.frameRequests - still0.frameRequests, 0, "the still widget's own frame requests");

    // set() wakes it for a frame, and the matrix follows.
    await page.evaluate(() => document.getElementById("still").mat4lab.set({ angle: "50deg" }));
    await page.waitForTimeout(500);
    const still2 = await page.evaluate(() => document.getElementById("still").mat4lab.stats);
    assert.ok(still2.frames > still1.frames, `set() paints (${still1.frames} → ${still2.frames} passes)`);

    // An animating widget on screen requests frames; scrolled away it stops.
    await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      el.id = "spinning";
      el.className = "widget";
      document.getElementById("still").after(el);
      await mount(el, { lesson: "axis-angle", animate: true, persist: false });
    });
    await waitForFirstFrames(page, "spinning");
    // A software rasterizer on a loaded machine can be slow: up to 10 s for 3 passes.
    const spin0 = await page.evaluate(() => document.getElementById("spinning").mat4lab.stats);
    let spin1 = spin0;
    for (let t = 0; t < 40 && spin1.frames - spin0.frames < 3; t++) {
      await page.waitForTimeout(250);
      spin1 = await page.evaluate(() => document.getElementById("spinning").mat4lab.stats);
    }
    assert.ok(spin1.frames - spin0.frames >= 3, `the animation runs on screen (${spin1.frames - spin0.frames} passes; ${JSON.stringify(spin1)})`);
    await page.evaluate(() => document.getElementById("spacer").scrollIntoView({ block: "center" }));
    // The IntersectionObserver reports in a rendering step, which can lag on a loaded machine.
    await page.waitForFunction(() => document.getElementById("spinning").mat4lab.stats.onScreen === false, null, { polling: 100, timeout: 30_000 });
    await page.waitForTimeout(1000);
    const off0 = await page.evaluate(() => ({ raf: window.__raf, s: document.getElementById("spinning").mat4lab.stats }));
    await page.waitForTimeout(2000);
    const off1 = await page.evaluate(() => ({ raf: window.__raf, s: document.getElementById("spinning").mat4lab.stats }));
    assert.equal(off1.s.onScreen, false);
    assert.equal(off1.s.frameRequests - off0.s.frameRequests, 0, "an animating widget off screen: no frame requests in 2 s");
    assert.equal(off1.s.frames - off0.s.frames, 0, "… and no frames drawn");
    assert.equal(off1.raf - off0.raf, 0, "the page as a whole: no requestAnimationFrame calls");

    // Scrolled to, the lazy one starts (and the loader kept its size: no layout jump).
    await waitForWidget(page, "#later");
    const later = await page.evaluate(() => {
      const el = document.getElementById("later");
      return { height: el.clientHeight, placeholder: !!el.querySelector(".mat4lab-loading"), lesson: el.mat4lab.state().lesson };
    });
    assert.deepEqual(later, { height: 540, placeholder: false, lesson: "basis" });

    // prefers-reduced-motion: animation off, unless the author asked for it.
    await page.emulateMedia({ reducedMotion: "reduce" });
    const motion = await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const out = [];
      for (const options of [{ lesson: "axis-angle", persist: false }, { lesson: "axis-angle", animate: true, persist: false }]) {
        const el = document.createElement("div");
        document.getElementById("sandbox").prepend(el);
        const w = await mount(el, options);
        out.push(w.state().animate);
        w.destroy();
        el.remove();
      }
      return out;
    });
    assert.deepEqual(motion, [false, true], "reduced motion: still by default, animate: true wins");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("an iframe (embed.html) further down the page starts when scrolled near, like an inline widget; ?lazy=false starts at once", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.evaluate(() => {
      const main = document.getElementById("sandbox");
      const spacer = document.createElement("div");
      spacer.style.setProperty("height", "3000px");
      const frame = (id, query) => {
        const f = document.createElement("iframe");
        f.id = id;
        f.src = `embed.html?${query}`;
        f.width = "640";
        f.height = "420";
        return f;
      };
      const spacer2 = spacer.cloneNode();
      main.append(spacer, frame("lazy", "lesson=basis&persist=false"), spacer2, frame("eager", "lesson=multiply&persist=false&lazy=false"));
    });
    const inner = (lesson) => page.frames().find((f) => f.url().includes(`embed.html?lesson=${lesson}`));
    await page.waitForFunction(() => [...document.querySelectorAll("iframe")].every((f) => f.contentDocument?.readyState === "complete"), null, { timeout: 30_000 });
    const eager = inner("multiply");
    await eager.waitForFunction(() => document.getElementById("mat4lab").mat4lab !== undefined, null, { timeout: 60_000 });
    await page.waitForTimeout(1000);
    const lazy = inner("basis");
    const waiting = await lazy.evaluate(() => {
      const el = document.getElementById("mat4lab");
      return { started: !!el.mat4lab, canvas: !!el.querySelector("canvas"), marks: performance.getEntriesByName("mat4lab start").length };
    });
    assert.deepEqual(waiting, { started: false, canvas: false, marks: 0 }, "the iframe 3000 px below the viewport has not started");
    assert.equal(await eager.evaluate(() => performance.getEntriesByName("mat4lab start").length), 1, "the lazy=false iframe, further down still, started at once");
    await page.evaluate(() => document.getElementById("lazy").scrollIntoView({ block: "center" }));
    await waitForFirstFrames(lazy);
    assert.equal(await lazy.evaluate(() => document.getElementById("mat4lab").mat4lab.state().lesson), "basis", "scrolled near, it starts and draws");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("a widget that starts takes no keyboard focus: the field the reader types in keeps it (mount(), a lazy data-* widget, an iframe); a click still focuses the widget", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.evaluate(() => {
      const answer = document.createElement("input");
      answer.id = "answer";
      window.__blurs = 0;
      answer.addEventListener("blur", () => window.__blurs++);
      document.getElementById("sandbox").append(answer);
    });
    await page.focus("#answer");
    await page.keyboard.type("ab");
    // Three starts while the reader is in the field: at once, lazily on scroll, in an iframe.
    await page.evaluate(async () => {
      const { mount, autoMount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      const now = document.createElement("div");
      now.id = "now";
      now.className = "widget";
      const spacer = document.createElement("div");
      spacer.style.setProperty("height", "3000px");
      const later = document.createElement("div");
      later.id = "later";
      later.className = "widget";
      later.dataset.mat4lab = "";
      later.dataset.lesson = "basis";
      later.dataset.persist = "false";
      const frame = document.createElement("iframe");
      frame.src = "embed.html?lesson=multiply&persist=false&lazy=false";
      frame.width = "640";
      frame.height = "420";
      main.append(now, frame, spacer, later);
      autoMount(main);
      await mount(now, { lesson: "axis-angle", animate: false, persist: false });
    });
    const drawn = (id) => waitForFirstFrames(page, id);
    await drawn("now");
    await page.evaluate(() => document.getElementById("later").scrollIntoView({ block: "center" }));
    await drawn("later");
    await page.waitForFunction(() => document.querySelector("iframe").contentDocument?.readyState === "complete", null, { timeout: 30_000 });
    const inner = page.frames().find((f) => f.url().includes("embed.html?lesson=multiply"));
    await waitForFirstFrames(inner);
    await page.keyboard.type("cd");
    const kept = await page.evaluate(() => ({ focused: document.activeElement.id, value: document.getElementById("answer").value, blurs: window.__blurs }));
    assert.deepEqual(kept, { focused: "answer", value: "abcd", blurs: 0 }, "the field keeps the focus and the keys through three starts");
    // The reader's own click focuses a widget, as before.
    await page.click("#now canvas");
    assert.ok(await page.evaluate(() => document.getElementById("now").contains(document.activeElement)), "a click focuses the widget");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("no keyboard trap: Tab moves through a widget's controls, and Escape, then Tab or Shift+Tab, leaves it (said in its label and shown)", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      const button = (id) => {
        const b = document.createElement("button");
        b.id = id;
        b.textContent = id;
        return b;
      };
      const el = document.createElement("div");
      el.id = "w";
      el.className = "widget";
      main.append(button("before"), el, button("after"));
      await mount(el, { lesson: "inverse", persist: false });
    });
    await waitForFirstFrames(page, "w");
    const where = () =>
      page.evaluate(() => {
        const a = document.activeElement;
        if (a.id) return a.id;
        // The mirror and what is in it (its copy-link button).
        if (a.closest(".mat4lab-mirror")) return "mirror";
        return a.closest("#w") ? a.tagName.toLowerCase() : `outside: ${a.tagName}`;
      });
    await page.focus("#before");
    await page.keyboard.press("Tab");
    assert.equal(await where(), "mirror", "Tab: the widget's text mirror first");
    for (let i = 0; i < 80 && (await where()) === "mirror"; i++) await page.keyboard.press("Tab");
    assert.equal(await where(), "canvas", "Tab: then the canvas");
    const notice = await page.evaluate(() => document.querySelector("#w .mat4lab-notice")?.textContent);
    assert.match(notice ?? "", /Escape, then Tab, leaves it/, "the canvas, focused from the keyboard, says how to leave");
    assert.match(await page.evaluate(() => document.querySelector("#w canvas").getAttribute("aria-label")), /Escape, then Tab, leaves it/);
    // Tab alone stays with egui's controls (eframe keeps it from the browser).
    const seen = new Set();
    for (let i = 0; i < 12; i++) {
      await page.keyboard.press("Tab");
      seen.add(await where());
    }
    assert.deepEqual([...seen].filter((s) => !["canvas", "input"].includes(s)), [], `Tab alone stays in the widget: ${[...seen]}`);
    await page.keyboard.press("Escape");
    await page.keyboard.press("Tab");
    assert.equal(await where(), "after", "Escape, then Tab: the next element of the page");
    await page.keyboard.press("Shift+Tab");
    assert.equal(await where(), "canvas", "Shift+Tab back: the canvas (eframe's hidden input is not a Tab stop)");
    await page.keyboard.press("Escape");
    await page.keyboard.press("Shift+Tab");
    assert.equal(await where(), "mirror", "Escape, then Shift+Tab: back out, to the mirror");
    for (let i = 0; i < 80 && (await where()) === "mirror"; i++) await page.keyboard.press("Shift+Tab");
    assert.equal(await where(), "before");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("the wheel over a widget scrolls the page, with a hint, until the widget has the focus; then the widget takes it", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await mountInSandbox(page, [{ id: "w", options: { lesson: "axis-angle", animate: false, persist: false } }], { spacer: true });
    const box = await page.locator("#w canvas").boundingBox();
    // Over the 3D view (the right part of the widget), where the wheel zooms.
    await page.mouse.move(box.x + box.width * 0.75, box.y + box.height * 0.5);
    const scrollY = () => page.evaluate(() => window.scrollY);
    assert.equal(await scrollY(), 0);
    await page.mouse.wheel(0, 120);
    await page.waitForFunction(() => window.scrollY > 0, null, { timeout: 5_000 }).catch(() => {});
    const scrolled = await scrollY();
    assert.ok(scrolled > 0, `the wheel over the widget scrolls the page (scrollY ${scrolled})`);
    assert.match(await page.evaluate(() => document.querySelector("#w .mat4lab-notice")?.textContent ?? ""), /click the widget first/);
    // Focused (a click), the widget takes the wheel: the page stays.
    await page.evaluate(() => window.scrollTo(0, 0));
    const box2 = await page.locator("#w canvas").boundingBox();
    await page.mouse.click(box2.x + box2.width * 0.75, box2.y + box2.height * 0.5);
    assert.ok(await page.evaluate(() => document.getElementById("w").contains(document.activeElement)), "the click focuses the widget");
    await page.mouse.wheel(0, 120);
    await page.waitForTimeout(500);
    assert.equal(await scrollY(), 0, "the focused widget's wheel does not scroll the page");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("a swipe over a widget scrolls the page, with a hint, until a tap gives the widget the focus; then touch works the widget", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await mountInSandbox(page, [{ id: "w", options: { lesson: "axis-angle", animate: false, persist: false } }], { spacer: true });
    const cdp = await page.context().newCDPSession(page);
    await cdp.send("Emulation.setTouchEmulationEnabled", { enabled: true, maxTouchPoints: 5 });
    const box = await page.locator("#w canvas").boundingBox();
    // Over the 3D view, where a drag orbits.
    const [x, y] = [box.x + box.width * 0.75, box.y + box.height * 0.6];
    // A finger drawn 300 px up (CDP touches go through the browser's gesture recognition; its synthesized scroll gesture did not scroll here).
    const swipe = async () => {
      await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x, y }] });
      for (let i = 1; i <= 10; i++) {
        await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: [{ x, y: y - i * 30 }] });
        await page.waitForTimeout(16);
      }
      await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
      await page.waitForTimeout(300);
    };
    const scrollY = () => page.evaluate(() => window.scrollY);
    await swipe();
    const scrolled = await scrollY();
    assert.ok(scrolled > 0, `a swipe over the widget scrolls the page (scrollY ${scrolled})`);
    assert.match(await page.evaluate(() => document.querySelector("#w .mat4lab-notice")?.textContent ?? ""), /tap the widget first/);
    // A tap gives it the focus; then a swipe orbits the view and the page stays.
    await page.evaluate(() => window.scrollTo(0, 0));
    const box2 = await page.locator("#w canvas").boundingBox();
    const [tx, ty] = [box2.x + box2.width * 0.75, box2.y + box2.height * 0.6];
    await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x: tx, y: ty }] });
    await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
    await page.waitForFunction(() => document.getElementById("w").contains(document.activeElement), null, { timeout: 5_000 });
    await swipe();
    assert.equal(await scrollY(), 0, "a swipe over the focused widget does not scroll the page");
    await cdp.send("Emulation.setTouchEmulationEnabled", { enabled: false });
    // eframe 0.37 listens to touchmove on the document, which Chromium makes
    // passive, and calls preventDefault() there during a drag on the canvas: a
    // console error per move of any touch drag in a widget, with or without the
    // loader's rule (the canvas's own touchstart listener is what stops the scroll).
    const passive = /Unable to preventDefault inside passive event listener/;
    assert.deepEqual(log.errors.filter((e) => !passive.test(e)), [], "console errors");
    await page.close();
  });

  it("a hidden page (document.visibilityState) draws nothing and requests no frames; shown again, it animates", TIMEOUT, async () => {
    // Headless Chromium never hides a tab, so the test hides it: document.hidden
    // and visibilityState read a flag, and a visibilitychange event is sent.
    const hideable = () => {
      window.__hidden = false;
      Object.defineProperty(Document.prototype, "hidden", { get: () => window.__hidden, configurable: true });
      Object.defineProperty(Document.prototype, "visibilityState", { get: () => (window.__hidden ? "hidden" : "visible"), configurable: true });
    };
    const { page: p, log: plog } = await browser.open("embed.html?lesson=axis-angle&animate=true&persist=false", { init: [countFrames, hideable] });
    await waitForWidget(p, "#mat4lab");
    const stats = () => p.evaluate(() => ({ raf: window.__raf, frames: document.getElementById("mat4lab").mat4lab.stats.frames }));
    await p.evaluate(() => {
      window.__hidden = true;
      document.dispatchEvent(new Event("visibilitychange"));
    });
    await p.waitForTimeout(1000);
    const h0 = await stats();
    await p.waitForTimeout(2000);
    const h1 = await stats();
    assert.equal(h1.raf - h0.raf, 0, "hidden: no requestAnimationFrame calls in 2 s");
    assert.equal(h1.frames - h0.frames, 0, "hidden: no UI passes (the animation asks for none)");
    await p.evaluate(() => {
      window.__hidden = false;
      document.dispatchEvent(new Event("visibilitychange"));
    });
    let v = h1;
    for (let t = 0; t < 40 && v.frames - h1.frames < 3; t++) {
      await p.waitForTimeout(250);
      v = await stats();
    }
    assert.ok(v.frames - h1.frames >= 3, `shown again, the animation runs (${v.frames - h1.frames} passes)`);
    assert.deepEqual(plog.errors, [], "console errors");
    await p.close();
  });

  it("the accessibility mirror holds matrix() after set(), names the lesson, and is reachable with Tab; themes follow the page", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    const themes = ["auto", "light", "dark"];
    await mountInSandbox(page, themes.map((theme) => ({ id: theme, options: { lesson: "homogeneous", theme, persist: false } })), { wait: false });
    for (const id of ["auto", "light", "dark"]) await waitForWidget(page, `#${id}`);
    const r = await page.evaluate(() => {
      const w = document.getElementById("auto").mat4lab;
      w.set({ angle: "50deg", translation: [1 / 3, -2, 1e-7] });
      const mirror = w.element.querySelector(".mat4lab-mirror");
      const cells = [...mirror.querySelectorAll("tbody tr")].map((tr) => [...tr.querySelectorAll("td")]);
      return {
        matrix: w.matrix(),
        values: cells.map((row) => row.map((td) => td.dataset.value)),
        texts: cells.map((row) => row.map((td) => Number(td.textContent))),
        colHeaders: [...mirror.querySelectorAll("thead th")].map((th) => th.textContent),
        rowHeaders: [...mirror.querySelectorAll("tbody th")].map((th) => th.textContent),
        checks: [...mirror.querySelectorAll(".mat4lab-mirror-checks li")].map((li) => li.textContent),
        live: mirror.getAttribute("aria-live"),
        label: w.element.querySelector("canvas").getAttribute("aria-label"),
      };
    });
    assert.deepEqual(r.values, r.matrix.map((row) => row.map(String)), "the mirror's numbers are matrix()'s, exactly");
    assertClose(r.texts, r.matrix, 5e-6 * 3, "the mirror's visible text (6 significant digits)");
    assert.deepEqual(r.colHeaders, ["column 0", "column 1", "column 2", "column 3"]);
    assert.deepEqual(r.rowHeaders, ["row 0", "row 1", "row 2", "row 3"]);
    assert.ok(r.checks.some((c) => /det M = 1\.000000/.test(c)), `the checks: ${r.checks}`);
    assert.equal(r.live, null, "not a live region: the status region says the results, debounced (twin.test.mjs)");
    assert.match(r.label, /Homogeneous coordinates/, "the canvas's aria-label names the lesson");
    // Tab from the top of the page reaches the first widget's mirror, which then shows itself.
    await page.evaluate(() => {
      const start = document.createElement("button");
      start.textContent = "before the widgets";
      document.getElementById("sandbox").prepend(start);
      start.focus();
    });
    await page.keyboard.press("Tab");
    const focused = await page.evaluate(() => {
      const el = document.activeElement;
      return { mirror: el.classList.contains("mat4lab-mirror"), width: el.getBoundingClientRect().width, widget: el.parentElement.id };
    });
    assert.deepEqual({ ...focused, width: focused.width > 100 }, { mirror: true, width: true, widget: "auto" });

    // Themes: auto follows prefers-color-scheme, light and dark are forced.
    const schemes = async () => page.evaluate(() => ["auto", "light", "dark"].map((id) => document.getElementById(id).mat4lab.colorScheme));
    const until = async (want) => {
      for (let t = 0; t < 50; t++) {
        const got = await schemes();
        if (JSON.stringify(got) === JSON.stringify(want)) return got;
        await page.waitForTimeout(100);
      }
      return schemes();
    };
    await page.emulateMedia({ colorScheme: "dark" });
    assert.deepEqual(await until(["dark", "light", "dark"]), ["dark", "light", "dark"], "prefers-color-scheme: dark");
    await page.emulateMedia({ colorScheme: "light" });
    assert.deepEqual(await until(["light", "light", "dark"]), ["light", "light", "dark"], "prefers-color-scheme: light");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("a share link reproduces the view bit for bit in embed.html", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    const r = await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      el.className = "widget";
      document.getElementById("sandbox").append(el);
      const w = await mount(el, { lesson: "inverse", persist: false, panels: ["matrix", "view"] });
      w.set({ angle: 0.1 + 0.2, axis: [1 / 3, 2 / 7, 1e-5], translation: [Math.PI, -1e-300, 5e-324] });
      return { link: w.shareLink(), state: JSON.stringify(w.state()), matrix: JSON.stringify(w.matrix()) };
    });
    // The mirror's "Copy a link" button: copies it, or shows it when there is no clipboard.
    await page.context().grantPermissions(["clipboard-read", "clipboard-write"], { origin: new URL(BASE).origin });
    await page.locator(".mat4lab-copy-link").focus();
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => document.querySelector(".mat4lab-copy-link + [role=status]").textContent !== "");
    const copied = await page.evaluate(async () => {
      const status = document.querySelector(".mat4lab-copy-link + [role=status]").textContent.trim();
      return status === "Copied." ? navigator.clipboard.readText() : status;
    });
    assert.equal(copied, r.link, "the copied link");
    assert.ok(r.link.startsWith(`${BASE}embed.html?state=`), r.link);
    assert.match(new URL(r.link).searchParams.get("state"), /^[A-Za-z0-9_-]+$/, "base64url, no padding");
    const other = await browser.context.newPage();
    const otherLog = watch(other);
    await other.goto(r.link);
    await waitForWidget(other, "#mat4lab");
    const back = await other.evaluate(() => {
      const w = document.getElementById("mat4lab").mat4lab;
      return { state: JSON.stringify(w.state()), matrix: JSON.stringify(w.matrix()), messages: w.messages };
    });
    assert.deepEqual(back.messages, []);
    assert.equal(back.state, r.state, "state() round-trips exactly");
    assert.equal(back.matrix, r.matrix, "matrix() round-trips exactly");
    assert.deepEqual([...log.errors, ...otherLog.errors], [], "console errors");
    await Promise.all([page.close(), other.close()]);
  });

  it("state survives a reload unless persist is false; reset() restores the author's options; destroy() then mount() works", TIMEOUT, async () => {
    const angleOf = (page) => page.evaluate(() => document.getElementById("mat4lab").mat4lab.state().angle);
    const { page, log } = await browser.open("embed.html?lesson=axis-angle&angle=30deg&animate=false");
    await waitForWidget(page, "#mat4lab");
    await page.evaluate(() => document.getElementById("mat4lab").mat4lab.set({ angle: "50deg" }));
    await page.reload();
    await waitForWidget(page, "#mat4lab");
    assert.ok(Math.abs((await angleOf(page)) - 50 * DEG) < 1e-15, "the reload restored 50deg");
    await page.evaluate(() => document.getElementById("mat4lab").mat4lab.reset());
    assert.ok(Math.abs((await angleOf(page)) - 30 * DEG) < 1e-15, "reset() gave back 30deg");
    await page.reload();
    await waitForWidget(page, "#mat4lab");
    assert.ok(Math.abs((await angleOf(page)) - 30 * DEG) < 1e-15, "and forgot the saved state");

    // persist=false: nothing is kept.
    await page.goto(BASE + "embed.html?lesson=axis-angle&angle=30deg&animate=false&persist=false");
    await waitForWidget(page, "#mat4lab");
    await page.evaluate(() => document.getElementById("mat4lab").mat4lab.set({ angle: "50deg" }));
    await page.reload();
    await waitForWidget(page, "#mat4lab");
    assert.ok(Math.abs((await angleOf(page)) - 30 * DEG) < 1e-15, "persist=false: the reload starts from the author's options");

    // destroy(), then a new mount() on the same element.
    const again = await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const el = document.getElementById("mat4lab");
      el.mat4lab.destroy();
      const gone = !el.querySelector("canvas") && !el.mat4lab && !el.querySelector(".mat4lab-mirror");
      const w = await mount(el, { lesson: "basis", persist: false });
      return { gone, lesson: w.state().lesson, same: el.mat4lab === w, canvases: el.querySelectorAll("canvas").length };
    });
    assert.deepEqual(again, { gone: true, lesson: "basis", same: true, canvases: 1 });
    await waitForWidget(page, "#mat4lab");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("while the wasm downloads the element shows its progress in bytes, then the first frame, at the same size", TIMEOUT, async () => {
    const page = await browser.context.newPage();
    const log = watch(page);
    // A slow line (1 MB/s), so the download of the ~3.4 MB wasm takes seconds,
    // long enough to be seen even when the machine is loaded.
    const cdp = await page.context().newCDPSession(page);
    await cdp.send("Network.enable");
    await cdp.send("Network.emulateNetworkConditions", { offline: false, latency: 20, downloadThroughput: 1e6, uploadThroughput: -1 });
    await page.goto(BASE + "sandbox.html");
    const before = await page.evaluate(async () => {
      const { autoMount } = await import("./mat4lab.js");
      const el = document.createElement("div");
      el.id = "slow";
      el.dataset.mat4lab = "";
      el.dataset.lazy = "false";
      el.dataset.persist = "false";
      document.getElementById("sandbox").append(el);
      autoMount();
      const r = el.getBoundingClientRect();
      return { width: r.width, height: r.height, top: r.top };
    });
    const label = page.locator("#slow .mat4lab-loading div");
    await page.waitForFunction(() => /MB of \d+\.\d MB/.test(document.querySelector("#slow .mat4lab-loading div")?.textContent ?? ""), null, { timeout: 60_000, polling: 50 });
    const progress = await label.textContent();
    const bar = await page.evaluate(() => {
      const p = document.querySelector("#slow progress");
      return { value: p.value, max: p.max, visibility: getComputedStyle(p).visibility };
    });
    assert.match(progress, /^Loading Mat4 Lab… \d+\.\d MB of \d+\.\d MB$/);
    assert.ok(bar.max > 1e6 && bar.value > 0 && bar.value <= bar.max, `the bar: ${JSON.stringify(bar)}`);
    assert.equal(bar.visibility, "visible", "the bar shows once the download knows its size");
    await waitForWidget(page, "#slow");
    const after = await page.evaluate(() => {
      const el = document.getElementById("slow");
      const r = el.getBoundingClientRect();
      return { width: r.width, height: r.height, top: r.top, placeholder: !!el.querySelector(".mat4lab-loading") };
    });
    assert.deepEqual({ width: after.width, height: after.height }, { width: before.width, height: before.height }, "no layout jump");
    assert.equal(after.placeholder, false, "the placeholder is gone after the first frame");
    measurements.progress_label = progress;
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("the example course page: every lesson renders, one wasm download, nothing from other origins, no console errors under a strict CSP", TIMEOUT, async () => {
    const page = await browser.context.newPage();
    await page.addInitScript(countFrames);
    const log = watch(page);
    const downloads = [];
    // Requests that did not complete (a frame navigating away aborts its own).
    const cancelled = [];
    page.on("requestfailed", (r) => cancelled.push({ request: r, url: r.url(), main: r.frame() === page.mainFrame(), why: r.failure()?.errorText }));
    page.on("response", async (r) => {
      // Content-Length (the server sends it): a streamed body is not always kept by the browser.
      const length = Number(r.headers()["content-length"]);
      const bytes = Number.isFinite(length) ? length : (await r.body().catch(() => Buffer.alloc(0))).length;
      downloads.push({ request: r.request(), url: r.url(), main: r.frame() === page.mainFrame(), bytes, csp: r.headers()["content-security-policy"] });
    });
    // Bytes received per response (CDP): Chromium now and then reports a
    // request whose body was read through a JS stream (the loader's progress
    // bar) as aborted after its last byte had arrived. Seen with this test
    // server (tiny_http, keep-alive) in about 1 load of 10, never with a server
    // that closes the connection, nor without the stream; the widgets run.
    const cdp = await browser.context.newCDPSession(page);
    await cdp.send("Network.enable");
    const bodies = new Map();
    cdp.on("Network.responseReceived", (e) => {
      const length = Number(e.response.headers["Content-Length"] ?? e.response.headers["content-length"]);
      bodies.set(e.requestId, { url: e.response.url, length, bytes: 0 });
    });
    cdp.on("Network.dataReceived", (e) => {
      const body = bodies.get(e.requestId);
      if (body) body.bytes += e.dataLength;
    });
    /** Whether every byte of the response to `url` arrived. */
    const whole = (url) => [...bodies.values()].some((b) => b.url === url && Number.isFinite(b.length) && b.bytes >= b.length);
    const started = Date.now();
    await page.goto(BASE + "course.html");
    const ids = await page.evaluate(() => [...document.querySelectorAll("[data-mat4lab]")].map((el) => el.id));
    assert.equal(ids.length, 7, "one widget per lesson");
    for (const id of ids) await waitForWidget(page, `#${id}`);
    // The iframe starts, like the inline widgets, when it scrolls near the viewport.
    await page.evaluate(() => document.querySelector("iframe").scrollIntoView({ block: "center" }));
    const iframe = page.frame({ url: /embed\.html/ });
    await waitForFirstFrames(iframe);
    measurements.course_all_rendered_ms = Date.now() - started;
    const lessons = await page.evaluate((ids) => ids.map((id) => document.getElementById(id).mat4lab.state().lesson), ids);
    assert.deepEqual(lessons.sort(), ["axis-angle", "basis", "euler", "explore", "homogeneous", "inverse", "multiply"]);
    for (const id of ids) {
      const img = decodePng(await page.locator(`#${id} canvas`).screenshot());
      const s = pixelStats(img);
      assert.ok(s.std > 8 && s.colours > 64, `#${id} looks blank: luma std ${s.std.toFixed(1)}, ${s.colours} colours`);
    }
    // Everything drawn and idle: the page (and the iframe) requests no frames.
    await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
    await page.waitForTimeout(1500);
    const frames0 = [await page.evaluate(() => window.__raf), await iframe.evaluate(() => window.__raf)];
    await page.waitForTimeout(2000);
    const frames1 = [await page.evaluate(() => window.__raf), await iframe.evaluate(() => window.__raf)];
    measurements.course_idle_frames_per_s = (frames1[0] - frames0[0] + frames1[1] - frames0[1]) / 2;
    assert.deepEqual([frames1[0] - frames0[0], frames1[1] - frames0[1]], [0, 0], "idle course page: requestAnimationFrame calls in 2 s (page, iframe)");
    // The page's own requests all complete; the iframe may abort its own files (never others').
    // A request reported aborted after its whole body arrived (see `whole`) completed.
    const failed = cancelled.filter((c) => !whole(c.url));
    measurements.course_aborted_after_whole_body = cancelled.filter((c) => c.main).length - failed.filter((c) => c.main).length;
    assert.deepEqual(failed.filter((c) => c.main).map((c) => [c.url, c.why]), [], "failed requests of the page");
    for (const c of failed) assert.equal(new URL(c.url).origin, new URL(BASE).origin, `an aborted request elsewhere: ${c.url}`);
    const completed = downloads.filter((d) => !failed.some((c) => c.request === d.request));
    const wasm = completed.filter((d) => d.main && d.url.endsWith(".wasm"));
    assert.equal(wasm.length, 1, `one wasm download for the page's seven widgets: ${wasm.map((d) => d.url)}`);
    assert.match(new URL(wasm[0].url).pathname, wasmFile(GPU), `the ${GPU} build: ${wasm[0].url}`);
    // The iframe (embed.html, same origin) takes the page's compiled wasm.
    const allWasm = downloads.filter((d) => d.url.endsWith(".wasm"));
    assert.equal(allWasm.length, 1, `one wasm request on the page, iframe included: ${allWasm.map((d) => d.url)}`);
    assert.match(downloads.find((d) => d.url.endsWith("course.html"))?.csp ?? "", /script-src 'self' 'wasm-unsafe-eval'/, "the server's CSP header");
    measurements.course_bytes_main_frame = completed.filter((d) => d.main).reduce((s, d) => s + d.bytes, 0);
    measurements.course_bytes_with_iframe = completed.reduce((s, d) => s + d.bytes, 0);
    assert.deepEqual(log.foreign, [], "requests that left the origin");
    assert.deepEqual(log.errors, [], "console errors");
    await cdp.detach();
    await page.close();
  });
});
