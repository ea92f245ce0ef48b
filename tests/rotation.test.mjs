// Rotation forms (#32) in Chromium, for one graphics backend: `rotation()`,
// the `quaternion` and `euler_order` keys and the Euler lesson, through the
// three ways in (data-*, mount(), embed.html's query string).

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, mountInSandbox, waitForWidget, GPU } from "./lib.mjs";

const TIMEOUT = { timeout: 120_000 };
const browser = browserForTests(GPU);
const TOL = 1e-9;
const deg = (d) => (d * Math.PI) / 180;

function close(actual, expected, what, tol = TOL) {
  assert.equal(actual.length, expected.length, `${what}: length`);
  actual.forEach((v, k) => assert.ok(Math.abs(v - expected[k]) <= tol, `${what}[${k}] = ${v}, expected ${expected[k]} (± ${tol})`));
}

/** Rx, Ry, Rz by rows, and their product. */
function rot(axis, a) {
  const c = Math.cos(a), s = Math.sin(a);
  if (axis === "x") return [[1, 0, 0], [0, c, -s], [0, s, c]];
  if (axis === "y") return [[c, 0, s], [0, 1, 0], [-s, 0, c]];
  return [[c, -s, 0], [s, c, 0], [0, 0, 1]];
}
function mul(a, b) {
  return a.map((row) => b[0].map((_, j) => row.reduce((sum, v, k) => sum + v * b[k][j], 0)));
}
function block(m) {
  return [0, 1, 2].map((i) => m[i].slice(0, 3));
}
function closeRows(actual, expected, what) {
  expected.forEach((row, i) => close(actual[i], row, `${what} row ${i}`));
}

describe(`rotation forms in Chromium (${GPU})`, () => {
  it("mount(): rotation() of the axis-angle lesson, a quaternion set w first, and null for a scale", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await mountInSandbox(page, [
      { id: "aa", options: { lesson: "axis-angle", axis: [0, 0, 2], angle: "60deg", animate: false } },
      { id: "mul", options: { lesson: "multiply", m: "2 0 0 0; 0 2 0 0; 0 0 2 0; 0 0 0 1" } },
    ]);
    const r = await page.evaluate(() => {
      const aa = document.getElementById("aa").mat4lab;
      const mul = document.getElementById("mul").mat4lab;
      const before = aa.rotation();
      aa.set({ quaternion: [2 * Math.cos(Math.PI / 8), 2 * Math.sin(Math.PI / 8), 0, 0] }); // 45° about x, length 2
      const after = aa.rotation();
      const state = aa.state();
      aa.set({ euler_order: "xyz" });
      const extrinsic = aa.rotation();
      const errors = [];
      for (const bad of [{ quaternion: [0, 0, 0, 0] }, { euler_order: "XYZZ" }, { euler_order: "XXY" }]) {
        try {
          aa.set(bad);
          errors.push("accepted");
        } catch (e) {
          errors.push(e.message);
        }
      }
      try {
        mul.set({ quaternion: "1 0 0 0" });
        errors.push("accepted");
      } catch (e) {
        errors.push(e.message);
      }
      return { before, after, state, extrinsic, errors, scale: mul.rotation(), stateAfter: aa.state() };
    });
    close(r.before.axis, [0, 0, 1], "axis");
    assert.ok(Math.abs(r.before.angle - deg(60)) <= TOL);
    close(r.before.quaternion, [Math.cos(deg(30)), 0, 0, Math.sin(deg(30))], "quaternion, w first");
    assert.equal(r.before.euler.order, "ZYX");
    close(r.before.euler.angles, [deg(60), 0, 0], "ZYX angles of a turn about z");
    assert.equal(r.before.gimbal_lock, false);
    close(r.after.axis, [1, 0, 0], "the quaternion's axis");
    assert.ok(Math.abs(r.after.angle - deg(45)) <= TOL, `angle ${r.after.angle}`);
    assert.equal(r.state.quaternion, undefined, "state() reports the axis and angle, not the quaternion");
    close(r.state.axis, [1, 0, 0], "state axis");
    assert.equal(r.extrinsic.euler.order, "xyz");
    close(r.extrinsic.euler.angles, [deg(45), 0, 0], "xyz angles of a turn about x");
    assert.match(r.errors[0], /option 'quaternion': the quaternion is zero/);
    assert.match(r.errors[1], /option 'euler_order': "XYZZ" is not an Euler order/);
    assert.match(r.errors[2], /option 'euler_order': "XXY" turns about one axis twice/);
    assert.match(r.errors[3], /option 'quaternion': does not apply to the lesson multiply/);
    assert.deepEqual(r.stateAfter, { ...r.state, euler_order: "xyz" }, "bad input changed nothing");
    assert.equal(r.scale, null, "a scale is no rotation");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("data-*: the Euler lesson's matrix is the product in its order, and gimbal lock is reported", TIMEOUT, async () => {
    const { page, log } = await browser.open("sandbox.html");
    await page.evaluate(async () => {
      const main = document.getElementById("sandbox");
      main.insertAdjacentHTML(
        "beforeend",
        `<div id="e1" class="widget" data-mat4lab data-lazy="false" data-lesson="euler" data-euler="30deg 45deg 60deg" data-euler-order="XYZ"></div>
         <div id="e2" class="widget" data-mat4lab data-lazy="false" data-lesson="euler" data-euler="30deg 90deg 40deg"></div>`,
      );
      const { autoMount } = await import("./mat4lab.js");
      // Not awaited: it resolves once every widget of the page has started.
      void autoMount(main);
    });
    for (const id of ["e1", "e2"]) await waitForWidget(page, `#${id}`);
    const r = await page.evaluate(() => ["e1", "e2"].map((id) => {
      const w = document.getElementById(id).mat4lab;
      return { m: w.matrix(), rot: w.rotation(), state: w.state(), messages: w.messages };
    }));
    const [a, b, c] = [30, 45, 60].map(deg);
    closeRows(block(r[0].m), mul(mul(rot("x", a), rot("y", b)), rot("z", c)), "XYZ = Rx Ry Rz");
    assert.equal(r[0].rot.euler.order, "XYZ");
    close(r[0].rot.euler.angles, [a, b, c], "XYZ angles back");
    assert.equal(r[0].rot.gimbal_lock, false);
    assert.deepEqual(r[0].messages, []);
    // ZYX (the default) at a middle angle of 90°: locked, and the matrix still rebuilds.
    closeRows(block(r[1].m), mul(mul(rot("z", deg(30)), rot("y", deg(90))), rot("x", deg(40))), "ZYX = Rz Ry Rx");
    assert.equal(r[1].state.euler_order, "ZYX");
    assert.equal(r[1].rot.gimbal_lock, true);
    const [ra, rb, rc] = r[1].rot.euler.angles;
    closeRows(block(r[1].m), mul(mul(rot("z", ra), rot("y", rb)), rot("x", rc)), "the locked angles rebuild M");
    assert.deepEqual(log.errors, [], "console errors");
    await page.close();
  });

  it("embed.html?…: the Euler lesson from a query, a bad order named and the default kept", TIMEOUT, async () => {
    const { page } = await browser.open("embed.html?lesson=euler&euler=10deg,20deg,30deg&euler_order=zxz&quaternion=1,0,0,0");
    await waitForWidget(page, "#mat4lab");
    const r = await page.evaluate(() => {
      const w = document.getElementById("mat4lab").mat4lab;
      return { rot: w.rotation(), state: w.state(), messages: w.messages };
    });
    assert.deepEqual(r.messages, []);
    // The quaternion (no rotation) comes last and overrides the angles.
    close(r.rot.quaternion, [1, 0, 0, 0], "the identity");
    assert.equal(r.rot.euler.order, "zxz");
    assert.equal(r.rot.gimbal_lock, true, "a proper Euler order locks at a middle angle of 0");
    await page.close();
    const bad = await browser.open("embed.html?lesson=euler&euler_order=XXY&euler=1,2");
    await waitForWidget(bad.page, "#mat4lab");
    const m = await bad.page.evaluate(() => {
      const w = document.getElementById("mat4lab").mat4lab;
      return { messages: w.messages, state: w.state() };
    });
    assert.equal(m.messages.length, 2, JSON.stringify(m.messages));
    assert.match(m.messages.join("\n"), /euler_order/);
    assert.match(m.messages.join("\n"), /'euler'.*expected three angles/);
    assert.equal(m.state.euler_order, "ZYX", "the default order is kept");
    await bad.page.close();
  });
});
