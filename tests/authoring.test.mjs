// docs/authoring.md's snippets for each host, as the guide gives them: this
// file reads the guide, takes each host's snippet out of it and puts it into a
// page laid out the way that host publishes it, so the test cannot drift from
// what authors copy. Each widget draws its first frame on the backend asked
// for and answers matrix() (for an iframe of another origin, asked from the
// frame's own context: the course page cannot reach it), with no console error.
//
// - Moodle and Canvas: the iframe snippet in a course page of one origin, its
//   https://example.org/mat4lab/ pointing at a second loopback origin, the
//   school's shared host of the unpacked zip (no CORS). The Canvas page is sent
//   with a CSP that runs no script at all (script-src 'none'), so only the
//   iframe can run; Moodle's Label (a course page) and Page, with no CSP.
// - Jupyter Book 1: the {raw} html block in _build/html/chapter.html, the zip in
//   _build/html/_static/mat4lab/. MyST: the {iframe} directive as MyST's theme
//   renders it (a figure, a box with padding-bottom 60%, the iframe filling it).
// - mdBook: the html block in book/chapter.html with book/mat4lab/, and in
//   book/week3/rotations.html with the ../mat4lab/mat4lab.js the guide gives.
// - Quarto: the {=html} block in _site/page.html with _site/mat4lab/ (the
//   _quarto.yml block lists mat4lab/ as a resource).
//
// The folder mat4lab/ is dist/'s files that the zip holds (package.rs's FIXED,
// and each build's hashed glue and wasm), served from dist/ as they are; a
// request for anything else is a 404 and fails the test. The pages under
// script-running hosts get serve.rs's strict CSP (widened only for inline style
// attributes and frames where the host's markup needs them). Its own servers:
// MAT4LAB_URL is not used.

import { after, before, describe, it } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { readFile, readdir } from "node:fs/promises";
import { dirname, extname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { browserForTests, GPU, decodePng, pixelStats, rodrigues, CONTENT_TYPES, wasmFile, glueFile } from "./lib.mjs";

const TIMEOUT = { timeout: 180_000 };
/** For a case of two pages. */
const TWO_PAGES = { timeout: 300_000 };
const ROOT = join(dirname(fileURLToPath(import.meta.url)), "..");
const DIST = process.env.MAT4LAB_DIST ?? join(ROOT, "dist");
const GUIDE = join(ROOT, "docs", "authoring.md");
/** Where the guide's iframe snippets say the folder is hosted. */
const EXAMPLE_HOST = "https://example.org/mat4lab/";

// ---------------------------------------------------------------------------
// The guide.

/**
 * The fenced blocks of `text` at its top level: `{ info, body }`. A fence of
 * n backticks is closed by a line of at least n backticks only, so a ````md
 * block holds ``` blocks (read them with `fences(body)`).
 */
function fences(text) {
  const lines = text.split("\n");
  const out = [];
  for (let i = 0; i < lines.length; i++) {
    const open = /^(`{3,})\s*(.*)$/.exec(lines[i]);
    if (!open) continue;
    const close = new RegExp(`^\`{${open[1].length},}\\s*$`);
    const body = [];
    let j = i + 1;
    while (j < lines.length && !close.test(lines[j])) body.push(lines[j++]);
    assert.ok(j < lines.length, `docs/authoring.md: the block opened by "${lines[i]}" is not closed`);
    out.push({ info: open[2].trim(), body: body.join("\n") });
    i = j;
  }
  return out;
}

/** The `## ` sections of the guide: heading -> text (blocks inside fences are not headings). */
function sections(text) {
  const out = new Map();
  let heading = null;
  let fence = null;
  for (const line of text.split("\n")) {
    const f = /^(`{3,})/.exec(line);
    if (f && (fence === null || f[1].length >= fence)) fence = fence === null ? f[1].length : null;
    if (fence === null && line.startsWith("## ")) {
      heading = line.slice(3).trim();
      out.set(heading, "");
    } else if (heading !== null) out.set(heading, out.get(heading) + line + "\n");
  }
  return out;
}

/**
 * The hosts the guide must keep a snippet for: the heading (a pattern) and the
 * blocks the section must hold, as `[info pattern, body pattern]` (for a block
 * inside a ````md block, `inner`).
 */
const HOSTS = {
  plain: { heading: /^A plain HTML page\b/, blocks: [[/^html$/, /<script type="module" src="mat4lab\/mat4lab\.js">/]] },
  vite: { heading: /^A Vite app\b/, blocks: [[/^js$/, /import \{ mount \} from "mat4lab"/]] },
  lms: { heading: /^Moodle and Canvas\b/, blocks: [[/^html$/, /<iframe /]] },
  jupyter: { heading: /^Jupyter Book \/ MyST$/, inner: [[/^\{raw\} html$/, /data-mat4lab/], [/^\{iframe\} /, /^:width:/m]] },
  mdbook: { heading: /^mdBook$/, blocks: [[/^html$/, /data-mat4lab/]] },
  quarto: { heading: /^Quarto$/, blocks: [[/^yaml$/, /resources:/]], inner: [[/^\{=html\}$/, /data-mat4lab/]] },
};

/** Each host's section and its blocks (`blocks`, `inner`); fails naming every host the guide lost. */
async function readGuide() {
  const all = sections(await readFile(GUIDE, "utf8"));
  const found = {};
  const lost = [];
  for (const [host, want] of Object.entries(HOSTS)) {
    const heading = [...all.keys()].find((h) => want.heading.test(h));
    if (heading === undefined) {
      lost.push(`no "## " heading matching ${want.heading}`);
      continue;
    }
    const text = all.get(heading);
    const blocks = fences(text);
    const inner = blocks.filter((b) => b.info === "md").flatMap((b) => fences(b.body));
    const pick = (list, pool, where) =>
      (list ?? []).map(([info, body]) => {
        const b = pool.find((x) => info.test(x.info) && body.test(x.body));
        if (!b) lost.push(`"## ${heading}": no ${where} block with info ${info} holding ${body}`);
        return b;
      });
    found[host] = { heading, text, blocks: pick(want.blocks, blocks, "fenced"), inner: pick(want.inner, inner, "```` md ```` inner") };
  }
  assert.deepEqual(lost, [], "docs/authoring.md keeps a snippet per host");
  return found;
}

/** The widget options a snippet gives (a data-* element's attributes or an iframe's query): `{ lesson, axis, angle }`. */
function optionsOf(snippet) {
  const iframe = /\bsrc="([^"]*embed\.html\?[^"]*)"/.exec(snippet) ?? /^\{iframe\}\s+(\S+)/m.exec(snippet);
  if (iframe) {
    const q = new URL(iframe[1].replaceAll("&amp;", "&")).searchParams;
    return { lesson: q.get("lesson"), axis: q.get("axis"), angle: q.get("angle") };
  }
  const attr = (name) => new RegExp(`\\bdata-${name}="([^"]*)"`).exec(snippet)?.[1] ?? null;
  return { lesson: attr("lesson"), axis: attr("axis"), angle: attr("angle") };
}

/** The matrix the snippet's axis-angle widget must answer (Rodrigues', computed here). */
function expectedMatrix(snippet) {
  const { lesson, axis, angle } = optionsOf(snippet);
  assert.equal(lesson, "axis-angle", `the snippet is an axis-angle widget (the test computes its matrix):\n${snippet}`);
  const v = axis.split(/[\s,]+/).map(Number);
  const deg = /^(-?[\d.]+)deg$/.exec(angle);
  assert.ok(v.length === 3 && v.every(Number.isFinite) && deg, `axis ${axis}, angle ${angle}`);
  return rodrigues(v, (Number(deg[1]) * Math.PI) / 180);
}

/** The snippet with the guide's example host replaced by `origin`'s folder. */
function rehost(snippet, origin) {
  assert.ok(snippet.includes(EXAMPLE_HOST), `the snippet loads ${EXAMPLE_HOST}embed.html:\n${snippet}`);
  return snippet.replaceAll(EXAMPLE_HOST, `${origin}/mat4lab/`);
}

// ---------------------------------------------------------------------------
// The folder mat4lab/ and the servers.

/** The names of the files the zip's mat4lab/ holds, from dist/ (package.rs's FIXED and the builds' hashed files). */
async function zipFiles() {
  const rs = await readFile(join(ROOT, "crates", "xtask", "src", "package.rs"), "utf8");
  const fixed = /pub const FIXED: \[&str; \d+\] = \[([^\]]*)\]/.exec(rs);
  assert.ok(fixed, "package.rs declares FIXED, the package's fixed files");
  const names = [...fixed[1].matchAll(/"([^"]+)"/g)].map((m) => m[1]);
  const present = await readdir(DIST).catch(() => []);
  const missing = names.filter((n) => !present.includes(n));
  const builds = ["webgpu", "webgl2", "webgl2_nosimd"];
  for (const b of builds) {
    for (const [what, re] of [["glue", glueFile(b)], ["wasm", wasmFile(b)]]) {
      const copies = present.filter((n) => re.test(n));
      if (copies.length !== 1) missing.push(`${b}'s ${what} (${copies.length} copies)`);
      names.push(...copies);
    }
  }
  assert.deepEqual(missing, [], `${DIST} holds the package's files (cargo xtask build makes them)`);
  return new Set(names);
}

/** serve.rs's CSP, the course sites' pages' default. */
const STRICT =
  "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; " +
  "style-src 'self'; img-src 'self' blob: data:; frame-src 'self'; object-src 'none'";

/**
 * A static server on 127.0.0.1 (a free port): `pages` (path -> { html, csp })
 * and the zip's folder under each of `mounts` (path prefixes ending in
 * mat4lab/), with serve.rs's headers. Every request is recorded, and those
 * answered 404 too. Stopped after the test that starts it (or by `stop()`).
 */
async function host(files, { pages = {}, mounts = [], stopAfter = true } = {}) {
  const requests = [];
  const missing = [];
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, "http://x").pathname);
    requests.push(path);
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
    const page = pages[path];
    if (page) return send(200, CONTENT_TYPES[".html"], page.html, page.csp ? { "Content-Security-Policy": page.csp } : {});
    const mount = mounts.find((m) => path.startsWith(m));
    const name = mount ? path.slice(mount.length) : null;
    if (!name || !files.has(name)) {
      missing.push(path);
      return send(404, "text/plain", "404 not found");
    }
    const ext = extname(name);
    const type = CONTENT_TYPES[ext] ?? "text/plain; charset=utf-8";
    send(200, type, await readFile(join(DIST, name)), ext === ".html" ? { "Content-Security-Policy": STRICT } : {});
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  const stop = () =>
    new Promise((resolve) => {
      server.closeAllConnections();
      server.close(resolve);
    });
  if (stopAfter) after(stop);
  return { origin: `http://127.0.0.1:${server.address().port}`, requests, missing, stop };
}

/** A page of a host: `<title>`, a data: favicon (no request), and `body`. */
const html = (title, body) =>
  `<!doctype html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<title>${title}</title>\n<link rel="icon" href="data:,">\n</head>\n<body>\n${body}\n</body>\n</html>\n`;

// ---------------------------------------------------------------------------
// The checks.

const browser = browserForTests();

/**
 * Opens `url` in a new page and records its console (the frames' too: Playwright
 * reports an out-of-process iframe's console on its page) and every request's
 * origin. Returns `{ page, log, origins }`.
 */
async function open(url) {
  const page = await browser.context.newPage();
  const log = { errors: [], all: [] };
  const origins = new Set();
  page.on("console", (m) => {
    const line = `[${m.type()}] ${m.text()}`;
    log.all.push(line);
    if (m.type() === "error") log.errors.push(line);
  });
  page.on("pageerror", (e) => {
    log.errors.push(`[pageerror] ${e.message}`);
    log.all.push(`[pageerror] ${e.message}`);
  });
  page.on("request", (r) => {
    if (!/^(data|blob):/.test(r.url())) origins.add(new URL(r.url()).origin);
  });
  await page.goto(url);
  return { page, log, origins };
}

/**
 * In `target` (a page or a frame): waits until the widget `selector` has drawn
 * its first frame (or shows an error), then checks it drew on GPU, answers
 * `want` from matrix(), and its canvas is not blank (a screenshot of it).
 */
async function assertWidget(target, selector, want, log) {
  await target.evaluate((sel) => document.querySelector(sel)?.scrollIntoView({ block: "center" }), selector);
  try {
    await target.waitForFunction(
      (sel) => {
        const el = document.querySelector(sel);
        return el && (el.mat4lab?.firstFrameMs !== undefined || el.querySelector(".mat4lab-error"));
      },
      selector,
      { timeout: 90_000 },
    );
  } catch (e) {
    throw new Error(`${selector} neither started nor failed in ${target.url()}:\n${log.all.join("\n")}`, { cause: e });
  }
  const got = await target.evaluate((sel) => {
    const el = document.querySelector(sel);
    return {
      error: el.querySelector(".mat4lab-error")?.textContent ?? null,
      widgets: document.querySelectorAll("[data-mat4lab], #mat4lab").length,
      firstFrameMs: el.mat4lab?.firstFrameMs,
      backend: el.mat4lab?.backend,
      matrix: el.mat4lab?.matrix(),
    };
  }, selector);
  assert.equal(got.error, null, `no error in the widget:\n${log.all.join("\n")}`);
  assert.equal(got.widgets, 1, "one widget");
  assert.equal(typeof got.firstFrameMs, "number", "the first frame was drawn");
  assert.equal(got.backend, GPU, "drawn on the backend asked for");
  for (let i = 0; i < 4; i++) {
    for (let j = 0; j < 4; j++) assert.ok(Math.abs(got.matrix[i][j] - want[i][j]) < 1e-9, `M_${i}${j}: ${got.matrix[i][j]} vs ${want[i][j]}`);
  }
  const stats = pixelStats(decodePng(await target.locator(`${selector} canvas.mat4lab-canvas`).screenshot()));
  assert.ok(stats.std > 10 && stats.colours > 50, `it draws (luma std ${stats.std.toFixed(1)}, ${stats.colours} colours)`);
}

/** A page whose snippet is a data-* widget beside the loader: draws, answers, one wasm from `under`. */
async function checkScriptPage(site, path, snippet, under) {
  const before = site.requests.length;
  const { page, log, origins } = await open(site.origin + path);
  await assertWidget(page, "[data-mat4lab]", expectedMatrix(snippet), log);
  const wasm = site.requests.slice(before).filter((r) => r.endsWith(".wasm"));
  assert.equal(wasm.length, 1, `one wasm downloaded: ${wasm}`);
  assert.ok(wasm[0].startsWith(under), `the wasm is fetched from the folder beside the page (${under}): ${wasm[0]}`);
  assert.deepEqual(site.missing, [], "no request answered 404");
  assert.deepEqual([...origins], [site.origin], "nothing requested off the page's origin");
  assert.deepEqual(log.errors, [], "no console error");
  await page.close();
}

/**
 * A course page of `site` whose snippet is an iframe of `shared`'s embed.html:
 * the frame is of the other origin (the page cannot reach into it); its widget,
 * asked in the frame, draws and answers; the wasm comes from the shared host.
 */
async function checkIframePage(site, shared, path, snippet) {
  const before = shared.requests.length;
  const { page, log, origins } = await open(site.origin + path);
  const element = await page.waitForSelector("iframe");
  assert.equal(await page.evaluate(() => document.querySelector("iframe").contentDocument), null, "the page cannot reach into the frame");
  const frame = await element.contentFrame();
  assert.ok(frame.url().startsWith(`${shared.origin}/mat4lab/embed.html?`), `the frame is the shared host's embed.html: ${frame.url()}`);
  await assertWidget(frame, "#mat4lab", expectedMatrix(snippet), log);
  const wasm = shared.requests.slice(before).filter((r) => r.endsWith(".wasm"));
  assert.equal(wasm.length, 1, `one wasm downloaded: ${wasm}`);
  assert.ok(wasm[0].startsWith("/mat4lab/mat4lab_web_"), `from the shared host's folder: ${wasm[0]}`);
  assert.deepEqual([...site.missing, ...shared.missing], [], "no request answered 404");
  assert.deepEqual([...origins].sort(), [site.origin, shared.origin].sort(), "only the course site and the shared host are asked");
  assert.ok(log.all.some((l) => l.includes("widget started with")), `the frame's console is watched:\n${log.all.join("\n")}`);
  assert.deepEqual(log.errors, [], "no console error");
  await page.close();
}

describe(`docs/authoring.md keeps a snippet per host (${GPU})`, () => {
  it("the guide keeps a snippet for each host (plain page, Vite, Moodle and Canvas, Jupyter Book / MyST, mdBook, Quarto)", async () => {
    const guide = await readGuide();
    for (const host of Object.keys(HOSTS)) assert.ok(guide[host], host);
    const lms = guide.lms.text;
    for (const name of ["**Moodle**", "**Canvas**", "a Page, a Label"]) assert.ok(lms.includes(name), `"## ${guide.lms.heading}" covers ${name}`);
    assert.ok(guide.mdbook.text.includes("`../mat4lab/mat4lab.js`"), "the mdBook section gives the path of a chapter in a subfolder");
    assert.match(guide.quarto.blocks[0].body, /^\s+resources:\n\s+- mat4lab\/$/m, "_quarto.yml lists mat4lab/ as a resource");
  });
});

describe(`docs/authoring.md's snippets per host (${GPU})`, () => {
  let guide, files, shared;
  before(async () => {
    guide = await readGuide();
    files = await zipFiles();
    // The school's shared host: the unpacked zip at /mat4lab/, no CORS header (an iframe needs none).
    shared = await host(files, { mounts: ["/mat4lab/"], stopAfter: false });
  });
  after(() => shared?.stop());

  /** A course site (its own origin) with `pages` and the zip under `mounts`. */
  const site = (pages, mounts = []) => host(files, { pages, mounts });

  it("Canvas: the iframe snippet in a course page whose CSP runs no script, embed.html on another origin", TIMEOUT, async () => {
    const snippet = guide.lms.blocks[0].body;
    const csp = (frames) =>
      `default-src 'self'; script-src 'none'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; frame-src ${frames}; object-src 'none'`;
    const path = "/courses/101/pages/week-3-rotations";
    const body = `<div id="content">\n<h1 class="page-title">Week 3: Rotations</h1>\n<div class="show-content user_content">\n${rehost(snippet, shared.origin)}\n</div>\n</div>`;
    const canvas = await site({ [path]: { html: html("Week 3: Rotations: CG 101", body), csp: csp(shared.origin) } });
    await checkIframePage(canvas, shared, path, snippet);
  });

  it("Moodle: the iframe snippet in a Label of the course page and in a Page", TWO_PAGES, async () => {
    const snippet = rehost(guide.lms.blocks[0].body, shared.origin);
    const label = `<ul class="section">\n<li class="activity label modtype_label">\n<div class="contentwithoutlink"><div class="no-overflow">\n${snippet}\n</div></div>\n</li>\n</ul>`;
    const page = `<div role="main"><h2>Week 3: Rotations</h2>\n<div class="box generalbox center clearfix"><div class="no-overflow">\n${snippet}\n</div></div></div>`;
    const moodle = await site({
      "/course/view.php": { html: html("Course: CG 101", label) },
      "/mod/page/view.php": { html: html("CG 101: Week 3: Rotations", page) },
    });
    await checkIframePage(moodle, shared, "/course/view.php?id=2", guide.lms.blocks[0].body);
    await checkIframePage(moodle, shared, "/mod/page/view.php?id=12", guide.lms.blocks[0].body);
  });

  it("Jupyter Book 1: the {raw} html block in _build/html/chapter.html, the folder in _static/", TIMEOUT, async () => {
    const snippet = guide.jupyter.inner[0].body;
    const body = `<main id="main-content"><div class="bd-article" role="main">\n<section id="rotations">\n<h1>Rotations</h1>\n${snippet}\n</section>\n</div></main>`;
    const book = await site({ "/_build/html/chapter.html": { html: html("Rotations", body), csp: STRICT } }, ["/_build/html/_static/mat4lab/"]);
    await checkScriptPage(book, "/_build/html/chapter.html", snippet, "/_build/html/_static/mat4lab/mat4lab_web_");
  });

  it("MyST: the {iframe} directive as MyST renders it, embed.html on another origin", TIMEOUT, async () => {
    const directive = guide.jupyter.inner[1];
    const src = rehost(directive.info.replace(/^\{iframe\}\s+/, ""), shared.origin);
    const width = /^:width:\s*(\S+)\s*$/m.exec(directive.body)[1];
    assert.equal(width, "100%");
    // myst-theme's iframe renderer: a figure, a box 60 % as tall as wide, the iframe filling it.
    const body =
      `<article class="article content"><h1>Rotations</h1>\n<figure style="text-align:center">` +
      `<div style="position:relative;display:inline-block;padding-bottom:60%;width:min(max(${width}, 500px), 100%)">` +
      `<iframe width="100%" height="100%" src="${src.replaceAll("&", "&amp;")}" allowfullscreen="" allow="autoplay" ` +
      `style="width:100%;height:100%;position:absolute;top:0;left:0;border:none"></iframe></div></figure>\n</article>`;
    const csp = `default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; frame-src ${shared.origin}; object-src 'none'`;
    const myst = await site({ "/rotations/": { html: html("Rotations", body), csp } });
    await checkIframePage(myst, shared, "/rotations/", `{iframe} ${directive.info.replace(/^\{iframe\}\s+/, "")}`);
  });

  it("mdBook: the html block in book/chapter.html and, with ../mat4lab/, in book/week3/rotations.html", TWO_PAGES, async () => {
    const snippet = guide.mdbook.blocks[0].body;
    const nested = snippet.replaceAll('src="mat4lab/mat4lab.js"', 'src="../mat4lab/mat4lab.js"');
    assert.notEqual(nested, snippet, "the snippet loads mat4lab/mat4lab.js");
    const chapter = (s) => html("Rotations - CG 101", `<div id="content" class="content"><main>\n<h1 id="rotations">Rotations</h1>\n${s}\n</main></div>`);
    const book = await site(
      { "/book/chapter.html": { html: chapter(snippet), csp: STRICT }, "/book/week3/rotations.html": { html: chapter(nested), csp: STRICT } },
      ["/book/mat4lab/"],
    );
    await checkScriptPage(book, "/book/chapter.html", snippet, "/book/mat4lab/mat4lab_web_");
    await checkScriptPage(book, "/book/week3/rotations.html", nested, "/book/mat4lab/mat4lab_web_");
  });

  it("Quarto: the {=html} block in _site/page.html, the folder in _site/mat4lab/", TIMEOUT, async () => {
    const snippet = guide.quarto.inner[0].body;
    const body = `<main class="content" id="quarto-document-content">\n<header id="title-block-header"><h1 class="title">Rotations</h1></header>\n${snippet}\n</main>`;
    const quarto = await site({ "/_site/page.html": { html: html("Rotations", body), csp: STRICT } }, ["/_site/mat4lab/"]);
    await checkScriptPage(quarto, "/_site/page.html", snippet, "/_site/mat4lab/mat4lab_web_");
  });
});
