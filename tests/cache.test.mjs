// Caching (issue #31): the glue and wasm files carry the hash of their bytes in
// their names (crates/xtask/src/build.rs), so a host can send them with
// `Cache-Control: public, max-age=31536000, immutable`, and the entry points
// (mat4lab.js, embed.html) with `no-cache`, as docs/authoring.md's hosting
// headers say. With those headers a second visit in the same browser downloads
// no wasm and no glue: the server below counts the requests that reach it.
//
// Its own static server of dist/ on 127.0.0.1 (a free port), stopped after the
// tests; MAT4LAB_URL is not used.

import { after, before, describe, it } from "node:test";
import assert from "node:assert/strict";
import { createHash } from "node:crypto";
import { createServer } from "node:http";
import { readdir, readFile } from "node:fs/promises";
import { dirname, extname, join, normalize, sep } from "node:path";
import { fileURLToPath } from "node:url";
import * as zlib from "node:zlib";
import { browserForTests, waitForFirstFrames, watch, CONTENT_TYPES, GPU, HASH, glueFile, loaderFiles, wasmFile } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
const DIST = process.env.MAT4LAB_DIST ?? join(dirname(fileURLToPath(import.meta.url)), "..", "dist");
const BUILDS = ["webgpu", "webgl2", "webgl2_nosimd"];
const IMMUTABLE = "public, max-age=31536000, immutable";
const HASHED = new RegExp(`\\.(${HASH})\\.(js|wasm)$`);
const browser = browserForTests();

/** The CRC-32 of `bytes` (zlib's; Node before 20.15 has none: the table way). */
function crc32(bytes) {
  if (typeof zlib.crc32 === "function") return zlib.crc32(bytes) >>> 0;
  let c = ~0;
  for (const b of bytes) {
    c ^= b;
    for (let k = 0; k < 8; k++) c = (c >>> 1) ^ (0xedb88320 & -(c & 1));
  }
  return ~c >>> 0;
}

/** The name hash of `bytes`: their CRC-32 in 8 lower-case hex digits. */
const nameHash = (bytes) => crc32(bytes).toString(16).padStart(8, "0");

const PAGE = `<!doctype html>
<html lang="en">
<head>
  <meta charset="utf-8">
  <title>Cache</title>
  <link rel="icon" href="data:,">
  <script type="module" src="/mat4lab.js"></script>
</head>
<body>
  <div id="mat4lab" data-mat4lab data-lesson="axis-angle" data-animate="false" data-persist="false"></div>
</body>
</html>
`;

const CSP =
  "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'; img-src 'self' blob: data:; frame-src 'self'; object-src 'none'";

/**
 * A static server of dist/ (and /cache.html) with the headers of
 * docs/authoring.md: hashed files immutable, the rest `no-cache` with an ETag
 * (answered 304 when it matches), CORS on every file. `requests` lists each
 * request's path and status, in order.
 */
async function host() {
  const requests = [];
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, "http://x").pathname);
    const send = (status, headers, body) => {
      requests.push({ path, status });
      res.writeHead(status, headers);
      res.end(body);
    };
    let body;
    let name;
    if (path === "/cache.html") {
      body = Buffer.from(PAGE);
      name = "cache.html";
    } else {
      const rel = normalize(path.slice(1) || "index.html");
      if (rel.startsWith("..") || rel.startsWith(sep)) return send(404, { "Content-Type": "text/plain" }, "404 not found");
      try {
        body = await readFile(join(DIST, rel));
      } catch {
        return send(404, { "Content-Type": "text/plain" }, "404 not found");
      }
      name = rel;
    }
    const ext = extname(name);
    const headers = {
      "Content-Type": CONTENT_TYPES[ext] ?? "text/plain; charset=utf-8",
      "Access-Control-Allow-Origin": "*",
      "X-Content-Type-Options": "nosniff",
    };
    if (ext === ".html") headers["Content-Security-Policy"] = CSP;
    if (HASHED.test(name)) {
      headers["Cache-Control"] = IMMUTABLE;
    } else {
      headers["Cache-Control"] = "no-cache";
      headers.ETag = `"${createHash("sha256").update(body).digest("hex").slice(0, 16)}"`;
      if (req.headers["if-none-match"] === headers.ETag) return send(304, headers);
    }
    headers["Content-Length"] = body.length;
    send(200, headers, body);
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  const origin = `http://127.0.0.1:${server.address().port}`;
  const stop = () =>
    new Promise((resolve) => {
      server.closeAllConnections();
      server.close(resolve);
    });
  return { origin, requests, stop };
}

let site;
before(async () => {
  site = await host();
});
after(async () => {
  await site?.stop();
});

/** The requests of `list` whose path `pattern` matches. */
const matching = (list, pattern) => list.filter((r) => pattern.test(r.path));

describe(`caching (${GPU})`, () => {
  it("every glue and wasm file in dist/ is named by the hash of its bytes, once per build, and the loader names those", async () => {
    const names = (await readdir(DIST)).sort();
    const hashed = names.filter((n) => HASHED.test(n));
    for (const name of hashed) {
      const bytes = await readFile(join(DIST, name));
      assert.equal(name.match(HASHED)[1], nameHash(bytes), `${name}: its name's hash is that of its ${bytes.length} bytes`);
    }
    const named = await loaderFiles(`${site.origin}/mat4lab.js`);
    assert.deepEqual(Object.keys(named).sort(), [...BUILDS].sort(), "the loader names the three builds");
    for (const build of BUILDS) {
      const glue = names.filter((n) => glueFile(build).test(n));
      const wasm = names.filter((n) => wasmFile(build).test(n));
      assert.deepEqual(glue, [named[build].glue], `${build}: one glue file, the one the loader names`);
      assert.deepEqual(wasm, [named[build].wasm], `${build}: one wasm file, the one the loader names`);
    }
    const unhashed = names.filter((n) => /^mat4lab_web_\w+\.js$|^mat4lab_web_\w+_bg\.wasm$/.test(n));
    assert.deepEqual(unhashed, [], "no unhashed copy is left in dist/");
    assert.equal(hashed.length, 2 * BUILDS.length, `only the builds' files are hashed: ${hashed}`);
    for (const entry of ["mat4lab.js", "embed.html", "embed.css", "embed.js"]) assert.ok(names.includes(entry), `${entry} keeps its name`);
  });

  it("a second visit downloads no wasm and no glue: the hashed files come from the browser's cache", TIMEOUT, async () => {
    const url = `${site.origin}/cache.html`;
    const wasm = wasmFile(GPU);
    const glue = glueFile(GPU);

    const first = await browser.context.newPage();
    const firstLog = watch(first);
    const start = site.requests.length;
    await first.goto(url);
    await waitForFirstFrames(first);
    const firstVisit = site.requests.slice(start);
    assert.equal(matching(firstVisit, wasm).length, 1, `the first visit downloads the ${GPU} wasm once: ${JSON.stringify(firstVisit)}`);
    assert.equal(matching(firstVisit, glue).length, 1, `and its glue once: ${JSON.stringify(firstVisit)}`);
    assert.equal(matching(firstVisit, wasmFile()).length, 1, "and no other wasm");
    assert.deepEqual(firstLog.errors, [], "no console errors");
    await first.close();

    const second = await browser.context.newPage();
    const secondLog = watch(second);
    const again = site.requests.length;
    await second.goto(url);
    await waitForFirstFrames(second);
    const secondVisit = site.requests.slice(again);
    assert.deepEqual(matching(secondVisit, wasmFile()), [], `the second visit asks the server for no wasm: ${JSON.stringify(secondVisit)}`);
    assert.deepEqual(matching(secondVisit, glueFile()), [], `nor for a glue module: ${JSON.stringify(secondVisit)}`);
    // The entry points are `no-cache`: asked again, and answered 304 (unchanged).
    const loader = secondVisit.filter((r) => r.path === "/mat4lab.js");
    assert.deepEqual(
      loader.map((r) => r.status),
      [304],
      `the loader is revalidated, not downloaded again: ${JSON.stringify(secondVisit)}`,
    );
    // The browser's own account: the wasm came from its cache (no bytes transferred).
    const entry = await second.evaluate(
      (source) => {
        const e = performance.getEntriesByType("resource").find((r) => new RegExp(source).test(new URL(r.name).pathname));
        return e ? { name: e.name, transferSize: e.transferSize, decodedBodySize: e.decodedBodySize } : null;
      },
      wasm.source,
    );
    assert.ok(entry, "the page fetched its wasm");
    assert.equal(entry.transferSize, 0, `from the cache: ${JSON.stringify(entry)}`);
    assert.ok(entry.decodedBodySize > 0, `the whole wasm: ${JSON.stringify(entry)}`);
    const backend = await second.evaluate(() => document.getElementById("mat4lab").mat4lab.backend);
    assert.equal(backend, GPU === "webgpu" ? "webgpu" : "webgl2");
    assert.deepEqual(secondLog.errors, [], "no console errors");
    await second.close();
  });
});
