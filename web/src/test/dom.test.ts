// autoHeight(): the height of a widget whose element has none of its own.

import assert from "node:assert/strict";
import { test } from "node:test";

import { NARROW_WIDTH, autoHeight } from "../dom";

test("autoHeight: 540 side by side, at any viewport", () => {
  assert.equal(autoHeight(NARROW_WIDTH, 740), 540);
  assert.equal(autoHeight(1000, 300), 540);
  assert.equal(autoHeight(0, 740), 540);
  assert.equal(autoHeight(Number.NaN, 740), 540);
});

test("autoHeight: taller when narrow, within 760 and 90 % of the viewport, never under 540", () => {
  assert.equal(autoHeight(360, 740), 648);
  assert.equal(autoHeight(390, 844), 702);
  assert.equal(autoHeight(NARROW_WIDTH - 1, 2000), 760);
  assert.equal(autoHeight(360, 640), 576);
  assert.equal(autoHeight(360, 400), 540);
  assert.equal(autoHeight(200, 740), 540);
});
