// The loader's `version` export: the workspace version of Cargo.toml, written
// in by esbuild's `--define` (crates/xtask/src/loader.rs; the unit tests are
// bundled with the same define).

import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";

import { version } from "../version";

test("the loader's version is the workspace's", () => {
  // `node --test` runs in the workspace root.
  const cargo = readFileSync("Cargo.toml", "utf8");
  const section = cargo.slice(cargo.indexOf("[workspace.package]"));
  const workspace = /^version\s*=\s*"([^"]+)"/m.exec(section)?.[1];
  assert.ok(workspace, "Cargo.toml has a [workspace.package] version");
  assert.equal(version, workspace);
  assert.match(version, /^\d+\.\d+\.\d+/);
});
