// The packaged widget as authors get it (`cargo xtask package`): a Vite
// production build of tests/vite-app/ with the packed tgz installed, and the
// zip unpacked under a course subpath beside tests/plain-page/index.html. Each
// draws its first frame on the backend asked for and answers matrix() with
// Rodrigues' matrix for 30° about z.
//
// Run by the package step of `cargo xtask test`, which makes what it tests:
// MAT4LAB_VITE_OUT (the Vite build's output), MAT4LAB_ZIP_SITE (a site root
// with the zip under /courses/cg/week3/). Each is served here by a small
// static server with serve.rs's headers (the strict CSP included).

import { after, describe, it } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { readFile, readdir } from "node:fs/promises";
import { extname, join, normalize, sep } from "node:path";
import { browserForTests, watch, waitForWidget, GPU, decodePng, pixelStats, rodrigues, CONTENT_TYPES } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const CSP =
  "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; " +
  "style-src 'self'; img-src 'self' blob: data:; frame-src 'self'; object-src 'none'";
const TYPES = CONTENT_TYPES;

function required(name) {
  const value = process.env[name];
  assert.ok(value, `${name} is not set: run this file through \`cargo xtask test\` (its package step makes what it tests)`);
  return value;
}

const browser = browserForTests();

/** Serves the folder `root` on 127.0.0.1 (a free port); stopped after the tests. */
async function serve(root) {
  const requests = [];
  const missing = [];
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, "http://x").pathname);
    requests.push(path);
    let rel = normalize(path.slice(1));
    if (rel === "." || rel.endsWith(sep) || rel === "") rel = join(rel, "index.html");
    let body;
    try {
      if (rel.startsWith("..")) throw new Error("outside");
      body = await readFile(join(root, rel));
    } catch {
      missing.push(path);
      res.writeHead(404, { "Content-Type": "text/plain" });
      res.end("404 not found");
      return;
    }
    const type = TYPES[extname(rel)] ?? "application/octet-stream";
    res.writeHead(200, {
      "Content-Type": type,
      "Content-Length": body.length,
      "Cache-Control": "no-store",
      "X-Content-Type-Options": "nosniff",
      ...(type.startsWith("text/html") ? { "Content-Security-Policy": CSP } : {}),
    });
    res.end(body);
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  after(
    () =>
      new Promise((resolve) => {
        server.closeAllConnections();
        server.close(resolve);
      }),
  );
  return { origin: `http://127.0.0.1:${server.address().port}`, requests, missing };
}

/** Opens `url`; `#mat4lab` draws (not blank) on GPU and answers Rodrigues' 30° about z. */
async function assertWidgetWorks(site, path) {
  const url = site.origin + path;
  const page = await browser.context.newPage();
  const log = watch(page);
  // watch() judges origins against MAT4LAB_URL; these servers are others.
  const foreign = [];
  page.on("request", (r) => {
    const u = r.url();
    if (!u.startsWith(`${site.origin}/`) && !u.startsWith("data:") && !u.startsWith("blob:")) foreign.push(u);
  });
  await page.goto(url);
  try {
    await waitForWidget(page, "#mat4lab", 90_000);
  } catch (e) {
    throw new Error(`#mat4lab neither started nor failed at ${url}:\n${log.all.join("\n")}`, { cause: e });
  }
  const got = await page.evaluate(() => {
    const el = document.getElementById("mat4lab");
    return {
      error: el.querySelector(".mat4lab-error")?.textContent ?? null,
      firstFrameMs: el.mat4lab?.firstFrameMs,
      backend: el.mat4lab?.backend,
      matrix: el.mat4lab?.matrix(),
    };
  });
  assert.equal(got.error, null, `no error in the widget:\n${log.all.join("\n")}`);
  assert.equal(typeof got.firstFrameMs, "number", "the first frame was drawn");
  assert.equal(got.backend, GPU, "drawn on the backend asked for");
  const want = rodrigues([0, 0, 1], Math.PI / 6);
  for (let i = 0; i < 4; i++) {
    for (let j = 0; j < 4; j++) {
      assert.ok(Math.abs(got.matrix[i][j] - want[i][j]) < 1e-9, `M_${i}${j}: ${got.matrix[i][j]} vs ${want[i][j]}`);
    }
  }
  const stats = pixelStats(decodePng(await page.locator("#mat4lab canvas.mat4lab-canvas").screenshot()));
  assert.ok(stats.std > 10 && stats.colours > 50, `it draws (luma std ${stats.std.toFixed(1)}, ${stats.colours} colours)`);
  assert.deepEqual(site.missing, [], "no request answered 404");
  assert.deepEqual(log.errors, [], "no console error");
  assert.deepEqual(foreign, [], "nothing requested off the origin");
  await page.close();
}

describe(`the package (${GPU})`, () => {
  it("a Vite production build importing the packed tgz: the widget draws and answers matrix()", TIMEOUT, async () => {
    const site = await serve(required("MAT4LAB_VITE_OUT"));
    await assertWidgetWorks(site, "/");
    const wasm = site.requests.filter((r) => r.endsWith(".wasm"));
    assert.equal(wasm.length, 1, `one wasm downloaded: ${wasm}`);
    assert.ok(wasm[0].startsWith("/assets/"), `the wasm is beside the bundle: ${wasm[0]}`);
  });

  it("the zip unpacked under /courses/cg/week3/mat4lab/, a script tag beside it: draws and answers matrix()", TIMEOUT, async () => {
    const site = await serve(required("MAT4LAB_ZIP_SITE"));
    await assertWidgetWorks(site, "/courses/cg/week3/index.html");
    const wasm = site.requests.filter((r) => r.endsWith(".wasm"));
    assert.equal(wasm.length, 1, `one wasm downloaded: ${wasm}`);
    assert.ok(wasm[0].startsWith("/courses/cg/week3/mat4lab/mat4lab_web_"), `under the subpath: ${wasm[0]}`);
  });

  // The loader names each build's glue and wasm with a literal
  // `new URL("./…", import.meta.url)` (web/src/build.ts FILES), and passes
  // import.meta.url through a variable elsewhere, so Vite copies those files
  // on its own and leaves no import.meta.glob in the bundle.
  it("Vite copies the loader's files on its own (no plugin)", TIMEOUT, async () => {
    const assets = join(required("MAT4LAB_VITE_OUT"), "..", "dist-noplugin", "assets");
    const files = await readdir(assets);
    assert.equal(files.filter((f) => f.endsWith(".wasm")).length, 3, `three wasm files in ${files}`);
    for (const f of files.filter((f) => f.endsWith(".js"))) {
      const text = await readFile(join(assets, f), "utf8");
      assert.ok(!text.includes("import.meta.glob"), `${f} keeps an import.meta.glob`);
    }
  });
});
