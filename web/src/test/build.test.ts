// The choice of build: the SIMD probe, the WebGPU adapter, the files fetched.

import assert from "node:assert/strict";
import { test } from "node:test";

import { type BuildProbe, LOADER_URL, SIMD_PROBE, fetchFailure, glueUrl, pickBuild, readBackend, wasmTypeProblem, wasmUrl } from "../build";

/** A probe that answers `simd` and gives an adapter (or throws, or has no WebGPU), counting the requests. */
function probe(simd: boolean, adapter: "yes" | "no" | "throws" | "no-gpu"): BuildProbe & { requests: number } {
  const p = {
    requests: 0,
    validate: (bytes: BufferSource): boolean => {
      assert.equal(bytes, SIMD_PROBE);
      return simd;
    },
    gpu:
      adapter === "no-gpu"
        ? undefined
        : {
            requestAdapter: async (): Promise<unknown> => {
              p.requests++;
              if (adapter === "throws") throw new Error("no GPU process");
              return adapter === "yes" ? {} : null;
            },
          },
  };
  return p;
}

test("the SIMD probe is a valid module where wasm SIMD exists (Node has it)", () => {
  assert.equal(WebAssembly.validate(SIMD_PROBE), true);
  // The validator does not just say yes: the probe cut short is rejected.
  assert.equal(WebAssembly.validate(SIMD_PROBE.slice(0, -4)), false);
});

test("WebGPU with an adapter and SIMD: the WebGPU build", async () => {
  assert.equal(await pickBuild(probe(true, "yes")), "webgpu");
});

test("SIMD without a WebGPU adapter: the WebGL2 build", async () => {
  for (const adapter of ["no", "throws", "no-gpu"] as const) {
    assert.equal(await pickBuild(probe(true, adapter)), "webgl2", adapter);
  }
});

test("no SIMD: the WebGL2 build without it, and no adapter is asked for", async () => {
  const p = probe(false, "yes");
  assert.equal(await pickBuild(p), "webgl2_nosimd");
  assert.equal(p.requests, 0);
});

test("each build fetches its own wasm and glue; later instances import the glue under their own URL", () => {
  // Beside the loader, whatever its URL.
  const beside = (file: string) => new URL(`./${file}`, LOADER_URL).href;
  assert.equal(wasmUrl("webgpu").href, beside("mat4lab_web_webgpu_bg.wasm"));
  assert.equal(wasmUrl("webgl2_nosimd").href, beside("mat4lab_web_webgl2_nosimd_bg.wasm"));
  assert.equal(glueUrl("webgl2", 0).href, beside("mat4lab_web_webgl2.js"));
  assert.equal(glueUrl("webgl2", 2).href, `${beside("mat4lab_web_webgl2.js")}?instance=2`);
  assert.notEqual(glueUrl("webgpu", 1).href, glueUrl("webgpu", 0).href);
  // A caller changing its copy does not change the next one.
  glueUrl("webgpu", 0).searchParams.set("x", "1");
  assert.equal(glueUrl("webgpu", 0).search, "");
});

test("the backend choice: the page's query, else the script's data-backend, else the global, else auto", () => {
  assert.deepEqual(readBackend({}), { backend: "auto" });
  assert.equal(readBackend({ query: "?mat4lab_backend=webgl2", attribute: "webgpu", global: "auto" }).backend, "webgl2");
  assert.equal(readBackend({ query: "?lesson=basis", attribute: "webgpu", global: "webgl2" }).backend, "webgpu");
  assert.equal(readBackend({ query: "", attribute: null, global: "webgl2" }).backend, "webgl2");
  assert.equal(readBackend({ attribute: "", global: "webgl2" }).backend, "webgl2", "an empty attribute says nothing");
  assert.equal(readBackend({ attribute: " WebGL2 " }).backend, "webgl2", "case and spaces do not matter");
  assert.equal(readBackend({ query: "?mat4lab_backend=auto", global: "webgl2" }).backend, "auto");
  assert.equal(readBackend({ query: "?mat4lab_backend=webgpu" }).from, "?mat4lab_backend=");
});

test("an unknown backend is named, with the accepted ones, and auto is used", () => {
  for (const [sources, from] of [
    [{ query: "?mat4lab_backend=vulkan", global: "webgl2" }, "?mat4lab_backend="],
    [{ attribute: "vulkan" }, "data-backend"],
    [{ global: "vulkan" }, "window.MAT4LAB_BACKEND"],
  ] as const) {
    const got = readBackend(sources);
    assert.equal(got.backend, "auto");
    assert.equal(got.from, from);
    assert.match(got.warning ?? "", /"vulkan"/);
    assert.match(got.warning ?? "", new RegExp(from.replace(/[?.]/g, "\\$&")));
    assert.match(got.warning ?? "", /auto, webgpu, webgl2/);
  }
  assert.match(readBackend({ global: 2 }).warning ?? "", /"2"/);
});

test("backend webgl2 asks for no adapter; webgpu without an adapter falls back to WebGL2", async () => {
  const p = probe(true, "yes");
  assert.equal(await pickBuild(p, "webgl2"), "webgl2");
  assert.equal(p.requests, 0);
  assert.equal(await pickBuild(probe(true, "yes"), "webgpu"), "webgpu");
  for (const adapter of ["no", "throws", "no-gpu"] as const) {
    assert.equal(await pickBuild(probe(true, adapter), "webgpu"), "webgl2", adapter);
  }
  assert.equal(await pickBuild(probe(false, "yes"), "webgpu"), "webgl2_nosimd");
  assert.equal(await pickBuild(probe(false, "yes"), "webgl2"), "webgl2_nosimd");
});

test("a wasm served without application/wasm is named, with the header it needs", () => {
  const url = new URL("https://cdn.example/m/mat4lab_web_webgpu_bg.wasm");
  assert.equal(wasmTypeProblem(url, "application/wasm"), null);
  assert.equal(wasmTypeProblem(url, " Application/WASM "), null);
  // compileStreaming() rejects a parameter too.
  assert.match(wasmTypeProblem(url, "application/wasm; charset=utf-8") ?? "", /sent it with Content-Type: application\/wasm; charset=utf-8/);
  const wrong = wasmTypeProblem(url, "application/octet-stream") ?? "";
  assert.match(wrong, /Content-Type: application\/octet-stream/);
  assert.match(wrong, /must send Content-Type: application\/wasm/);
  assert.match(wrong, /mat4lab_web_webgpu_bg\.wasm/);
  assert.match(wasmTypeProblem(url, null) ?? "", /no Content-Type.*Content-Type: application\/wasm/);
});

test("a failed download from another origin names CORS and the page's origin", () => {
  const url = new URL("https://cdn.example/m/mat4lab_web_webgpu_bg.wasm");
  const cross = fetchFailure(url, "https://course.example", new TypeError("Failed to fetch"));
  assert.match(cross, /Access-Control-Allow-Origin/);
  assert.match(cross, /https:\/\/course\.example/);
  assert.match(cross, /Failed to fetch/);
  const same = fetchFailure(url, "https://cdn.example", new TypeError("Failed to fetch"));
  assert.doesNotMatch(same, /Access-Control/);
  assert.match(same, /could not download https:\/\/cdn\.example\/m\/mat4lab_web_webgpu_bg\.wasm: Failed to fetch/);
});
