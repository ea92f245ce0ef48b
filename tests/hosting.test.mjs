// Where the site is hosted: the loader finds its wasm and glue beside itself
// (relative to its module URL), so dist/ works under any subpath and from
// another origin with CORS; a host that gets CORS or the wasm MIME type wrong
// is named in the widget; the page's backend choice; two copies of the loader
// on one page start each widget once.
//
// Each test starts its own small static servers of dist/ on 127.0.0.1 (the
// headers of crates/xtask/src/serve.rs, the CSP widened only by the other
// origin a test loads from) and stops them; MAT4LAB_URL is not used.

import { after, describe, it } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { dirname, extname, join, normalize, sep } from "node:path";
import { fileURLToPath } from "node:url";
import { browserForTests, watch, waitForFirstFrames, waitForWidget, GPU, decodePng, pixelStats, rodrigues, CONTENT_TYPES, wasmFile } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const DIST = process.env.MAT4LAB_DIST ?? join(dirname(fileURLToPath(import.meta.url)), "..", "dist");
const SUBPATH = "/courses/cg/week3/mat4lab/";
const browser = browserForTests();

const TYPES = CONTENT_TYPES;

/** serve.rs's CSP, with `others` (origins) allowed to give scripts and to be fetched. */
function csp(others = []) {
  const o = others.map((x) => ` ${x}`).join("");
  return (
    `default-src 'self'; script-src 'self'${o} 'wasm-unsafe-eval'; connect-src 'self'${o}; ` +
    "style-src 'self'; img-src 'self' blob: data:; frame-src 'self'; object-src 'none'"
  );
}

/**
 * A static server of dist/ under `mount` on 127.0.0.1 (a free port), with the
 * pages `pages` (path -> HTML). `cors`: Access-Control-Allow-Origin: * on
 * every file (`corsWasm: false`: but the wasm); `wasmType`: the wasm's
 * Content-Type; `allow`: origins the pages' CSP allows. Stopped after the test.
 */
async function host({ mount = "/", pages = {}, cors = false, corsWasm = cors, wasmType = "application/wasm", allow = [] } = {}) {
  const requests = [];
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, "http://x").pathname);
    requests.push(req.url);
    const send = (status, type, body, extra = {}) => {
      res.writeHead(status, {
        "Content-Type": type,
        "Content-Length": Buffer.byteLength(body),
        "Cache-Control": "no-store",
        "X-Content-Type-Options": "nosniff",
        ...extra,
      });
      res.end(body);
    };
    if (pages[path] !== undefined) {
      send(200, TYPES[".html"], pages[path], { "Content-Security-Policy": csp(allow) });
      return;
    }
    const rel = path.startsWith(mount) ? normalize(path.slice(mount.length) || "index.html") : null;
    if (rel === null || rel.startsWith("..") || rel.startsWith(sep)) return send(404, "text/plain", "404 not found");
    let body;
    try {
      body = await readFile(join(DIST, rel));
    } catch {
      return send(404, "text/plain", "404 not found");
    }
    const ext = extname(rel);
    const type = ext === ".wasm" ? wasmType : (TYPES[ext] ?? "text/plain; charset=utf-8");
    const extra = {};
    if (ext === ".html") extra["Content-Security-Policy"] = csp(allow);
    if (cors && (ext !== ".wasm" || corsWasm)) extra["Access-Control-Allow-Origin"] = "*";
    send(200, type, body, extra);
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  const origin = `http://127.0.0.1:${server.address().port}`;
  const stop = () =>
    new Promise((resolve) => {
      server.closeAllConnections();
      server.close(resolve);
    });
  after(stop);
  return { origin, requests, stop };
}

/** A page that loads the loader from `scripts` (URLs, or [URL, data-backend]) with widgets `#w`, `#w2`, …, then `extra` (HTML). */
function page(scripts, widgets = 1, extra = "") {
  const tags = scripts
    .map((s) => [s].flat())
    .map(([src, backend]) => `<script type="module" src="${src}"${backend ? ` data-backend="${backend}"` : ""}></script>`)
    .join("\n");
  const divs = Array.from(
    { length: widgets },
    (_, i) =>
      `<div id="w${i ? i + 1 : ""}" data-mat4lab data-lesson="axis-angle" data-axis="0 0 1" data-angle="40deg" data-animate="false" data-persist="false" data-lazy="false"></div>`,
  ).join("\n");
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>hosting</title><link rel="icon" href="data:,">\n${tags}\n</head><body>\n${divs}\n${extra}</body></html>`;
}

/** Opens `url`, waits for `#w` to start or fail; returns the page, its console and what `#w` says. */
async function open(url, selector = "#w") {
  const p = await browser.context.newPage();
  const log = watch(p);
  await p.goto(url);
  try {
    await waitForWidget(p, selector, 60_000);
  } catch (e) {
    throw new Error(`${selector} neither started nor failed at ${url}:\n${log.all.join("\n")}`, { cause: e });
  }
  const got = await p.evaluate((sel) => {
    const el = document.querySelector(sel);
    const w = el.mat4lab;
    return {
      error: el.querySelector(".mat4lab-error")?.textContent ?? null,
      backend: w?.backend,
      matrix: w?.matrix(),
      link: w?.shareLink(),
      canvases: el.querySelectorAll("canvas").length,
    };
  }, selector);
  return { page: p, log, got };
}

/** The widget draws (not blank) and answers matrix() with the rotation by 40° about z. */
async function assertWorks(p, got) {
  assert.equal(got.error, null, `no error in the widget: ${got.error}`);
  const want = rodrigues([0, 0, 1], (40 * Math.PI) / 180);
  for (let i = 0; i < 4; i++) {
    for (let j = 0; j < 4; j++) assert.ok(Math.abs(got.matrix[i][j] - want[i][j]) < 1e-9, `M_${i}${j}: ${got.matrix[i][j]} vs ${want[i][j]}`);
  }
  const img = decodePng(await p.locator("#w canvas.mat4lab-canvas").screenshot());
  const stats = pixelStats(img);
  assert.ok(stats.std > 10 && stats.colours > 50, `it draws (luma std ${stats.std.toFixed(1)}, ${stats.colours} colours)`);
}

const wasmOf = (requests) => requests.filter((r) => r.includes(".wasm"));

describe(`hosting (${GPU})`, () => {
  it("dist/ under a subpath: the widget draws, matrix() answers, the share link is under it", TIMEOUT, async () => {
    const site = await host({ mount: SUBPATH, pages: { "/courses/cg/week3/index.html": page(["mat4lab/mat4lab.js"]) } });
    const { page: p, log, got } = await open(`${site.origin}/courses/cg/week3/index.html`);
    await assertWorks(p, got);
    const wasm = wasmOf(site.requests);
    assert.equal(wasm.length, 1, `one wasm: ${wasm}`);
    assert.ok(wasm[0].startsWith(SUBPATH), `the wasm is fetched beside the loader: ${wasm[0]}`);
    assert.ok(got.link.startsWith(`${site.origin}${SUBPATH}embed.html?state=`), `share link: ${got.link}`);
    assert.deepEqual(log.errors, [], "no console errors");
    await p.close();
  });

  it("the loader from another origin with CORS: the widget draws and matrix() answers", TIMEOUT, async () => {
    const cdn = await host({ cors: true });
    const site = await host({ pages: { "/page.html": page([`${cdn.origin}/mat4lab.js`]) }, allow: [cdn.origin] });
    const { page: p, log, got } = await open(`${site.origin}/page.html`);
    await assertWorks(p, got);
    assert.equal(wasmOf(cdn.requests).length, 1, "the wasm comes from the loader's host");
    assert.deepEqual(wasmOf(site.requests), [], "and not from the page's");
    assert.ok(got.link.startsWith(`${cdn.origin}/embed.html?state=`), `share link beside the loader: ${got.link}`);
    assert.deepEqual(log.errors, [], "no console errors");
    await p.close();
  });

  it("another origin whose wasm comes without CORS: the widget names Access-Control-Allow-Origin", TIMEOUT, async () => {
    // The loader itself needs CORS to run at all (a module script): this host
    // sends the header with the JS but not with the wasm.
    const cdn = await host({ cors: true, corsWasm: false });
    const site = await host({ pages: { "/page.html": page([`${cdn.origin}/mat4lab.js`]) }, allow: [cdn.origin] });
    const { page: p, log, got } = await open(`${site.origin}/page.html`);
    assert.ok(got.error, "the widget shows an error");
    assert.match(got.error, /Access-Control-Allow-Origin/);
    assert.ok(got.error.includes(site.origin), `names the page's origin: ${got.error}`);
    assert.ok(got.error.includes(`${cdn.origin}/mat4lab_web_`), `names the file: ${got.error}`);
    assert.ok(log.errors.some((l) => l.includes("Access-Control-Allow-Origin") && l.includes("Mat4 Lab")), `and the console:\n${log.all.join("\n")}`);
    await p.close();
  });

  it("a wasm served as application/octet-stream still runs, and the widget names Content-Type: application/wasm", TIMEOUT, async () => {
    const site = await host({ wasmType: "application/octet-stream", pages: { "/page.html": page(["/mat4lab.js"]) } });
    const { page: p, log, got } = await open(`${site.origin}/page.html`);
    await assertWorks(p, got);
    const notice = await p.evaluate(() => document.querySelector("#w .mat4lab-notice")?.textContent ?? null);
    assert.ok(notice, "the widget shows a notice");
    assert.match(notice, /Content-Type: application\/octet-stream/);
    assert.match(notice, /must send Content-Type: application\/wasm/);
    assert.ok(log.all.some((l) => l.includes("must send Content-Type: application/wasm")), `and the console:\n${log.all.join("\n")}`);
    await p.close();
  });

  it("the page's backend choice: ?mat4lab_backend=, data-backend, an unknown value", TIMEOUT, async () => {
    const site = await host({
      pages: { "/page.html": page(["/mat4lab.js"]), "/tag.html": page([["/mat4lab.js", "webgl2"]]), "/auto.html": page([["/mat4lab.js", "webgl2"]]) },
    });
    const natural = GPU === "webgpu" ? "webgpu" : "webgl2";
    const cases = [
      ["/page.html", natural, null],
      ["/page.html?mat4lab_backend=webgl2", "webgl2", null],
      ["/tag.html", "webgl2", null],
      // The page's URL wins over the tag.
      ["/auto.html?mat4lab_backend=auto", natural, null],
      ["/page.html?mat4lab_backend=vulkan", natural, /unknown backend "vulkan" in \?mat4lab_backend=: expected one of auto, webgpu, webgl2; using auto/],
      ["/page.html?mat4lab_backend=webgpu", natural, GPU === "webgpu" ? null : /asks for WebGPU, but this browser has no usable WebGPU: using WebGL2/],
    ];
    for (const [path, backend, says] of cases) {
      const before = wasmOf(site.requests).length;
      const { page: p, log, got } = await open(site.origin + path);
      await assertWorks(p, got);
      assert.equal(got.backend, backend, path);
      const wasm = wasmOf(site.requests).slice(before);
      assert.equal(wasm.length, 1, `${path}: one build fetched: ${wasm}`);
      assert.match(wasm[0], wasmFile(backend), `${path}: the ${backend} build`);
      if (says) assert.ok(log.warnings.some((l) => says.test(l)), `${path}: the console says so:\n${log.all.join("\n")}`);
      await p.close();
    }
  });

  it("two copies of the loader on one page (mat4lab.js and mat4lab.js?copy=2): one canvas per widget, one wasm", TIMEOUT, async () => {
    const iframe = '<iframe src="/embed.html?lesson=basis&amp;lazy=false&amp;persist=false" width="600" height="400"></iframe>';
    const site = await host({ pages: { "/page.html": page(["/mat4lab.js", "/mat4lab.js?copy=2"], 2, iframe) } });
    const { page: p, log, got } = await open(`${site.origin}/page.html`);
    await waitForWidget(p, "#w2", 120_000);
    // The same-origin iframe takes the wasm the first copy compiled.
    const frame = p.frames().find((f) => f.url().includes("/embed.html"));
    await waitForFirstFrames(frame, "mat4lab");
    assert.ok(site.requests.includes("/mat4lab.js?copy=2"), "both copies were loaded");
    await assertWorks(p, got);
    // Let a late second start (if any) show.
    await p.waitForTimeout(1000);
    const counts = await p.evaluate(() =>
      ["#w", "#w2"].map((s) => {
        const el = document.querySelector(s);
        return { canvases: el.querySelectorAll("canvas").length, started: el.mat4lab?.firstFrameMs !== undefined };
      }),
    );
    assert.deepEqual(counts, [
      { canvases: 1, started: true },
      { canvases: 1, started: true },
    ]);
    assert.equal(wasmOf(site.requests).length, 1, "one wasm for the page and its iframe");
    assert.equal(log.all.filter((l) => l.includes("widget started with")).length, 3, `three starts (the iframe's too):\n${log.all.join("\n")}`);
    assert.deepEqual(log.errors, [], "no console errors");
    await p.close();
  });
});
