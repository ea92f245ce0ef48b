// The bare egui app's loader, built and chosen exactly like mat4lab.js does it:
// the WebGPU-only build when WebGPU gives an adapter, else the WebGL2 one; the
// WebGPU files start downloading while the browser looks for an adapter, and
// are cancelled if it finds none.
// The handle is `document.getElementById("app").bare` once started.

async function pickBuild() {
  try {
    if (navigator.gpu && (await navigator.gpu.requestAdapter())) return "webgpu";
  } catch {
    // No usable WebGPU: WebGL2.
  }
  return "webgl2";
}

/** Starts fetching one build's glue and wasm. */
function fetchBuild(build, signal) {
  return {
    glue: import(`./bare_egui_${build}.js`),
    wasm: fetch(new URL(`./bare_egui_${build}_bg.wasm`, import.meta.url), { signal }),
  };
}

const element = document.getElementById("app");
const canvas = document.createElement("canvas");
element.append(canvas);
const abort = new AbortController();
const likely = navigator.gpu ? fetchBuild("webgpu", abort.signal) : null;
const build = await pickBuild();
let files = likely;
if (!likely || build !== "webgpu") {
  abort.abort();
  likely?.wasm.catch(() => {});
  files = fetchBuild(build);
}
const glue = await files.glue;
await glue.default({ module_or_path: files.wasm });
element.bare = await glue.start(canvas, new URLSearchParams(location.search).has("animate"));
