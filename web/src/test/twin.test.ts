// The twin's pure parts: how a field's text becomes the core's value.

import assert from "node:assert/strict";
import { test } from "node:test";

import { CONTROLS } from "../generated";
import { angleText, angleValue, encode, oneValue, setAt } from "../twin";

test("an angle field: a bare number is in the unit shown, other text goes to the core as typed", () => {
  assert.equal(angleValue(" 30 ", "deg"), "30deg");
  assert.equal(angleValue("-1.5e1", "deg"), "-1.5e1deg");
  assert.equal(angleValue("0.5", "rad"), 0.5);
  assert.equal(angleValue("pi/6", "deg"), "pi/6");
  assert.equal(angleValue("30°", "rad"), "30°");
  assert.equal(angleValue("abc", "deg"), "abc", "the core names what is wrong with it");
  assert.equal(angleText(Math.PI / 6, "deg"), "30");
  assert.equal(angleText(Math.PI / 6, "rad"), "0.523599");
});

test("a component or entry takes one number; anything else names what is expected", () => {
  assert.equal(oneValue(" -0.5 "), "-0.5");
  for (const bad of ["", "  ", "1 2", "1,2", "1;2"]) assert.throws(() => oneValue(bad), /expected one number, such as 0.5/, bad);
});

test("encode: typed parts in a value become the core's text, the other numbers exactly as they were", () => {
  assert.equal(encode([0.1, "7", 1 / 3]), `0.1 7 ${1 / 3}`);
  assert.equal(encode(["50deg", 0.25, 1]), "50deg 0.25 1", "three angles");
  const m = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
  setAt(m, [0, 3], "2.5");
  assert.equal(encode(m), "1 0 0 2.5; 0 1 0 0; 0 0 1 0; 0 0 0 1");
  assert.equal(encode(0.5), 0.5);
  assert.equal(encode("30deg"), "30deg");
  const steps = [{ kind: "translate", translation: [1, 0, 0] }, { kind: "inverse", of: { kind: "axis-angle", axis: [0, 0, 1], angle: 1 } }];
  setAt(steps, [1, "of", "axis", 0], "-2");
  setAt(steps, [1, "of", "angle"], "45deg");
  assert.deepEqual(encode(steps), [
    { kind: "translate", translation: "1 0 0" },
    { kind: "inverse", of: { kind: "axis-angle", axis: "-2 0 1", angle: "45deg" } },
  ]);
});

test("the twin's controls: every lesson input and setting of the option table, none of the author's keys", () => {
  const keys = CONTROLS.map((c) => c[0]);
  for (const k of ["lesson", "axis", "angle", "translation", "m", "n", "vector", "u", "v", "a", "b", "steps", "euler", "euler_order", "theme", "angle_unit", "text_scale", "animate", "text_view"]) {
    assert.ok(keys.includes(k), k);
  }
  for (const k of ["editable", "task", "tour", "caption", "panels", "seed", "quaternion"]) assert.ok(!keys.includes(k), k);
  for (const [key, label] of CONTROLS) assert.ok(label.length > 0, key);
});
