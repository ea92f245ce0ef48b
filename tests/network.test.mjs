// The widget asks for nothing beyond its own files (issue #8), for one graphics
// backend (MAT4LAB_GPU): every request of the demo page and of the course page
// (their iframes included, every widget started by scrolling it into view) is
// recorded with page.on("request") and on("websocket"), and any URL outside the
// dev server's origin fails the test (data: and blob: URLs too: the widget
// needs none).

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { browserForTests, BASE, GPU, wasmFile } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const browser = browserForTests();

/** Opens `path`, starts every widget of the page and of its iframes, and returns every URL requested. */
async function requestsOf(path) {
  const page = await browser.context.newPage();
  const urls = [];
  const mainFrame = [];
  page.on("request", (r) => {
    urls.push(r.url());
    if (r.frame() === page.mainFrame()) mainFrame.push(r.url());
  });
  page.on("websocket", (ws) => urls.push(ws.url()));
  await page.goto(BASE + path);
  const count = await page.evaluate(() => document.querySelectorAll("[data-mat4lab], iframe").length);
  assert.ok(count > 0, `${path} has widgets`);
  for (let i = 0; i < count; i++) {
    await page.evaluate((i) => document.querySelectorAll("[data-mat4lab], iframe")[i].scrollIntoView({ block: "center" }), i);
    await page.waitForFunction(
      (i) => {
        const el = document.querySelectorAll("[data-mat4lab], iframe")[i];
        if (el.tagName === "IFRAME") {
          const inner = el.contentDocument?.querySelector(".mat4lab-host, [data-mat4lab], #mat4lab");
          return inner?.mat4lab?.firstFrameMs !== undefined || inner?.querySelector(".mat4lab-error");
        }
        return el.mat4lab?.firstFrameMs !== undefined || el.querySelector(".mat4lab-error");
      },
      i,
      { timeout: 60_000 },
    );
  }
  const failed = await page.evaluate(() => document.querySelectorAll(".mat4lab-error").length);
  assert.equal(failed, 0, `${path}: every widget started`);
  // Some use: a set() and a share link, then time for anything deferred.
  await page.evaluate(() => {
    const w = document.querySelector("[data-mat4lab]").mat4lab;
    w.shareLink();
    w.set({ lesson: w.state().lesson });
  });
  await page.waitForTimeout(1500);
  await page.close();
  return { urls, mainFrame };
}

describe(`network requests (${GPU})`, () => {
  for (const path of ["index.html", "course.html"]) {
    it(`${path} asks only the server's origin`, TIMEOUT, async () => {
      const origin = new URL(BASE).origin;
      const { urls, mainFrame } = await requestsOf(path);
      // The page's inline widgets share one download, and the same-origin
      // iframe takes the module the page compiled: one wasm for the whole page.
      const wasm = mainFrame.filter((u) => wasmFile(GPU).test(new URL(u).pathname));
      assert.equal(wasm.length, 1, `the recorder sees the page's own wasm, once: ${mainFrame.join("\n")}`);
      const allWasm = urls.filter((u) => u.endsWith(".wasm"));
      assert.deepEqual(allWasm, wasm, "the iframe downloads no wasm of its own");
      assert.ok(urls.some((u) => u.endsWith("/embed.html") || u.includes("/embed.html?")), "and the iframe's page");
      const foreign = urls.filter((u) => {
        try {
          return new URL(u).origin !== origin;
        } catch {
          return true;
        }
      });
      assert.deepEqual(foreign, [], `${path}: requests outside ${origin}`);
    });
  }
});
