// What the accessibility mirror says.

import assert from "node:assert/strict";
import { test } from "node:test";

import { announceText, checkText, entryText, taskLines } from "../mirror";

test("matrix entries: 6 significant digits, no trailing zeros, tiny values as 0", () => {
  assert.equal(entryText(1), "1");
  assert.equal(entryText(0.8660254037844387), "0.866025");
  assert.equal(entryText(-0.5), "-0.5");
  assert.equal(entryText(1234567), "1234570");
  assert.equal(entryText(1e-13), "0");
  assert.equal(entryText(-4.9e-13), "0");
  assert.equal(entryText(1e-12), "1e-12");
});

test("checks: a determinant by its value, the others by their residual", () => {
  assert.equal(checkText("det M", 1), "det M = 1.000000");
  assert.equal(checkText("Mᵀ M = I", 2.3e-16), "Mᵀ M = I: residual 2.3e-16");
});

test("the task section: the mode, the prompt, the last check, the attempts and the hints, as plain lines", () => {
  const task = { prompt: "<b>Fill in</b> the last column.", mode: "entries" as const, part: "inverse", attempts: 0, solved: false, message: null, hints: [] };
  assert.deepEqual(taskLines(task), [
    "Task (entries): type the entries of inverse in the answer grid.",
    "Prompt: <b>Fill in</b> the last column.",
    "Attempts: 0.",
  ]);
  const checked = { ...task, mode: "pose" as const, attempts: 2, solved: true, message: "Right.", hints: ["Undo the shift first.", "Then turn it back."] };
  assert.deepEqual(taskLines(checked), [
    "Task (pose): change the lesson's values until the model reaches the target pose.",
    "Prompt: <b>Fill in</b> the last column.",
    "Last check: Right.",
    "Attempts: 2 (solved).",
    "Hint 1: Undo the shift first.",
    "Hint 2: Then turn it back.",
  ]);
});

test("a check is announced with its number, so the same message twice is announced twice; a wrong one with the newest hint", () => {
  assert.equal(announceText({ correct: false, attempts: 1, message: "Not yet.", hints: [] }), "Check 1: Not yet.");
  assert.equal(announceText({ correct: false, attempts: 2, message: "Not yet.", hints: ["a", "b"] }), "Check 2: Not yet. Hint: b");
  assert.equal(announceText({ correct: true, attempts: 3, message: "Right.", hints: ["a", "b"] }), "Check 3: Right.");
});
