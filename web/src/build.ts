// Which build a page runs, and its compiled wasm.
//
// Three builds of the same widget sit beside the loader: mat4lab_web_webgpu.*
// (only wgpu's WebGPU backend, the smaller download), mat4lab_web_webgl2.* (only
// WebGL2), both with wasm SIMD, and mat4lab_web_webgl2_nosimd.* for browsers
// without SIMD. compileWasm() picks one, once per page, and downloads and
// compiles only that one.
//
// A same-origin iframe that loads this loader from the same folder (embed.html
// on the page's own site) takes the page's compiled module too, through
// fromParent(): a page with inline widgets and such iframes downloads and
// compiles the wasm once. A cross-origin iframe (an LMS) compiles its own.

import { fetchWithProgress } from "./download";

/** One of the wasm builds (see VARIANTS in crates/xtask/src/build.rs). */
export type Build = "webgpu" | "webgl2" | "webgl2_nosimd";

/** The start turn of a widget about to start (see turns.ts). */
export type Turn = () => Promise<(() => void) | null | undefined>;

/** The page's build and its compiled wasm (and, in an iframe, the parent page's start turns). */
export interface Compiled {
  build: Build;
  module: WebAssembly.Module;
  turn?: Turn;
}

/** What the page's build is chosen from: wasm SIMD (a validator) and WebGPU. */
export interface BuildProbe {
  validate(bytes: BufferSource): boolean;
  gpu: { requestAdapter(): Promise<unknown> } | undefined;
}

/**
 * A function returning a v128 (i8x16.popcnt of a splat): valid only where the
 * browser has wasm SIMD (as in the wasm-feature-detect package).
 */
export const SIMD_PROBE = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]);

/** A page's choice of graphics backend (`?mat4lab_backend=`, `data-backend`, `window.MAT4LAB_BACKEND`). */
export type Backend = "auto" | "webgpu" | "webgl2";
/** The backend choices, `auto` first (the default). */
export const BACKENDS: readonly Backend[] = ["auto", "webgpu", "webgl2"];
/** The page URL's query parameter that chooses the backend (for a student to try). */
export const BACKEND_PARAM = "mat4lab_backend";

/** Where a page can choose the backend, in precedence order (the first one given wins). */
export interface BackendSources {
  /** The page's query string (`location.search`). */
  query?: string | null;
  /** The `data-backend` attribute of the loader's script tag. */
  attribute?: string | null;
  /** `window.MAT4LAB_BACKEND`, set before the loader runs. */
  global?: unknown;
}

/**
 * The page's backend choice: `?mat4lab_backend=` in the page's URL, else the
 * script tag's `data-backend`, else `window.MAT4LAB_BACKEND`, else `auto`. An
 * unknown value gives `auto` and a warning naming it and the accepted ones.
 */
export function readBackend(sources: BackendSources): { backend: Backend; from?: string; warning?: string } {
  const param = new URLSearchParams(sources.query ?? "").get(BACKEND_PARAM);
  const given: [string, unknown][] = [
    [`?${BACKEND_PARAM}=`, param],
    ["data-backend", sources.attribute],
    ["window.MAT4LAB_BACKEND", sources.global],
  ];
  for (const [from, value] of given) {
    if (value === undefined || value === null || value === "") continue;
    const text = String(value).trim().toLowerCase();
    if ((BACKENDS as readonly string[]).includes(text)) return { backend: text as Backend, from };
    return {
      backend: "auto",
      from,
      warning: `Mat4 Lab: unknown backend ${JSON.stringify(String(value))} in ${from}: expected one of ${BACKENDS.join(", ")}; using auto`,
    };
  }
  return { backend: "auto" };
}

/**
 * The build this browser runs: "webgpu" when its WebGPU gives an adapter, else
 * "webgl2"; both use wasm SIMD, so a browser without it (Safari before 16.4)
 * gets "webgl2_nosimd" (and is not asked for an adapter). `backend: "webgl2"`
 * (the page's choice, an escape hatch when a browser's WebGPU misdraws) asks
 * for no adapter either; "webgpu" falls back to WebGL2, saying so, without one.
 */
export async function pickBuild(probe: BuildProbe, backend: Backend = "auto"): Promise<Build> {
  if (!probe.validate(SIMD_PROBE)) {
    const also = backend === "webgpu" ? " (the page asked for WebGPU, whose build needs SIMD)" : "";
    console.info(`Mat4 Lab: no WebAssembly SIMD here, using the WebGL2 build without it${also}`);
    return "webgl2_nosimd";
  }
  if (backend === "webgl2") {
    console.info("Mat4 Lab: using WebGL2, as the page asks");
    return "webgl2";
  }
  try {
    if (probe.gpu && (await probe.gpu.requestAdapter())) return "webgpu";
  } catch (e) {
    console.info("Mat4 Lab: WebGPU is not usable here, using WebGL2", e);
  }
  if (backend === "webgpu") console.warn("Mat4 Lab: the page asks for WebGPU, but this browser has no usable WebGPU: using WebGL2");
  return "webgl2";
}

/** The loader's script tag (its own URL, else the first module script named mat4lab.js), if any. */
function loaderScript(): HTMLScriptElement | null {
  const scripts = [...document.querySelectorAll<HTMLScriptElement>('script[type="module"][src]')];
  return scripts.find((s) => s.src === import.meta.url) ?? scripts.find((s) => s.src.includes("mat4lab.js")) ?? null;
}

/** This page's backend choice (see readBackend()), warning in the console about a bad one. */
export function pageBackend(): Backend {
  const choice = readBackend({
    query: location.search,
    attribute: loaderScript()?.dataset.backend,
    global: (window as { MAT4LAB_BACKEND?: unknown }).MAT4LAB_BACKEND,
  });
  if (choice.warning) console.warn(choice.warning);
  return choice.backend;
}

/** The build this page runs (a promise of pickBuild()'s answer), asked once. */
let buildChoice: Promise<Build> | null = null;

/** The page's build, picked on the first call. */
export function chosenBuild(): Promise<Build> {
  buildChoice ??= pickBuild(
    {
      validate: (bytes) => WebAssembly.validate(bytes),
      gpu: (navigator as Navigator & { gpu?: BuildProbe["gpu"] }).gpu,
    },
    pageBackend(),
  );
  return buildChoice;
}

/**
 * The loader's own URL, through a variable: a bundler (Vite) rewrites a
 * literal `new URL("…", import.meta.url)` into a copied asset, which only the
 * glue and wasm files below should be.
 */
export const LOADER_URL: string = import.meta.url;

/**
 * Each build's glue and wasm beside the loader, as literal URLs: a bundler
 * such as Vite copies the files named this way into its output (and rewrites
 * the URLs to the copies), so an app that imports the npm package works there.
 */
const FILES: Record<Build, { glue: URL; wasm: URL }> = {
  webgpu: {
    glue: new URL("./mat4lab_web_webgpu.js", import.meta.url),
    wasm: new URL("./mat4lab_web_webgpu_bg.wasm", import.meta.url),
  },
  webgl2: {
    glue: new URL("./mat4lab_web_webgl2.js", import.meta.url),
    wasm: new URL("./mat4lab_web_webgl2_bg.wasm", import.meta.url),
  },
  webgl2_nosimd: {
    glue: new URL("./mat4lab_web_webgl2_nosimd.js", import.meta.url),
    wasm: new URL("./mat4lab_web_webgl2_nosimd_bg.wasm", import.meta.url),
  },
};

/**
 * The glue module of `build` for wasm instance `n`. The first instance has the
 * plain URL (what the bench imports to read its memory); each later one its
 * own, so its module globals are new.
 */
export function glueUrl(build: Build, n: number): URL {
  const url = new URL(FILES[build].glue);
  if (n !== 0) url.searchParams.set("instance", String(n));
  return url;
}

/** The wasm file of `build`. */
export function wasmUrl(build: Build): URL {
  return new URL(FILES[build].wasm);
}

/**
 * Where a page's loader offers its compiled wasm to the iframes of the same
 * origin that load this same loader (embed.html): one key per folder of files.
 */
export const SHARE_KEY = Symbol.for(`mat4lab.compiled ${new URL("./", LOADER_URL).href}`);

/** The page's offer under SHARE_KEY: its compiled wasm and its start turns. */
export type Share = () => Promise<Compiled>;

/**
 * The parent page's offer of its compiled wasm (the function under SHARE_KEY),
 * if the parent is of the same origin and loads the loader from this folder;
 * else null.
 */
export function parentShare(): Share | null {
  try {
    // Reading a cross-origin parent throws: then the iframe compiles its own.
    const share = window.parent !== window ? (window.parent as unknown as Record<symbol, unknown>)[SHARE_KEY] : undefined;
    return typeof share === "function" ? (share as Share) : null;
  } catch {
    return null;
  }
}

/**
 * The compiled wasm of the parent page's loader (see parentShare()), or null.
 * An iframe that gets it downloads and compiles nothing (its instances are
 * still its own).
 */
async function fromParent(): Promise<Compiled | null> {
  const share = parentShare();
  if (!share) return null;
  try {
    const got = await share();
    return got && got.module && typeof got.build === "string" ? got : null;
  } catch {
    return null;
  }
}

/**
 * What is wrong with a wasm served with `contentType` (its Content-Type
 * header), or null when it is `application/wasm`: exactly that, in any case,
 * as WebAssembly.compileStreaming() wants (a `; charset=…` fails it too).
 */
export function wasmTypeProblem(url: URL, contentType: string | null): string | null {
  if ((contentType ?? "").trim().toLowerCase() === "application/wasm") return null;
  const sent = contentType ? `Content-Type: ${contentType}` : "no Content-Type";
  return `Mat4 Lab: ${url.href}: the server sent it with ${sent}; it must send Content-Type: application/wasm (exactly) for .wasm files, which lets the browser compile it while it downloads (it loads more slowly until then)`;
}

/**
 * The message for a fetch or import of `url` that failed without an answer, on
 * a page of `pageOrigin`: from another origin that is, most often, a host
 * without CORS.
 */
export function fetchFailure(url: URL, pageOrigin: string, e: unknown): string {
  const why = e instanceof Error ? e.message : String(e);
  if (url.origin === pageOrigin) return `Mat4 Lab could not download ${url.href}: ${why}`;
  return (
    `Mat4 Lab could not download ${url.href} from another origin (${why}): ` +
    `its host must send Access-Control-Allow-Origin for this page's origin (${pageOrigin}, or *) ` +
    "with every file beside mat4lab.js, and the page's Content-Security-Policy must allow that host"
  );
}

/** What is wrong with how the page's wasm was served, if anything (a notice on each widget). */
export let hostingWarning: string | null = null;

/** The page's build and its compiled wasm: set by compileWasm(). */
export let compiled: Compiled | null = null;
let compiling: Promise<void> | null = null;

/** Downloads and compiles the page's wasm, once (while it streams in). */
export function compileWasm(): Promise<void> {
  compiling ??= (async () => {
    compiled = await fromParent();
    if (compiled) return;
    const build = await chosenBuild();
    // The first instance's glue JS loads while the wasm streams in (loadWasm()
    // imports the same URL, which the module map then has), rather than after
    // the compile. A failure shows there.
    import(/* @vite-ignore */ glueUrl(build, 0).href).catch(() => {});
    const url = wasmUrl(build);
    let response: Response;
    try {
      response = await fetchWithProgress(url);
    } catch (e) {
      throw new Error(fetchFailure(url, location.origin, e), { cause: e });
    }
    if (!response.ok) throw new Error(`Mat4 Lab could not download ${url.pathname}: HTTP ${response.status} ${response.statusText}`);
    // Streaming compilation needs the wasm MIME type. A host that sends
    // another still works, compiled after the download, and is named (the
    // console, and a notice on each widget) so that the author fixes it.
    const wrongType = wasmTypeProblem(url, response.headers.get("Content-Type"));
    let module: WebAssembly.Module;
    if (wrongType) {
      console.warn(wrongType);
      hostingWarning = wrongType;
      module = await WebAssembly.compile(await response.arrayBuffer());
    } else {
      module = await WebAssembly.compileStreaming(response);
    }
    compiled = { build, module };
  })();
  compiling.catch(() => (compiling = null));
  return compiling;
}

/** The page's compiled wasm, once compileWasm() has resolved. */
export function compiledNow(): Compiled {
  if (!compiled) throw new Error("Mat4 Lab: the wasm is not compiled yet");
  return compiled;
}
