// Mat4 Lab loader: `mount()`, the auto-mount of `[data-mat4lab]` elements, and
// `mountFromQuery()` for embed.html. An ES module with no dependencies and
// nothing inline, so it runs under `script-src 'self' 'wasm-unsafe-eval'`.
// Bundled with the modules beside it into the one dist/mat4lab.js, and its
// types into dist/mat4lab.d.ts.
//
// The wasm is fetched and compiled once per page (on the first mount) and
// shared by every widget (build.ts, instance.ts). Matrices are returned by
// rows: `matrix()[i][j]` is M_ij (the Rust side stores column-major; the
// conversion happens there).
//
// Frames: a widget starts when it scrolls near the viewport (auto-mount; or
// mount(el, { lazy: true }); lazy.ts) and requests no animation frames while
// off screen, hidden, or idle (frames.ts). Each widget keeps its state in
// localStorage unless `persist: false` (storage.ts); each has a hidden HTML
// mirror of its matrix and checks for screen readers (mirror.ts).

import type { Mat4LabWidget } from "./api";
import { chosenBuild, parentShare } from "./build";
import type { Mat4LabOptions } from "./generated";
import { lazyStarts } from "./lazy";
import { datasetOptions, flag, prefersReducedMotion, splitOptions, splitQuery } from "./options";
import { mountWith } from "./start";
import { offerToIframes } from "./turns";

export { version } from "./version";
export type { Mat4LabCheck, Mat4LabEvents, Mat4LabFrameStats, Mat4LabRotation, Mat4LabState, Mat4LabWidget } from "./api";
export type {
  AngleOption,
  AnswerOption,
  Angles3Option,
  BoolOption,
  EulerOrder,
  Lesson,
  Mat4LabOptions,
  Mat4Option,
  MistakeId,
  PanelId,
  ProgressOption,
  QuaternionOption,
  RandomOption,
  Step,
  TaskOption,
  TourStepOption,
  Vec3Option,
  Vec4Option,
} from "./generated";

// Same-origin iframes of this page (embed.html) take the wasm compiled here
// instead of downloading and compiling it again, and start their widgets in
// this page's turns.
offerToIframes();

// The build is picked as soon as the loader runs, not at the first mount: the
// WebGPU adapter request can take a while (it starts the browser's GPU
// process), and so runs while the page still loads. Nothing is downloaded
// before a widget mounts. A same-origin iframe whose page shares its module
// (see parentShare()) asks nothing.
if (!parentShare()) void chosenBuild();

/**
 * Starts a widget in `element` (or the element a selector finds). Never rejects
 * for a bad option: that option keeps its default, and the widget shows and logs
 * a message naming it. Rejects only when the widget cannot run at all (no WebGPU
 * and no WebGL2, or a crash), after showing a readable message in the element.
 */
export async function mount(element: Element | string, options: Mat4LabOptions = {}): Promise<Mat4LabWidget> {
  const { core, persist, lazy } = splitOptions(options, prefersReducedMotion);
  return mountWith(element, { options: core }, persist, lazy, (glue, canvas) => glue.start(canvas, core));
}

/**
 * Like `mount()`, with options from a query string (`"?lesson=axis-angle&angle=30deg"`),
 * parsed as text; or a share link's `"?state=…"` (see `shareLink()`), read exactly.
 * Starts at once unless the query says `lazy=true`, or `defaults.lazy` is
 * true and the query says nothing (embed.html passes `{ lazy: true }`).
 */
export function mountFromQuery(element: Element | string, query: string = location.search, defaults: { lazy?: boolean } = {}): Promise<Mat4LabWidget> {
  const split = splitQuery(query, { lazy: flag(defaults?.lazy, false) }, prefersReducedMotion);
  return mountWith(element, { query: split.query }, split.persist, split.lazy, (glue, canvas) => glue.startFromQuery(canvas, split.query));
}

const AUTO_MOUNTING = Symbol.for("mat4lab.autoMounting");

/**
 * The elements being auto-mounted, by any copy of the loader on this page: a
 * page may load two (`mat4lab.js?v=1` and `mat4lab.js`, or the script and a
 * bundled copy), which are two modules with their own state; the second must
 * not start a widget again in an element the first is starting. (A started
 * one has `element.mat4lab`.)
 */
function autoMounting(): WeakSet<Element> {
  const page = window as unknown as Record<symbol, WeakSet<Element> | undefined>;
  return (page[AUTO_MOUNTING] ??= new WeakSet());
}

/**
 * Mounts every `[data-mat4lab]` element under `root` that has no widget yet, each
 * when it scrolls near the viewport (`data-lazy="false"`: at once); every element's
 * size is reserved, with a download progress bar, until its widget starts.
 */
export async function autoMount(root: ParentNode = document): Promise<Mat4LabWidget[]> {
  const claimed = autoMounting();
  const elements = [...root.querySelectorAll("[data-mat4lab]")].filter((el) => !el.mat4lab && !lazyStarts.has(el) && !claimed.has(el));
  for (const el of elements) claimed.add(el);
  const results = await Promise.allSettled(
    elements.map((el) =>
      mount(el, { lazy: true, ...datasetOptions((el as HTMLElement).dataset) } as Mat4LabOptions).finally(() => claimed.delete(el)),
    ),
  );
  return results.filter((r): r is PromiseFulfilledResult<Mat4LabWidget> => r.status === "fulfilled").map((r) => r.value);
}

/**
 * Resolves with the auto-mounted widgets once every `[data-mat4lab]` element of the
 * page has started or failed (widgets start as they scroll into view).
 */
export const ready: Promise<Mat4LabWidget[]> = new Promise((resolve) => {
  const go = (): void => void autoMount().then(resolve);
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", go, { once: true });
  else go();
});
