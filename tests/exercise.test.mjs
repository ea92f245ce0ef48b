// Exercises and tours (#33) in Chromium, for one graphics backend: check()'s
// fields for every mode and every mistake id (a right answer, an equivalent
// right answer and wrong ones) through the three ways in (mount(), data-*,
// embed.html's query string); blanks; attempts and resetTask(); on("check");
// seeds across a share link; tours; the accessible mirror's task section;
// embed.html's messages to its parent (report_to); bad tasks.
//
// Few pages, for slow machines: one sandbox page of mount() widgets, one of
// data-* widgets, one with embed.html iframes (same origin: one compile), and
// exercises.html.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { BASE, GPU, browserForTests, mountInSandbox, rodrigues, waitForFirstFrames, waitForWidget } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const browser = browserForTests(GPU);
const deg = (d) => (d * Math.PI) / 180;
const ORIGIN = new URL(BASE).origin;

// Matrices by rows, computed here independently of the Rust code.
const mul = (a, b) => a.map((row) => b[0].map((_, j) => row.reduce((s, v, k) => s + v * b[k][j], 0)));
const transpose = (a) => a[0].map((_, j) => a.map((row) => row[j]));
const rz = (a) => rodrigues([0, 0, 1], a);
const parse = (text) => text.split(";").map((r) => r.trim().split(/\s+/).map(Number));
/** A 4 × 4 answer with `grid`'s entries (any shape) and null elsewhere. */
function answer(grid) {
  const rows = [0, 1, 2, 3].map(() => [null, null, null, null]);
  grid.forEach((row, i) => row.forEach((x, j) => (rows[i][j] = x)));
  return rows;
}
function closeRows(actual, expected, what, tol = 1e-9) {
  expected.forEach((row, i) => row.forEach((x, j) => assert.ok(Math.abs(actual[i][j] - x) <= tol, `${what}[${i}][${j}] = ${actual[i][j]}, expected ${x}`)));
}
/** The fields every check result has, and their types. */
function assertShape(r) {
  assert.deepEqual(Object.keys(r).sort(), ["attempts", "can_reveal", "cause", "correct", "hints", "message", "mistake", "score", "wrong"]);
  assert.equal(typeof r.correct, "boolean");
  assert.ok(r.score >= 0 && r.score <= 1, `score ${r.score}`);
  assert.ok(Number.isInteger(r.attempts) && r.attempts >= 1);
  assert.ok(Array.isArray(r.wrong) && r.wrong.every((e) => e.length === 2));
  assert.ok(r.mistake === null || typeof r.mistake === "string");
  assert.ok(typeof r.message === "string" && r.message.length > 0);
  assert.ok(Array.isArray(r.hints));
}
/** Asserts a list of checks: each `[label, result, want]`, want = {correct} and/or {mistake}. */
function assertChecks(cases) {
  for (const [label, r, want] of cases) {
    assertShape(r);
    if ("correct" in want) assert.equal(r.correct, want.correct, `${label}: correct (${r.message})`);
    if ("mistake" in want) assert.equal(r.mistake, want.mistake, `${label}: mistake (${r.message})`);
    if (want.correct) assert.equal(r.score, 1, `${label}: score`);
    if (want.correct) assert.deepEqual(r.wrong, [], `${label}: wrong`);
  }
}

/**
 * In the page: sets each answer (or options) of `tries` on widget `id`'s handle
 * `w` and checks; returns the results. (Runs in the browser.)
 */
function checkAll({ tries, key }) {
  const w = document.getElementById(key).mat4lab;
  return tries.map((t) => {
    w.set(t);
    return w.check();
  });
}

describe(`exercises and tours in Chromium (${GPU})`, () => {
  it("mount(): entries tasks (blanks, every entries mistake), attempts, resetTask(), showSolution(), on(\"check\"), bad tasks", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    const m = "1 2 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1";
    const n = "1 0 0 0; 3 1 0 0; 0 0 1 0; 0 0 0 1";
    await mountInSandbox(page, [
      {
        id: "inv",
        options: {
          lesson: "inverse", axis: [0, 0, 1], angle: "90deg", translation: [1, 2, 0], persist: false,
          task: { prompt: "Fill in the last column of (TM)⁻¹.", mode: "entries", of: "inverse", blanks: [[0, 3], [1, 3], [2, 3]],
                  hints: ["Undo the shift first.", "Then turn it back: −Mᵀ t."], reveal: true },
        },
      },
      { id: "mul", options: { lesson: "multiply", m, n, persist: false, task: { prompt: "Compute M N.", mode: "entries", of: "MN" } } },
      { id: "aa", options: { lesson: "axis-angle", axis: [0, 0, 1], angle: "30deg", animate: false, persist: false, task: { prompt: "Write M.", mode: "entries" } } },
    ]);

    // The inverse's last column: −Mᵀ t with M = Rz(90°), t = (1, 2, 0) is (−2, 1, 0).
    const inv = await page.evaluate(() => {
      const w = document.getElementById("inv").mat4lab;
      const heard = [];
      w.on("check", (result, state) => heard.push({ result, attempts: state.progress?.attempts }));
      const changes = [];
      w.on("change", (s) => changes.push(s));
      const col = (a, b, c) => [[null, null, null, a], [null, null, null, b], [null, null, null, c], [null, null, null, null]];
      const out = {};
      out.empty = w.check();
      w.set({ answer: col(-1, -2, 0) });
      out.minusT = w.check();
      w.set({ answer: col(5, 1, 0) });
      out.other = w.check();
      w.set({ answer: [[99, null, null, -2], [null, null, null, 1], [null, null, null, 0], [null, null, null, null]] });
      out.right = w.check();
      w.set({ answer: col(-2 + 4e-4, "1", -0) });
      out.near = w.check();
      out.matrix = w.matrix();
      out.progress = w.state().progress;
      w.resetTask();
      out.afterReset = w.state();
      out.again = w.check();
      return new Promise((resolve) => queueMicrotask(() => resolve({ ...out, heard, changes: changes.length })));
    });
    assertChecks([
      ["unfilled", inv.empty, { correct: false, mistake: null }],
      ["−t", inv.minusT, { correct: false, mistake: "translation-not-rotated" }],
      ["another wrong column", inv.other, { correct: false, mistake: null }],
      ["right, junk outside the blanks", inv.right, { correct: true, mistake: null }],
      ["right within the tolerance, typed as text", inv.near, { correct: true }],
    ]);
    assert.deepEqual(inv.empty.wrong, [[0, 3], [1, 3], [2, 3]]);
    assert.equal(inv.empty.score, 0);
    assert.deepEqual(inv.empty.hints, ["Undo the shift first."]);
    assert.deepEqual(inv.minusT.wrong, [[0, 3], [1, 3]]);
    assert.ok(Math.abs(inv.minusT.score - 1 / 3) < 1e-12, `score ${inv.minusT.score}`);
    assert.equal(inv.minusT.hints.length, 2);
    assert.deepEqual(inv.other.wrong, [[0, 3]]);
    assert.equal(inv.other.can_reveal, true, "three wrong checks with reveal offer the solution");
    assert.deepEqual([1, 2, 3, 4, 5].map((k) => [inv.empty, inv.minusT, inv.other, inv.right, inv.near][k - 1].attempts), [1, 2, 3, 4, 5]);
    closeRows(inv.matrix.map((r) => [r[3]]), [[-2], [1], [0], [1]], "matrix()'s last column");
    assert.deepEqual(inv.progress, { attempts: 5, wrong: 3, solved: true, revealed: false });
    assert.equal(inv.afterReset.progress?.attempts ?? 0, 0, "resetTask(): no attempts in the state");
    assert.ok((inv.afterReset.answer ?? []).flat().every((x) => x === null), "resetTask(): an empty answer");
    assert.equal(inv.again.attempts, 1, "the attempts start again after resetTask()");
    assert.deepEqual(inv.heard.map((h) => h.result.attempts), [1, 2, 3, 4, 5, 1], "on(\"check\") after every check()");
    assert.deepEqual(inv.heard.map((h) => h.attempts), [1, 2, 3, 4, 5, 1], "with the state after it");
    assert.deepEqual(inv.heard[1].result, inv.minusT, "with check()'s result");
    assert.equal(inv.changes, 0, "check() and resetTask() fire no change");

    // showSolution(): refused before three wrong checks, then fills the blanks.
    const sol = await page.evaluate(() => {
      const w = document.getElementById("inv").mat4lab;
      let early;
      try {
        w.showSolution();
        early = "accepted";
      } catch (e) {
        early = e.message;
      }
      w.check();
      w.check();
      const third = w.check();
      w.showSolution();
      return { early, third, answer: w.state().answer, after: w.check() };
    });
    assert.match(sol.early, /task/);
    assert.equal(sol.third.can_reveal, true);
    closeRows(sol.answer.slice(0, 3).map((r) => [r[3]]), [[-2], [1], [0]], "the solution's blanks");
    assert.equal(sol.after.correct, true);

    // Multiply: NM is the order mistake, (MN)ᵀ the transpose.
    const M = parse(m), N = parse(n);
    const MN = mul(M, N), NM = mul(N, M);
    const off = MN.map((r) => [...r]);
    off[2][2] = 4;
    const mulChecks = await page.evaluate(checkAll, {
      key: "mul",
      tries: [{ answer: NM }, { answer: transpose(MN) }, { answer: off }, { answer: MN }, { answer: MN.map((r) => r.map((x) => String(x + 2e-4))) }],
    });
    assertChecks([
      ["N M", mulChecks[0], { correct: false, mistake: "order" }],
      ["(M N)ᵀ", mulChecks[1], { correct: false, mistake: "transposed" }],
      ["one entry off", mulChecks[2], { correct: false, mistake: null }],
      ["M N", mulChecks[3], { correct: true, mistake: null }],
      ["M N within the tolerance, as text", mulChecks[4], { correct: true }],
    ]);
    assert.deepEqual(mulChecks[2].wrong, [[2, 2]]);
    assert.ok(Math.abs(mulChecks[2].score - 15 / 16) < 1e-12);

    // Axis-angle, entries: Rz(−30°), Rz(30 rad), then right and the angle plus 360°.
    const aaChecks = await page.evaluate(checkAll, {
      key: "aa",
      tries: [{ answer: rz(deg(-30)) }, { answer: rz(30) }, { answer: transpose(rz(deg(60))) }, { answer: rz(deg(30)) }, { answer: rz(deg(390)) }],
    });
    assertChecks([
      ["−30°", aaChecks[0], { correct: false, mistake: "opposite-angle" }],
      ["30 rad", aaChecks[1], { correct: false, mistake: "degrees-as-radians" }],
      ["another angle", aaChecks[2], { correct: false, mistake: null }],
      ["30°", aaChecks[3], { correct: true }],
      ["390°", aaChecks[4], { correct: true }],
    ]);

    // Bad tasks: set() throws naming the key and changes nothing.
    const bad = await page.evaluate(() => {
      const w = document.getElementById("mul").mat4lab;
      const before = w.state();
      const errors = [];
      for (const options of [
        { task: { prompt: "p", mode: "guess" } },
        { task: { prompt: "p", mode: "entries", blanks: [[4, 0]] } },
        { task: { prompt: "p", mode: "entries", tolerance: 0 } },
        { task: { prompt: "p", mode: "entries", of: "inverse" } },
        { task: { prompt: "p", mode: "entries", random: { m: [] } } },
        { task: { prompt: "p", mode: "pose", target: [{ kind: "shear" }] } },
        { task: "{\"prompt\": " },
        { report_to: "*" },
        { tour_step: 2 },
      ]) {
        try {
          w.set(options);
          errors.push(["accepted", options]);
        } catch (e) {
          errors.push([e instanceof Error, e.message]);
        }
      }
      let noTask;
      const plain = document.getElementById("aa").mat4lab;
      plain.set({ task: null });
      try {
        plain.check();
        noTask = "accepted";
      } catch (e) {
        noTask = e.message;
      }
      return { errors, same: JSON.stringify(before) === JSON.stringify(w.state()), noTask };
    });
    const keys = ["task", "task", "task", "task", "task", "task", "task", "report_to", "tour_step"];
    bad.errors.forEach(([isError, message], k) => {
      assert.equal(isError, true, `case ${k}: ${message}`);
      assert.match(message, new RegExp(`option '${keys[k]}'`), `case ${k}`);
    });
    assert.equal(bad.same, true, "state() is identical after the bad set()s");
    assert.match(bad.noTask, /option 'task'/, "check() without a task names task");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("data-*: pose tasks (opposite angle, degrees as radians, order), a caption and the mirror's task, a bad data-task, seeds", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.evaluate(async () => {
      const main = document.getElementById("sandbox");
      main.insertAdjacentHTML(
        "beforeend",
        `<div id="pa" class="widget" data-mat4lab data-lazy="false" data-persist="false" data-lesson="axis-angle" data-animate="false"
              data-caption="<b>Look at column 1</b>"
              data-task='{"prompt": "Turn the F a quarter turn about y.", "mode": "pose", "hints": ["The axis is y."],
                          "target": [{"kind": "axis-angle", "axis": "0 1 0", "angle": "90deg"}]}'></div>
         <div id="pe" class="widget" data-mat4lab data-lazy="false" data-persist="false" data-lesson="explore"
              data-steps='[{"kind": "translate", "translation": "0 1 0"}]'
              data-task='{"prompt": "Turn, then shift.", "mode": "pose",
                          "target": [{"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"}, {"kind": "translate", "translation": "2 0 0"}]}'></div>
         <div id="bad" class="widget" data-mat4lab data-lazy="false" data-persist="false" data-lesson="inverse" data-task='{"prompt": "oops", '></div>
         <div id="s1" class="widget" data-mat4lab data-lazy="false" data-persist="false" data-lesson="axis-angle" data-seed="7" data-animate="false"
              data-task='{"prompt": "Write M.", "mode": "entries", "random": {"angle": {"from": "10deg", "to": "80deg", "step": "10deg"}, "axis": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}'></div>
         <div id="s2" class="widget" data-mat4lab data-lazy="false" data-persist="false" data-lesson="axis-angle" data-seed="7" data-animate="false"
              data-task='{"prompt": "Write M.", "mode": "entries", "random": {"angle": {"from": "10deg", "to": "80deg", "step": "10deg"}, "axis": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}'></div>`,
      );
      const { autoMount } = await import("./mat4lab.js");
      void autoMount(main);
    });
    for (const id of ["pa", "pe", "bad", "s1", "s2"]) await waitForWidget(page, `#${id}`);

    // Axis-angle, pose: the start, −90°, 90 (radians), then right and two equivalents.
    const pa = await page.evaluate(() => {
      const w = document.getElementById("pa").mat4lab;
      const mirror = w.element.querySelector(".mat4lab-mirror");
      const announcer = w.element.querySelector(".mat4lab-announce");
      let announcements = 0;
      new MutationObserver((records) => (announcements += records.length)).observe(announcer, { childList: true });
      const text = () => ({
        look: mirror.querySelector(".mat4lab-mirror-text")?.textContent,
        bold: mirror.querySelectorAll("b").length,
        task: [...mirror.querySelectorAll(".mat4lab-mirror-task p")].map((p) => p.textContent),
        taskLive: mirror.querySelector(".mat4lab-mirror-task")?.getAttribute("aria-live"),
        announced: announcer.textContent,
        role: announcer.getAttribute("role"),
        live: announcer.getAttribute("aria-live"),
      });
      const before = text();
      const results = [];
      results.push(w.check());
      for (const t of [{ axis: "0 1 0", angle: "-90deg" }, { angle: 90 }, { angle: "90deg" }, { axis: "0 -1 0", angle: "-90deg" }, { axis: "0 2 0", angle: "450deg" }]) {
        w.set(t);
        results.push(w.check());
      }
      return new Promise((resolve) =>
        setTimeout(() => {
          const after = text();
          const counted = announcements;
          // set() and frames announce nothing.
          w.set({ angle: "10deg" });
          setTimeout(() => resolve({ results, before, after, counted, later: announcements }), 300);
        }, 50),
      );
    });
    assertChecks([
      ["the start", pa.results[0], { correct: false, mistake: null }],
      ["−90°", pa.results[1], { correct: false, mistake: "opposite-angle" }],
      ["90 rad", pa.results[2], { correct: false, mistake: "degrees-as-radians" }],
      ["90°", pa.results[3], { correct: true }],
      ["−y, −90°", pa.results[4], { correct: true }],
      ["2y, 450°", pa.results[5], { correct: true }],
    ]);
    assert.equal(pa.before.look, "<b>Look at column 1</b>", "the caption is the mirror's text, as text");
    assert.equal(pa.before.bold, 0, "never markup");
    assert.equal(pa.before.task[1], "Prompt: Turn the F a quarter turn about y.");
    assert.match(pa.before.task[0], /^Task \(pose\)/);
    assert.equal(pa.after.task.find((l) => l.startsWith("Attempts")), "Attempts: 6 (solved).");
    assert.equal(pa.after.task.find((l) => l.startsWith("Last check")), `Last check: ${pa.results[5].message}`);
    assert.ok(pa.after.task.includes("Hint 1: The axis is y."), JSON.stringify(pa.after.task));
    assert.deepEqual([pa.before.role, pa.before.live, pa.before.taskLive], ["status", "polite", "off"]);
    assert.equal(pa.after.announced, `Check 6: ${pa.results[5].message}`);
    assert.equal(pa.counted, 6, "announced once per check");
    assert.equal(pa.later, 6, "not again after set() and frames");

    // Explore, pose: the steps the other way round, then right, and the composite as one matrix step.
    const T = [[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
    const composite = mul(T, rz(deg(90)));
    closeRows(composite, [[0, -1, 0, 2], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "T R", 1e-12);
    const pe = await page.evaluate(checkAll, {
      key: "pe",
      tries: [
        { steps: [{ kind: "translate", translation: [2, 0, 0] }, { kind: "axis-angle", axis: [0, 0, 1], angle: "90deg" }] },
        { steps: [{ kind: "translate", translation: [0, 2, 0] }] },
        { steps: [{ kind: "axis-angle", axis: [0, 0, 1], angle: "90deg" }, { kind: "translate", translation: [2, 0, 0] }] },
        { steps: [{ kind: "matrix", m: composite }] },
      ],
    });
    assertChecks([
      ["shift, then turn", pe[0], { correct: false, mistake: "order" }],
      ["a shift", pe[1], { correct: false, mistake: null }],
      ["turn, then shift", pe[2], { correct: true }],
      ["the composite as one matrix", pe[3], { correct: true }],
    ]);

    // A bad data-task: the widget starts without it and shows the message.
    const bad = await page.evaluate(() => {
      const w = document.getElementById("bad").mat4lab;
      let check;
      try {
        w.check();
        check = "accepted";
      } catch (e) {
        check = e.message;
      }
      return { state: w.state(), messages: w.messages, shown: w.element.querySelector(".mat4lab-messages")?.textContent ?? "", check };
    });
    assert.equal(bad.state.task, undefined, "no task");
    assert.equal(bad.messages.length, 1, JSON.stringify(bad.messages));
    assert.match(bad.messages[0], /option 'task'/);
    assert.match(bad.shown, /option 'task'/, "the message is in the widget's element");
    assert.match(bad.check, /option 'task'/);

    // data-seed: the same problem twice.
    const seeds = await page.evaluate(() => ["s1", "s2"].map((id) => ({ state: document.getElementById(id).mat4lab.state(), m: document.getElementById(id).mat4lab.matrix() })));
    assert.equal(seeds[0].state.seed, 7);
    assert.deepEqual(seeds[0].state, seeds[1].state, "the same seed draws the same values");
    assert.deepEqual(seeds[0].m, seeds[1].m);
    const angle = seeds[0].state.angle;
    assert.ok([10, 20, 30, 40, 50, 60, 70, 80].some((d) => Math.abs(deg(d) - angle) < 1e-12), `drawn angle ${angle}`);
    closeRows(seeds[0].m, rodrigues(seeds[0].state.axis, angle), "M of the drawn axis and angle");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("embed.html?…: query tasks (transposed, −Mᵀt, the Euler lesson's angles), seeds across a share link, tours, report_to", TIMEOUT, async () => {
    const q = (o) => "embed.html?" + Object.entries(o).map(([k, v]) => `${k}=${encodeURIComponent(typeof v === "string" ? v : JSON.stringify(v))}`).join("&");
    const frames = {
      hom: q({ lesson: "homogeneous", axis: "0 0 1", angle: "90deg", translation: "1 2 0", persist: "false", lazy: "false", report_to: "https://lms.example.edu",
               task: { prompt: "Write T M.", mode: "entries", of: "TM" } }),
      mt: q({ lesson: "inverse", axis: "0 0 1", angle: "90deg", translation: "1 2 0", persist: "false", lazy: "false",
              task: { prompt: "−Mᵀ t?", mode: "entries", of: "-Mt t" } }),
      eu: q({ lesson: "euler", persist: "false", lazy: "false", report_to: ORIGIN,
              task: { prompt: "A quarter turn about x.", mode: "pose", target: [{ kind: "axis-angle", axis: "1 0 0", angle: "90deg" }] } }),
      rnd: q({ lesson: "axis-angle", persist: "false", lazy: "false", animate: "false",
               task: { prompt: "Write M.", mode: "entries", random: { angle: { from: "5deg", to: "175deg", step: "5deg" }, axis: [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]] } } }),
      tour: q({ lesson: "axis-angle", axis: "1 0 0", persist: "false", lazy: "false", animate: "false",
                tour: [{ caption: "A quarter turn.", set: { angle: "90deg" } }, { caption: "Now about y.", set: { axis: "0 1 0" } }, { caption: "Multiply.", set: { lesson: "multiply" } }] }),
    };
    // Every message any frame posts to this page.
    const record = () => {
      window.__messages = [];
      window.addEventListener("message", (e) => window.__messages.push({ origin: e.origin, data: e.data, frame: [...document.querySelectorAll("iframe")].findIndex((f) => f.contentWindow === e.source) }));
    };
    const { page } = await browser.open("sandbox.html", { init: record });
    await page.evaluate(async (frames) => {
      await import("./mat4lab.js"); // the frames take this page's compiled wasm
      const main = document.getElementById("sandbox");
      for (const [id, src] of Object.entries(frames)) {
        const f = document.createElement("iframe");
        f.id = id;
        f.src = src;
        f.style.setProperty("width", "700px");
        f.style.setProperty("height", "420px");
        main.append(f);
      }
    }, frames);
    const frame = {};
    for (const id of Object.keys(frames)) {
      await page.evaluate((id) => document.getElementById(id).scrollIntoView(), id);
      frame[id] = await (await page.locator(`#${id}`).elementHandle()).contentFrame();
      await waitForFirstFrames(frame[id]);
    }
    const inFrame = (id, fn, arg) => frame[id].evaluate(fn, arg);
    const widget = "mat4lab";

    // Homogeneous TM: its transpose, another wrong matrix, right and right within the tolerance.
    const TM = rz(deg(90)).map((r, i) => r.map((x, j) => (j === 3 && i < 3 ? [1, 2, 0][i] : x)));
    const hom = await inFrame("hom", checkAll, { key: widget, tries: [{ answer: transpose(TM) }, { answer: rz(deg(90)) }, { answer: TM }, { answer: TM.map((r) => r.map((x) => x - 3e-4)) }] });
    assertChecks([
      ["(TM)ᵀ", hom[0], { correct: false, mistake: "transposed" }],
      ["M without T", hom[1], { correct: false }],
      ["TM", hom[2], { correct: true }],
      ["TM within the tolerance", hom[3], { correct: true }],
    ]);
    assert.notEqual(hom[1].mistake, "transposed");

    // −Mᵀ t = (−2, 1, 0): −t, (2, −1, 0), then right twice.
    const mt = await inFrame("mt", checkAll, {
      key: widget,
      tries: [{ answer: answer([[-1], [-2], [0]]) }, { answer: answer([[2], [-1], [0]]) }, { answer: answer([[-2], [1], [0]]) }, { answer: answer([["-2.0002"], ["1"], ["0"]]) }],
    });
    assertChecks([
      ["−t", mt[0], { correct: false, mistake: "translation-not-rotated" }],
      ["Mᵀ t", mt[1], { correct: false }],
      ["−Mᵀ t", mt[2], { correct: true }],
      ["−Mᵀ t as text", mt[3], { correct: true }],
    ]);

    // Euler (ZYX), pose: Rx(−90°), Rx(90 rad), then right and Rz(180°) Ry(180°) Rx(−90°).
    const eu = await inFrame("eu", checkAll, {
      key: widget,
      tries: [{ euler: "0 0 -90deg" }, { euler: [0, 0, 90] }, { euler: "0deg 0deg 90deg" }, { euler: "180deg 180deg -90deg" }],
    });
    assertChecks([
      ["−90°", eu[0], { correct: false, mistake: "opposite-angle" }],
      ["90 rad", eu[1], { correct: false, mistake: "degrees-as-radians" }],
      ["90° about x", eu[2], { correct: true }],
      ["180° 180° −90°", eu[3], { correct: true }],
    ]);

    // A task that draws without a seed gets one; its share link is the same problem.
    const rnd = await inFrame("rnd", () => {
      const w = document.getElementById("mat4lab").mat4lab;
      const state = w.state();
      w.reset();
      return { state, link: w.shareLink(), m: w.matrix(), afterReset: w.state() };
    });
    assert.ok(Number.isInteger(rnd.state.seed) && rnd.state.seed >= 0 && rnd.state.seed < 2 ** 53, `seed ${rnd.state.seed}`);
    assert.deepEqual(rnd.afterReset, rnd.state, "reset(): the same problem (the seed is kept)");
    const shared = await browser.open(new URL(rnd.link).pathname.slice(new URL(BASE).pathname.length) + new URL(rnd.link).search);
    await waitForWidget(shared.page, "#mat4lab");
    const back = await shared.page.evaluate(() => ({ state: document.getElementById("mat4lab").mat4lab.state(), m: document.getElementById("mat4lab").mat4lab.matrix() }));
    await shared.page.close();
    assert.deepEqual(back.state, rnd.state, "the share link's state: the same seed and drawn values");
    assert.deepEqual(back.m, rnd.m, "and the same matrix, bit for bit");

    // Tours: set({tour_step}) applies the step on the author's options; state() has it.
    const tour = await inFrame("tour", () => {
      const w = document.getElementById("mat4lab").mat4lab;
      const caption = () => w.element.querySelector(".mat4lab-mirror-text")?.textContent;
      const steps = [];
      for (const k of [0, 1, 2, 0]) {
        w.set({ tour_step: k });
        const s = w.state();
        steps.push({ step: s.tour_step, lesson: s.lesson, axis: s.axis, angle: s.angle, m: w.matrix(), caption: caption(), tour: w.element.querySelector(".mat4lab-mirror-tour")?.textContent });
      }
      const before = w.state();
      let error;
      try {
        w.set({ tour_step: 3 });
      } catch (e) {
        error = e.message;
      }
      return { steps, error, same: JSON.stringify(before) === JSON.stringify(w.state()) };
    });
    assert.deepEqual(tour.steps.map((s) => s.step), [0, 1, 2, 0]);
    assert.deepEqual(tour.steps.map((s) => s.caption), ["A quarter turn.", "Now about y.", "Multiply.", "A quarter turn."]);
    assert.deepEqual(tour.steps.map((s) => s.tour), ["Tour: step 1 of 3.", "Tour: step 2 of 3.", "Tour: step 3 of 3.", "Tour: step 1 of 3."]);
    closeRows(tour.steps[0].m, rodrigues([1, 0, 0], deg(90)), "step 0: 90° about x");
    closeRows(tour.steps[1].m, rodrigues([0, 1, 0], deg(30)), "step 1: about y at the author's angle (30°)");
    assert.equal(tour.steps[2].lesson, "multiply");
    assert.deepEqual(tour.steps[3].m, tour.steps[0].m, "back to step 0");
    assert.match(tour.error, /option 'tour_step'/);
    assert.equal(tour.same, true, "a bad tour_step changes nothing");

    // The messages: only the frame with report_to = this page's origin posts, one ready and one per check.
    await page.waitForTimeout(300);
    const messages = await page.evaluate(() => window.__messages);
    const ids = Object.keys(frames);
    const euIndex = ids.indexOf("eu");
    assert.deepEqual(
      messages.map((m) => [m.frame, m.origin, m.data.source, m.data.type]),
      [[euIndex, ORIGIN, "mat4lab", "ready"], ...eu.map(() => [euIndex, ORIGIN, "mat4lab", "check"])],
      "one ready and one check per check, from the report_to frame only (not from report_to elsewhere, nor without it)",
    );
    messages.slice(1).forEach((m, k) => {
      assert.deepEqual(m.data.result, eu[k], `check message ${k}: the result`);
      assert.equal(m.data.state.lesson, "euler");
      assert.equal(m.data.state.report_to, ORIGIN);
      assert.equal(m.data.state.progress.attempts, k + 1);
    });
    await page.close();
  });

  it("exercises.html: the LMS-like page logs each frame's ready and every check, with the result", TIMEOUT, async () => {
    const { page, log } = await browser.open("exercises.html");
    const slots = await page.evaluate(() => [...document.querySelectorAll("[data-exercise]")].map((s) => s.id));
    assert.ok(slots.length >= 2);
    const frames = [];
    for (const id of slots) {
      await page.evaluate((id) => document.getElementById(id).scrollIntoView(), id);
      const handle = await page.locator(`#${id} iframe`).elementHandle();
      const f = await handle.contentFrame();
      await waitForFirstFrames(f);
      frames.push(f);
    }
    await page.waitForFunction((n) => document.querySelectorAll("#gradebook tr[data-type=ready]").length === n, slots.length);
    // Two checks in the first exercise (the inverse's last column): −t, then right.
    const results = await frames[0].evaluate(() => {
      const w = document.getElementById("mat4lab").mat4lab;
      const col = (a, b, c) => [[null, null, null, a], [null, null, null, b], [null, null, null, c], [null, null, null, null]];
      w.set({ answer: col(-1, -2, 0) });
      const first = w.check();
      w.set({ answer: col(-2, 1, 0) });
      return [first, w.check()];
    });
    assert.equal(results[0].mistake, "translation-not-rotated");
    assert.equal(results[1].correct, true);
    await page.waitForFunction(() => document.querySelectorAll("#gradebook tr[data-type=check]").length === 2);
    await page.waitForTimeout(300);
    const rows = await page.evaluate(() => [...document.querySelectorAll("#gradebook tr")].map((tr) => [tr.dataset.type, ...[...tr.cells].map((td) => td.textContent)]));
    assert.deepEqual(rows.filter((r) => r[0] === "ready").map((r) => r[2]).sort(), [...slots].sort(), "one ready per frame");
    const checks = rows.filter((r) => r[0] === "check");
    assert.deepEqual(checks.map((r) => [r[2], r[4], r[6], r[7], r[8]]), [
      [slots[0], "false", "1", "translation-not-rotated", results[0].message],
      [slots[0], "true", "2", "", results[1].message],
    ]);
    assert.deepEqual(log.foreign, [], "requests that left the origin");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });
});
