// Storage keys of the saved states.

import assert from "node:assert/strict";
import { test } from "node:test";

import { STORAGE_PREFIX, elementKeyId, storageKeyFor } from "../storage";

test("a storage key is the prefix, the page's path, the query and the element", () => {
  assert.equal(STORAGE_PREFIX, "mat4lab:v1:");
  assert.equal(storageKeyFor("/course.html", "", "intro"), "mat4lab:v1:/course.html#intro");
  assert.equal(storageKeyFor("/embed.html", "?lesson=basis", "#0"), "mat4lab:v1:/embed.html?lesson=basis##0");
});

test("an element is known by its id, or by its index when it has none (asked only then)", () => {
  let asked = 0;
  const index = (): number => {
    asked++;
    return 3;
  };
  assert.equal(elementKeyId("intro", index), "intro");
  assert.equal(asked, 0);
  assert.equal(elementKeyId("", index), "#3");
  assert.equal(asked, 1);
});

test("two widgets of a page, and one page with two queries, get distinct keys", () => {
  const keys = new Set([
    storageKeyFor("/a.html", "", elementKeyId("", () => 0)),
    storageKeyFor("/a.html", "", elementKeyId("", () => 1)),
    storageKeyFor("/a.html", "?lesson=basis", "#0"),
    storageKeyFor("/b.html", "", "#0"),
  ]);
  assert.equal(keys.size, 4);
});
