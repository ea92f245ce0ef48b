// Wasm instances: the inline widgets of a page share one (one download, one
// compile, one memory). The wasm is built with panic = abort, so after a panic
// that instance cannot be trusted: the widget that panicked shows the message
// with a Reload button, and every other widget of the instance is started
// again, with its last state, on a fresh instance (the glue module imported
// again under another URL, so its module globals are new, and instantiated
// from the already compiled WebAssembly.Module: nothing is downloaded or
// compiled twice but the glue JS). The same restart, on the same instance,
// follows a lost GPU device or WebGL context.

import { compileWasm, compiledNow, fetchFailure, glueUrl } from "./build";
import { showCrash } from "./dom";
import type { LiveWidget } from "./live";

/** The Rust `Widget` of mat4lab-web (crates/mat4lab-web/src/web.rs), as wasm-bindgen exports it. */
export interface RustWidget {
  id(): number;
  backend(): "webgpu" | "webgl2";
  messages(): string[];
  matrix(): number[][] | null;
  /** The rotation forms as JSON text, or undefined when the block is no rotation. */
  rotation(): string | undefined;
  /** The checks as JSON: [name, value] pairs. */
  checks(): string;
  /** The state as JSON. */
  state(): string;
  set(options: unknown): void;
  replace(options: unknown): string[];
  replaceFromQuery(query: string): string[];
  shareQuery(): string;
  setVisible(visible: boolean): void;
  setPrefersContrast(prefers: boolean): void;
  requestRepaint(): void;
  setChangeListener(listener: ((stateJson: string) => void) | null): void;
  setCheckListener(listener: ((resultJson: string, stateJson: string) => void) | null): void;
  /** The task's check, as JSON text (throws naming `task` without one). */
  check(): string;
  showSolution(): void;
  resetTask(): void;
  /** What the mirror says beside the matrix, as JSON text (see MirrorText in mirror.ts). */
  mirror(): string;
  setFrameListener(listener: ((wantsMore: boolean) => void) | null): void;
  setDeviceLostListener(listener: ((message: string) => void) | null): void;
  darkMode(): boolean;
  firstFrameMs(): number | undefined;
  __testPanic(): void;
  destroy(): void;
  free(): void;
}

/** A glue module of wasm-bindgen (mat4lab_web_<build>.js). */
export interface Glue {
  default(init: { module_or_path: WebAssembly.Module }): Promise<unknown>;
  setPanicListener(listener: (message: string, id: number | undefined) => void): void;
  start(canvas: HTMLCanvasElement, options: unknown): Promise<RustWidget>;
  startFromQuery(canvas: HTMLCanvasElement, query: string): Promise<RustWidget>;
}

/** One wasm instance and the widgets running on it. */
export class Instance {
  /** Set by the panic listener: nothing may call into this instance any more. */
  dead = false;
  /** Running widgets by their Rust id (Widget.id()). */
  widgets = new Map<number, LiveWidget>();
  /** Elements whose widget is starting on this instance (no id yet). */
  starting = new Set<Element>();

  constructor(
    readonly glue: Glue,
    readonly n: number,
  ) {}
}

/** The instance new widgets start on (a promise of an Instance); a fresh one after a panic. */
let instanceReady: Promise<Instance> | null = null;
/** Instances created so far (the n-th one imports its glue as `…js?instance=n`). */
let instanceCount = 0;

/** The instance new widgets start on: the current one, or a fresh one after a panic. */
export function loadWasm(): Promise<Instance> {
  if (!instanceReady) {
    const ready = (async () => {
      await compileWasm();
      const compiled = compiledNow();
      const n = instanceCount++;
      // Relative to this module (the loader), wherever it is hosted.
      const url = glueUrl(compiled.build, n);
      let glue: Glue;
      try {
        glue = (await import(/* @vite-ignore */ url.href)) as Glue;
      } catch (e) {
        throw new Error(fetchFailure(url, location.origin, e), { cause: e });
      }
      await glue.default({ module_or_path: compiled.module });
      const inst = new Instance(glue, n);
      glue.setPanicListener((message, id) => onPanic(inst, message, id));
      return inst;
    })();
    ready.catch(() => {
      if (instanceReady === ready) instanceReady = null;
    });
    instanceReady = ready;
  }
  return instanceReady;
}

/**
 * The panic listener of instance `inst`, called inside the panicking wasm code
 * with its message and the id of the widget that was running (if known). Marks
 * the instance dead at once; the rest runs after the wasm call has unwound.
 */
function onPanic(inst: Instance, message: string, id: number | undefined): void {
  if (inst.dead) return;
  inst.dead = true;
  // New widgets, and the restarted ones, go to a fresh instance.
  instanceReady = null;
  const text =
    `Mat4 Lab stopped after an internal error (${message}). ` +
    "Reload the page to start it again.";
  console.error(text);
  const culprit = id === undefined ? undefined : inst.widgets.get(id);
  queueMicrotask(() => {
    if (culprit) culprit._crashed(text);
    // A panic outside any running widget: one that was starting.
    else for (const element of inst.starting) showCrash(element, text);
    const others = [...inst.widgets.values()].filter((w) => w !== culprit);
    if (others.length > 0) {
      console.warn(`Mat4 Lab: restarting ${others.length} other widget(s) of this page on a fresh wasm instance, with their state`);
    }
    for (const w of others) void w._restart("panic");
  });
}
