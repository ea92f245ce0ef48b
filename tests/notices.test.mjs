// The licenses ship with the site (issue #31): `cargo xtask build` puts
// LICENSE-MIT, LICENSE-APACHE and the generated THIRD-PARTY-NOTICES.html
// beside the loader, where the Settings menu's "Third-party notices" link
// points (resolved against the wasm glue's URL, which is in the same folder).
// No browser needed: the files are fetched from the test server.

import { describe, it } from "node:test";
import assert from "node:assert/strict";
import { BASE } from "./lib.mjs";

async function get(file) {
  const res = await fetch(new URL(file, BASE));
  assert.equal(res.status, 200, `${file} is served`);
  return { type: res.headers.get("content-type") ?? "", text: await res.text() };
}

describe("licenses and notices in dist/", () => {
  it("the notices page lists the shipped crates, their licenses and the fonts", async () => {
    const { type, text } = await get("THIRD-PARTY-NOTICES.html");
    assert.match(type, /^text\/html/);
    assert.match(text, /<h1>Mat4 Lab: third-party notices<\/h1>/);
    assert.match(text, /cargo-about \d+\.\d+\.\d+/, "names the tool that made it");
    // Crates of the wasm, of the desktop binary and of the Windows build, each with its license.
    assert.match(text, /<li>glam [\d.]+: MIT \(web, desktop, windows\)<\/li>/);
    assert.match(text, /<li>wasm-bindgen [\d.]+: MIT \(web\)<\/li>/);
    assert.match(text, /<li>winit [\d.]+: Apache-2\.0 \(desktop, windows\)<\/li>/);
    assert.match(text, /<li>windows-sys [\d.]+: MIT \(windows\)<\/li>/);
    assert.match(text, /<li>clipboard-win [\d.]+: BSL-1\.0 \(windows\)<\/li>/);
    // The fonts' license, verbatim from crates/mat4lab-ui/fonts/LICENSE-DejaVu.txt.
    assert.match(text, /<h2 id="fonts">Fonts<\/h2>/);
    assert.match(text, /Bitstream Vera/);
    assert.ok(!/<script/i.test(text), "a plain page: no script");
  });

  it("the project's own licenses are beside it", async () => {
    assert.match((await get("LICENSE-MIT")).text, /Copyright \(c\) the Mat4 Lab authors/);
    assert.match((await get("LICENSE-APACHE")).text, /Apache License\s+Version 2\.0, January 2004/);
  });
});
