// What the accessibility mirror says.

import assert from "node:assert/strict";
import { test } from "node:test";

import { checkText, entryText } from "../mirror";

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
