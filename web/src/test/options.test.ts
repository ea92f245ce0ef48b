// The loader's own options: flag(), splitOptions(), splitQuery(), datasetOptions(), lessonTitle().

import assert from "node:assert/strict";
import { test } from "node:test";

import { LESSONS, LOADER_KEYS, type Mat4LabOptions } from "../generated";
import { LOADER_KEY_LIST, datasetOptions, flag, lessonTitle, splitOptions, splitQuery } from "../options";

const still = (): boolean => true;
const moving = (): boolean => false;

test("flag: absent is the fallback; false and the text false are false; anything else is true", () => {
  assert.equal(flag(undefined, true), true);
  assert.equal(flag(undefined, false), false);
  assert.equal(flag(false, true), false);
  assert.equal(flag("false", true), false);
  assert.equal(flag(" false ", true), false);
  assert.equal(flag(true, false), true);
  assert.equal(flag("true", false), true);
  assert.equal(flag("", false), true);
  assert.equal(flag("no", false), true);
  assert.equal(flag(0, false), true);
  assert.equal(flag(null, false), true);
});

test("the loader's keys are LOADER_KEYS' own, in order", () => {
  assert.deepEqual(LOADER_KEY_LIST, Object.keys(LOADER_KEYS));
  assert.ok(LOADER_KEY_LIST.length > 0);
});

test("splitOptions takes the loader's keys out, with LOADER_KEYS' defaults", () => {
  const given: Mat4LabOptions = { lesson: "basis", persist: "false", lazy: true, u: [1, 0, 0] };
  const split = splitOptions({ ...given }, moving);
  assert.deepEqual(split.core, { lesson: "basis", u: [1, 0, 0] });
  assert.equal(split.persist, false);
  assert.equal(split.lazy, true);
  const bare = splitOptions({}, moving);
  assert.deepEqual(bare.core, {});
  for (const key of LOADER_KEY_LIST) assert.equal(bare[key], LOADER_KEYS[key], key);
  assert.deepEqual(splitOptions(undefined, moving).core, {});
  assert.deepEqual(splitOptions(null, moving).core, {});
});

test("splitOptions does not change the caller's object", () => {
  const options = { lesson: "explore" as const, persist: false };
  splitOptions(options, still);
  assert.deepEqual(options, { lesson: "explore", persist: false });
});

test("splitOptions: reduced motion starts still unless animate is set, and is asked only then", () => {
  assert.deepEqual(splitOptions({ lesson: "axis-angle" }, still).core, { lesson: "axis-angle", animate: false });
  let asked = 0;
  const counting = (): boolean => {
    asked++;
    return true;
  };
  assert.deepEqual(splitOptions({ animate: true }, counting).core, { animate: true });
  assert.equal(asked, 0);
  assert.deepEqual(splitOptions({}, moving).core, {});
});

test("splitQuery takes the loader's keys out of a query and keeps the rest as typed", () => {
  const split = splitQuery("?lesson=inverse&persist=false&angle=30%C2%B0&lazy=true&axis=1,0,0", {}, moving);
  assert.equal(split.query, "?lesson=inverse&angle=30%C2%B0&axis=1,0,0");
  assert.equal(split.persist, false);
  assert.equal(split.lazy, true);
});

test("splitQuery: defaults are LOADER_KEYS' unless given; a key without a value is true", () => {
  const none = splitQuery("", {}, moving);
  assert.equal(none.query, "");
  for (const key of LOADER_KEY_LIST) assert.equal(none[key], LOADER_KEYS[key], key);
  assert.equal(splitQuery("?lesson=basis", { lazy: true }, moving).lazy, true);
  assert.equal(splitQuery("?lazy=false", { lazy: true }, moving).lazy, false);
  assert.equal(splitQuery("persist", {}, moving).persist, true);
  assert.equal(splitQuery("?persist=false&persist=true", {}, moving).persist, true);
});

test("splitQuery decodes keys (+ is a space) but passes the other pairs on untouched", () => {
  assert.equal(splitQuery("?%70ersist=false&a+b=1", {}, moving).persist, false);
  assert.equal(splitQuery("?%70ersist=false&a+b=1", {}, moving).query, "?a+b=1");
  // A key that does not decode is kept as typed, for the core to name.
  assert.equal(splitQuery("?%zz=1&&lesson=basis", {}, moving).query, "?%zz=1&lesson=basis");
});

test("splitQuery: reduced motion adds animate=false unless animate or state is given", () => {
  assert.equal(splitQuery("?lesson=axis-angle", {}, still).query, "?lesson=axis-angle&animate=false");
  assert.equal(splitQuery("", {}, still).query, "?animate=false");
  assert.equal(splitQuery("?animate=true", {}, still).query, "?animate=true");
  assert.equal(splitQuery("?state=eyJ9", {}, still).query, "?state=eyJ9");
  assert.equal(splitQuery("?lesson=basis", {}, moving).query, "?lesson=basis");
});

test("datasetOptions: data-angle-unit is angle_unit, data-mat4lab is not an option", () => {
  assert.deepEqual(datasetOptions({ mat4lab: "", lesson: "basis", angleUnit: "rad", angle_unit: "deg", lazy: "false" }), {
    lesson: "basis",
    angle_unit: "deg",
    lazy: "false",
  });
  assert.deepEqual(datasetOptions({ angleUnit: "rad" }), { angle_unit: "rad" });
  assert.deepEqual(datasetOptions({}), {});
});

test("lessonTitle: every lesson's title from LESSONS; an unknown id stands for itself", () => {
  assert.equal(lessonTitle("axis-angle"), "Angle and axis");
  for (const { id, title } of LESSONS) assert.equal(lessonTitle(id), title);
  assert.equal(lessonTitle("no-such-lesson"), "no-such-lesson");
});

test("splitQuery drops the page's backend choice (?mat4lab_backend=), which is not a widget option", () => {
  const got = splitQuery("?mat4lab_backend=webgl2&lesson=basis", {}, () => false);
  assert.equal(got.query, "?lesson=basis");
});
