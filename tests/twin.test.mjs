// The operable accessible twin (#34, item 4) in Chromium, for one graphics
// backend, driven through the page's accessibility tree only (Playwright's
// getByRole, never the canvas): for every lesson, every input changed through
// the twin gives the same matrix() as set(); the explore steps (add, edit,
// move, remove); the settings and the text view; the task panel; a bad value
// is marked on its field, announced, and changes nothing; the results are
// announced once the changes stop; the Tab order and the way out. The tree of
// each lesson's twin is written to tests/output/twin-<lesson>.txt.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { GPU, OUTPUT, browserForTests, mountInSandbox } from "./lib.mjs";

const TIMEOUT = { timeout: 240_000 };
const browser = browserForTests(GPU);

/** Writes the twin's accessibility tree as Playwright prints it. */
async function writeTree(name, locator) {
  await mkdir(OUTPUT, { recursive: true });
  await writeFile(join(OUTPUT, name), `${await locator.ariaSnapshot()}\n`);
}

function closeRows(actual, expected, what, tol = 1e-9) {
  assert.ok(actual && expected, `${what}: a matrix`);
  expected.forEach((row, i) => row.forEach((x, j) => assert.ok(Math.abs(actual[i][j] - x) <= tol, `${what}[${i}][${j}] = ${actual[i][j]}, expected ${x}`)));
}

/** Types `text` into the twin's field named `name` in widget `#id`, and applies it (Enter, or leaving the field with Tab). */
async function type(page, id, name, text, how = "Enter") {
  const field = page.locator(`#${id}`).getByRole("textbox", { name, exact: true });
  await field.fill(text);
  await field.press(how);
}

/** Each lesson's inputs as the twin's fields (name, text) and the same values as set() takes them. */
const LESSON_INPUTS = {
  multiply: {
    fields: [
      ...[[0, 1, "2"], [1, 0, "-1"], [0, 3, "0.5"], [2, 2, "3"]].map(([i, j, t]) => [`M, row ${i}, column ${j}`, t]),
      ...[[0, 0, "0"], [0, 1, "1"], [1, 0, "1"], [1, 1, "0"], [2, 3, "4"]].map(([i, j, t]) => [`N, row ${i}, column ${j}`, t]),
      ["Vector v, x", "2"], ["Vector v, y", "3"], ["Vector v, z", "-1"], ["Vector v, w", "0"],
    ],
    set: { m: "1 2 0 0.5; -1 1 0 0; 0 0 3 0; 0 0 0 1", n: "0 1 0 0; 1 0 0 0; 0 0 1 4; 0 0 0 1", vector: [2, 3, -1, 0] },
  },
  homogeneous: {
    fields: [["Rotation axis u, x", "1"], ["Rotation axis u, y", "2"], ["Angle α (degrees)", "75"], ["Translation t, x", "-2"], ["Translation t, z", "3.5"]],
    set: { axis: [1, 2, 1], angle: "75deg", translation: [-2, 0.5, 3.5] },
  },
  inverse: {
    fields: [["Rotation axis u, y", "1"], ["Angle α (degrees)", "pi/3"], ["Translation t, y", "-4"]],
    set: { axis: [0, 1, 1], angle: Math.PI / 3, translation: [1, -4, 0] },
  },
  basis: {
    // A part at a time: a refused text waits for the rest of its vector or pair (as the canvas's "type both").
    fields: [["Vector u, x", "0"], ["Vector u, y", "1"], ["Vector v, y", "0"], ["Vector v, z", "1"], ["Vector a, x", "1"], ["Vector a, y", "0"], ["Vector b, z", "0"], ["Vector b, y", "1"]],
    set: { u: [0, 1, 0], v: [0, 0, 1], a: [1, 0, 0], b: [0, 1, 0] },
  },
  "axis-angle": {
    fields: [["Rotation axis u, x", "1"], ["Rotation axis u, z", "-1"], ["Angle α (degrees)", "-120"]],
    set: { axis: [1, 0, -1], angle: "-120deg" },
  },
  euler: {
    fields: [["Euler angles, 1: about Z (degrees)", "50"], ["Euler angles, 2: about Y (degrees)", "-35"], ["Euler angles, 3: about X (degrees)", "0.5rad"]],
    set: { euler: ["50deg", "-35deg", 0.5] },
  },
};

describe(`the accessible twin in Chromium (${GPU})`, () => {
  it("every input of every lesson through the twin alone gives set()'s matrix(); the settings and the text view", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await mountInSandbox(page, [
      { id: "t", options: { lesson: "multiply", animate: false, persist: false } },
      { id: "ref", options: { lesson: "multiply", animate: false, persist: false } },
    ]);
    const t = page.locator("#t");
    await page.evaluate(() => {
      window.twinChanges = 0;
      document.getElementById("t").mat4lab.on("change", () => window.twinChanges++);
    });
    for (const [lesson, { fields, set }] of Object.entries(LESSON_INPUTS)) {
      // From the defaults (the lessons share keys: axis, angle, translation).
      await page.evaluate(() => document.getElementById("t").mat4lab.reset());
      await t.getByRole("combobox", { name: "Lesson", exact: true }).selectOption(lesson);
      assert.equal(await page.evaluate(() => document.getElementById("t").mat4lab.state().lesson), lesson, "the lesson, from the twin's picker");
      await writeTree(`twin-${GPU}-${lesson}.txt`, t.locator(".mat4lab-twin"));
      for (const [k, [name, text]] of fields.entries()) await type(page, "t", name, text, k % 2 ? "Tab" : "Enter");
      const r = await page.evaluate(
        ({ lesson, set }) => {
          const ref = document.getElementById("ref").mat4lab;
          ref.reset();
          ref.set({ lesson, ...set });
          const t = document.getElementById("t").mat4lab;
          return { twin: t.matrix(), ref: ref.matrix(), state: t.state() };
        },
        { lesson, set },
      );
      closeRows(r.twin, r.ref, `${lesson}: matrix() through the twin against set()`);
    }
    assert.ok((await page.evaluate(() => window.twinChanges)) >= 20, "each value applied fires \"change\", as typing in the canvas does");

    // The canvas's "Start from:" examples, as buttons of the same names (with their hint as the description).
    await t.getByRole("combobox", { name: "Lesson", exact: true }).selectOption("multiply");
    const turnThenShift = t.getByRole("button", { name: "Turn, then shift", exact: true });
    assert.equal(await turnThenShift.getAttribute("title"), "M shifts along x, N turns 90° about z");
    await turnThenShift.press("Enter");
    closeRows(await page.evaluate(() => document.getElementById("t").mat4lab.matrix()), [[0, -1, 0, 1.5], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "multiply, Turn, then shift: M N");
    await t.getByRole("combobox", { name: "Lesson", exact: true }).selectOption("basis");
    await type(page, "t", "Vector u, x", "5"); // refused (u and v no longer a pair), kept as pending
    assert.equal(await t.getByRole("textbox", { name: "Vector u, x", exact: true }).getAttribute("aria-invalid"), "true", "a refused part");
    await t.getByRole("button", { name: "x, y → z, x", exact: true }).press("Enter");
    closeRows(await page.evaluate(() => document.getElementById("t").mat4lab.matrix()), [[0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 0], [0, 0, 0, 1]], "basis, x, y → z, x");
    assert.equal(await t.getByRole("textbox", { name: "Vector u, x", exact: true }).getAttribute("aria-invalid"), null, "an example clears a refused text");

    // The explore lesson: add steps of each kind, edit them, move one, remove one.
    await t.getByRole("combobox", { name: "Lesson", exact: true }).selectOption("explore");
    const add = async (kind) => {
      await t.getByRole("combobox", { name: "Kind of the new step" }).selectOption(kind);
      await t.getByRole("button", { name: "Add step" }).press("Enter");
    };
    await add("axis-angle");
    await add("translate");
    await add("inverse");
    await add("matrix");
    await type(page, "t", "Step 1, axis, x", "1");
    await type(page, "t", "Step 1, angle (degrees)", "90");
    await type(page, "t", "Step 2, translation, y", "2");
    await type(page, "t", "Step 3, translation, z", "-1");
    await type(page, "t", "Step 4, M, row 0, column 1", "0");
    await type(page, "t", "Step 4, M, row 1, column 0", "0.25");
    await t.getByRole("button", { name: "Move Step 2 up" }).press("Enter");
    await add("basis");
    await type(page, "t", "Step 5, b, y", "1");
    await type(page, "t", "Step 5, b, z", "0");
    await type(page, "t", "Step 5, a, x", "1");
    await type(page, "t", "Step 5, a, y", "0");
    await writeTree(`twin-${GPU}-explore.txt`, t.locator(".mat4lab-twin"));
    await t.getByRole("button", { name: "Remove Step 1" }).press("Enter");
    const steps = [
      { kind: "axis-angle", axis: [1, 0, 1], angle: "90deg" },
      { kind: "inverse", of: { kind: "translate", translation: [1, 0, -1] } },
      { kind: "matrix", m: "1 0 0 0; 0.25 1 0 0; 0 0 1 0; 0 0 0 1" },
      { kind: "basis", u: [1, 0, 0], v: [0, 1, 0], a: [1, 0, 0], b: [0, 1, 0] },
    ];
    const ex = await page.evaluate((steps) => {
      const ref = document.getElementById("ref").mat4lab;
      ref.set({ lesson: "explore", steps });
      const t = document.getElementById("t").mat4lab;
      return { twin: t.matrix(), ref: ref.matrix(), kinds: t.state().steps.map((s) => s.kind), steps: [t.state().steps, ref.state().steps] };
    }, steps);
    assert.deepEqual(ex.kinds, ["axis-angle", "inverse", "matrix", "basis"], "moved up, then the first removed");
    assert.deepEqual(ex.steps[0], ex.steps[1], "the steps through the twin are set()'s");
    closeRows(ex.twin, ex.ref, "explore: the composite through the twin against set()");

    // The settings: unit, theme, text size, animate, and the text view.
    await t.getByRole("combobox", { name: "Lesson", exact: true }).selectOption("axis-angle");
    await t.getByRole("combobox", { name: "Show angles in" }).selectOption("rad");
    await type(page, "t", "Angle α (radians)", "0.25");
    await t.getByRole("combobox", { name: "Theme" }).selectOption("contrast");
    await t.getByRole("combobox", { name: "Text size" }).selectOption("1.5");
    await t.getByRole("checkbox", { name: "Animate" }).press("Space");
    await t.getByRole("checkbox", { name: "Text view" }).press("Space");
    await t.getByRole("checkbox", { name: "Text view" }).blur();
    const s = await page.evaluate(() => {
      const el = document.getElementById("t");
      const mirror = el.querySelector(".mat4lab-mirror");
      const box = mirror.getBoundingClientRect();
      const own = el.getBoundingClientRect();
      const style = getComputedStyle(mirror);
      const colors = [style.backgroundColor, style.color];
      return { state: el.mat4lab.state(), box: [box.width, box.height], own: [own.width, own.height], focus: el.contains(document.activeElement), colors };
    });
    assert.deepEqual(s.colors, ["rgb(0, 0, 0)", "rgb(255, 255, 255)"], "the text view in the contrast theme: white on black, as the canvas");
    // At once, from the option (the canvas draws the new theme a frame later).
    const colorsIn = async (theme) => {
      await t.getByRole("combobox", { name: "Theme" }).selectOption(theme);
      return page.evaluate(() => {
        const style = getComputedStyle(document.querySelector("#t .mat4lab-mirror"));
        return [style.backgroundColor, style.color];
      });
    };
    assert.deepEqual(await colorsIn("dark"), ["rgb(27, 27, 27)", "rgb(238, 238, 238)"], "the text view in the dark theme");
    assert.deepEqual(await colorsIn("light"), ["rgb(255, 255, 255)", "rgb(17, 17, 17)"], "the text view in the light theme");
    await t.getByRole("combobox", { name: "Theme" }).selectOption("contrast");
    assert.equal(s.state.angle_unit, "rad");
    assert.ok(Math.abs(s.state.angle - 0.25) < 1e-12, `angle ${s.state.angle}`);
    assert.equal(s.state.theme, "contrast");
    assert.equal(s.state.text_scale, 1.5);
    assert.equal(s.state.animate, true);
    assert.equal(s.state.text_view, true);
    assert.ok(s.box[0] >= s.own[0] - 4 && s.box[1] >= Math.min(s.own[1] - 4, 200), `the text view covers the widget, focused or not: ${s.box} in ${s.own}`);
    const about = t.getByRole("link", { name: "Third-party notices" });
    assert.match(await about.getAttribute("href"), /\/THIRD-PARTY-NOTICES\.html$/, "the About part of the Settings menu");
    await t.screenshot({ path: join(OUTPUT, `twin-text-view-${GPU}.png`) });
    await t.getByRole("checkbox", { name: "Text view" }).press("Space");
    await page.locator("body").click({ position: { x: 2, y: 2 } });
    const hidden = await page.evaluate(() => document.querySelector("#t .mat4lab-mirror").getBoundingClientRect().width);
    assert.ok(hidden <= 2, `without the text view and the focus the mirror is visually hidden (${hidden} px)`);
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("a bad value through the twin is marked and announced and changes nothing; results are announced once changes stop", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await mountInSandbox(page, [{ id: "b", options: { lesson: "axis-angle", animate: false, persist: false } }]);
    const b = page.locator("#b");
    const before = await page.evaluate(() => JSON.stringify(document.getElementById("b").mat4lab.state()));
    const cases = [
      ["Angle α (degrees)", "thirty", /angle/i],
      ["Rotation axis u, y", "1 2", /expected one number, such as 0\.5/],
      ["Rotation axis u, z", "0", null],
    ];
    // The axis 0 0 0: the core refuses it (x and y are 0 already).
    const said = [];
    for (const [name, text, want] of cases) {
      await type(page, "b", name, text);
      const r = await page.evaluate((name) => {
        const el = document.getElementById("b");
        const f = [...el.querySelectorAll(".mat4lab-twin input")].find((i) => i.getAttribute("aria-label") === name);
        const d = document.getElementById(f.getAttribute("aria-describedby") ?? "");
        return { invalid: f.getAttribute("aria-invalid"), description: d?.textContent ?? "", status: el.querySelector(".mat4lab-announce").textContent, state: JSON.stringify(el.mat4lab.state()) };
      }, name);
      assert.equal(r.invalid, "true", `${name} = ${text}: aria-invalid`);
      if (want) assert.match(r.description, want, `${name}: the description says what was expected`);
      assert.ok(r.description.trim().length > 10, `${name}: a description (${r.description})`);
      assert.match(r.status, new RegExp(`^${name.replace(/[()]/g, "\\$&")}: not applied`), `${name}: announced`);
      assert.equal(r.state, before, `${name} = ${text}: nothing changed`);
      said.push(r.description);
    }
    // Fixed: the mark goes.
    await type(page, "b", "Rotation axis u, z", "2");
    const fixed = await page.evaluate(() => {
      const el = document.getElementById("b");
      const f = [...el.querySelectorAll(".mat4lab-twin input")].find((i) => i.getAttribute("aria-label") === "Rotation axis u, z");
      return { invalid: f.getAttribute("aria-invalid"), axis: el.mat4lab.state().axis };
    });
    assert.equal(fixed.invalid, null);
    assert.deepEqual(fixed.axis, [0, 0, 2]);

    // Three quick changes: the status region says the results once, after them
    // (first the fix's own announcement, 700 ms after it, goes by).
    await page.waitForTimeout(1000);
    await page.evaluate(() => {
      const status = document.querySelector("#b .mat4lab-announce");
      window.announced = [];
      new MutationObserver(() => window.announced.push(status.textContent)).observe(status, { childList: true, characterData: true, subtree: true });
    });
    for (const a of ["10", "20", "45"]) await type(page, "b", "Angle α (degrees)", a);
    await page.waitForFunction(() => window.announced.length > 0, null, { timeout: 10_000 });
    await page.waitForTimeout(1500);
    const announced = await page.evaluate(() => window.announced);
    assert.equal(announced.length, 1, `one announcement: ${JSON.stringify(announced)}`);
    assert.match(announced[0], /^Result M: row 0: 0\.707107, -0\.707107, 0, 0;.*det M = 1\.000000/, announced[0]);
    assert.equal(await b.locator(".mat4lab-mirror").getAttribute("aria-live"), null, "the mirror itself is not a live region (it would speak every change)");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("the task panel through the twin: the blanks, Check, the hint, Show solution, Start again; a tour's steps", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await mountInSandbox(page, [
      {
        id: "k",
        options: {
          lesson: "inverse", axis: [0, 0, 1], angle: "90deg", translation: [1, 2, 0], persist: false, animate: false,
          task: { prompt: "Fill in the last column of (TM)⁻¹.", mode: "entries", of: "inverse", blanks: [[0, 3], [1, 3], [2, 3]], hints: ["Undo the shift first."], reveal: true },
        },
      },
      {
        id: "tour",
        options: { lesson: "axis-angle", persist: false, animate: false, tour: [{ caption: "A quarter turn.", set: { angle: "90deg" } }, { caption: "Now about x.", set: { axis: [1, 0, 0] } }] },
      },
    ]);
    const k = page.locator("#k");
    assert.equal(await k.getByRole("textbox", { name: "Rotation axis u, x" }).getAttribute("readonly"), "", "the lesson's inputs are read-only while the task is open");
    assert.equal(await k.getByRole("combobox", { name: "Lesson", exact: true }).isDisabled(), true, "no other lesson while a task is set");
    await page.evaluate(() => {
      window.checks = [];
      document.getElementById("k").mat4lab.on("check", (r) => window.checks.push(r));
    });
    const answer = async (col) => {
      for (const [i, x] of col.entries()) await type(page, "k", `Answer inverse, row ${i}, column 3`, String(x));
    };
    const status = () => page.evaluate(() => document.querySelector("#k .mat4lab-announce").textContent);
    // −t, unturned: the mistake the inverse task names.
    await answer([-1, -2, 0]);
    const check = k.getByRole("button", { name: "Check", exact: true });
    await check.press("Enter");
    await page.waitForFunction(() => window.checks.length === 1);
    let got = await page.evaluate(() => window.checks[0]);
    assert.equal(got.correct, false);
    assert.equal(got.mistake, "translation-not-rotated", got.message);
    assert.match(await status(), /^Check 1: .*Hint: Undo the shift first\./, "the check and its hint are said");
    assert.equal(await k.getByRole("button", { name: "Show solution" }).count(), 0, "no solution after one wrong check");
    await check.press("Enter");
    await check.press("Enter");
    await page.waitForFunction(() => window.checks.length === 3);
    await k.getByRole("button", { name: "Show solution" }).press("Enter");
    got = await page.evaluate(() => {
      const w = document.getElementById("k").mat4lab;
      return { progress: w.state().progress, table: !!w.element.querySelector(".mat4lab-mirror table") };
    });
    assert.equal(got.progress.revealed, true, "revealed");
    assert.equal(got.table, true, "the result matrix is shown once the solution is");
    await k.getByRole("button", { name: "Start again" }).press("Enter");
    await answer([-2, 1, 0]);
    await check.press("Enter");
    await page.waitForFunction(() => window.checks.length === 4);
    got = await page.evaluate(() => window.checks[3]);
    assert.equal(got.correct, true, got.message);
    assert.equal(got.attempts, 1, "Start again counted from zero");

    const tour = page.locator("#tour");
    assert.equal(await tour.getByRole("button", { name: "Previous step" }).isDisabled(), true);
    await tour.getByRole("button", { name: "Next step" }).press("Enter");
    let st = await page.evaluate(() => document.getElementById("tour").mat4lab.state());
    assert.equal(st.tour_step, 1);
    assert.deepEqual(st.axis, [1, 0, 0]);
    assert.equal(await tour.getByRole("button", { name: "Next step" }).isDisabled(), true, "the last step");
    await tour.getByRole("button", { name: "Previous step" }).press("Enter");
    st = await page.evaluate(() => document.getElementById("tour").mat4lab.state());
    assert.equal(st.tour_step, 0);
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("the twin's controls come after the first frame, not before it; a widget below the fold gets its twin too", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    const atMount = await page.evaluate(async () => {
      const { mount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      const make = (id) => {
        const el = document.createElement("div");
        el.id = id;
        el.className = "widget";
        main.append(el);
        return el;
      };
      const on = make("on");
      const gap = document.createElement("div");
      gap.style.setProperty("height", "3000px");
      main.append(gap);
      const off = make("off");
      const inputs = (el) => el.querySelectorAll(".mat4lab-twin input, .mat4lab-twin select, .mat4lab-twin button").length;
      const w = await mount(on, { lesson: "axis-angle", animate: false, persist: false });
      const first = { drawn: w.firstFrameMs !== undefined, inputs: inputs(on), mirror: !!on.querySelector(".mat4lab-mirror table") };
      await mount(off, { lesson: "axis-angle", animate: false, persist: false, lazy: false });
      return first;
    });
    // The mirror's tables are there as the widget starts; the controls wait for its first frame.
    assert.deepEqual(atMount, { drawn: false, inputs: 0, mirror: true }, "at mount(): the mirror's tables, no control yet, no frame yet");
    for (const id of ["on", "off"]) {
      await page.locator(`#${id}`).getByRole("textbox", { name: "Angle α (degrees)", exact: true }).waitFor({ state: "attached", timeout: 10_000 });
    }
    const drawn = await page.evaluate(() => document.getElementById("on").mat4lab.firstFrameMs !== undefined);
    assert.equal(drawn, true, "the twin came once the widget had drawn");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("Tab: the twin first (shown while it has the focus), every control in order, then the canvas; out both ways, no trap", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.evaluate(() => {
      const main = document.getElementById("sandbox");
      for (const id of ["before", "after"]) {
        const b = document.createElement("button");
        b.id = id;
        b.textContent = id;
        main.append(b);
      }
    });
    await mountInSandbox(page, [{ id: "w", options: { lesson: "homogeneous", animate: false, persist: false } }]);
    await page.evaluate(() => document.getElementById("sandbox").append(document.getElementById("after")));
    const where = () =>
      page.evaluate(() => {
        const a = document.activeElement;
        if (a.id === "before" || a.id === "after") return a.id;
        const mirror = a.closest(".mat4lab-mirror");
        if (mirror) {
          const r = mirror.getBoundingClientRect();
          return `twin:${a.getAttribute("aria-label") ?? a.textContent}:${r.width > 100 && r.height > 100 ? "shown" : "hidden"}`;
        }
        return a.closest("#w") ? a.tagName.toLowerCase() : `outside: ${a.tagName}`;
      });
    /** Presses `key` until the focus leaves the twin (at most 80 times); the stops, the first outside last. */
    const through = async (key) => {
      const stops = [];
      for (let i = 0; i < 80; i++) {
        await page.keyboard.press(key);
        stops.push(await where());
        if (!stops.at(-1).startsWith("twin:")) break;
      }
      return stops;
    };
    await page.focus("#before");
    const forward = await through("Tab");
    assert.equal(forward.at(-1), "canvas", `Tab ends on the canvas after the twin: ${forward.join(" | ")}`);
    const twin = forward.slice(0, -1);
    assert.ok(twin.every((w) => w.endsWith(":shown")), `the twin is shown while it has the focus: ${twin.filter((w) => !w.endsWith(":shown"))}`);
    const names = twin.map((w) => w.split(":")[1]);
    for (const want of ["Rotation axis u, x", "Angle α (degrees)", "Translation t, z", "Lesson", "Text view", "Copy a link to this view"]) {
      assert.ok(names.includes(want), `${want} is a Tab stop: ${names}`);
    }
    assert.ok(names.indexOf("Rotation axis u, x") < names.indexOf("Translation t, x"), "in the lesson's order");
    await page.keyboard.press("Escape");
    await page.keyboard.press("Tab");
    assert.equal(await where(), "after", "Escape, then Tab: out of the widget");
    await page.keyboard.press("Shift+Tab");
    assert.equal(await where(), "canvas");
    await page.keyboard.press("Escape");
    const back = await through("Shift+Tab");
    assert.equal(back.at(-1), "before", `Shift+Tab leaves through the twin: ${back.join(" | ")}`);
    assert.equal(back.length, forward.length, "the same stops both ways");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });
});
