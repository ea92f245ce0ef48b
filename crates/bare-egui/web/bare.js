// The bare egui app's loader, built and chosen exactly like mat4lab.js does it:
// the WebGPU-only build when WebGPU gives an adapter, else the WebGL2 one.
// The handle is `document.getElementById("app").bare` once started.

async function pickBuild() {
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
