// The progress of the wasm download: the total it expects.

import { test } from "node:test";
import assert from "node:assert/strict";

import { expectedBytes } from "../download";

test("the expected bytes are the Content-Length, unless the host compressed the body", () => {
  assert.equal(expectedBytes(new Headers({ "Content-Length": "5099318" })), 5099318);
  assert.equal(expectedBytes(new Headers({ "Content-Length": "5099318", "Content-Encoding": "identity" })), 5099318);
  assert.equal(expectedBytes(new Headers({ "Content-Length": "1810640", "Content-Encoding": "gzip" })), 0);
  assert.equal(expectedBytes(new Headers({ "Content-Length": "1810640", "Content-Encoding": " BR " })), 0);
  assert.equal(expectedBytes(new Headers()), 0);
});
