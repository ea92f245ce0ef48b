// The bare egui app's loader, built and chosen exactly like mat4lab.js does it:
// the WebGPU-only build when WebGPU gives an adapter, else the WebGL2 one (and
// the WebGL2 one without wasm SIMD where the browser has none).
// The handle is `document.getElementById("app").bare` once started.

const SIMD_PROBE = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]);

async function pickBuild() {
  if (!WebAssembly.validate(SIMD_PROBE)) return "webgl2_nosimd";
  try {
    if (navigator.gpu && (await navigator.gpu.requestAdapter())) return "webgpu";
  } catch {
    // No usable WebGPU: WebGL2.
  }
  return "webgl2";
}

const element = document.getElementById("app");
const canvas = document.createElement("canvas");
element.append(canvas);
const build = await pickBuild();
const glue = await import(`./bare_egui_${build}.js`);
await glue.default({ module_or_path: new URL(`./bare_egui_${build}_bg.wasm`, import.meta.url) });
element.bare = await glue.start(canvas, new URLSearchParams(location.search).has("animate"));
