// Start turns: the page's first widget starts alone.
//
// The first widget to start (an iframe of the same origin counts: it asks the
// page) starts alone, and the others once it has drawn its first frame, failed,
// gone off screen or been destroyed, or after FIRST_ALONE_MS. Started together,
// each one's start and first UI pass (text layout and glyphs) ran before any
// of them showed: the reader looks at the first widget, and it showed later.
// - WebGPU (the widgets share one device, shared_gpu.rs): the first widget of
//   a page draws sooner, and a page of widgets all on screen is all drawn no
//   later.
// - WebGL2 (a context per widget): the first widget draws sooner; a page of
//   widgets all on screen is all drawn later, since its first widget's start no
//   longer overlaps the others'. A course page starts its widgets as they come
//   into view, so the first one is what a reader waits for.

import { SHARE_KEY, compileWasm, compiledNow } from "./build";

/** How long the other widgets wait at most for the first one's first frame (ms). */
const FIRST_ALONE_MS = 5000;
/** The first widget's turn: a promise resolved when the others may start. */
let firstTurnOver: Promise<void> | null = null;

/**
 * This page's turn for a widget about to start: resolves when it may start,
 * with a function to call once its first frame is drawn (or it will draw
 * none), or with null when nobody waits for it.
 */
export function localTurn(): Promise<(() => void) | null> {
  if (firstTurnOver) return firstTurnOver.then(() => null);
  let over: () => void = () => {};
  firstTurnOver = new Promise<void>((resolve) => (over = resolve));
  setTimeout(over, FIRST_ALONE_MS);
  // A timer, not at once: the first frame is committed before the others'
  // starts take the main thread. (Resolving twice changes nothing.)
  return Promise.resolve(() => void setTimeout(over, 0));
}

/** The turn of a widget about to start (the parent page's, in an iframe that shares its wasm). */
export async function startTurn(): Promise<(() => void) | null> {
  const offered = compiledNow().turn;
  const turn = typeof offered === "function" ? offered : localTurn;
  try {
    const end = await turn();
    return typeof end === "function" ? end : null;
  } catch {
    // The parent page went away: nobody waits.
    return null;
  }
}

/**
 * Offers this page's compiled wasm and start turns to its same-origin iframes
 * (embed.html), which then download and compile nothing (see parentShare())
 * and start their widgets in this page's turns.
 */
export function offerToIframes(): void {
  // A second copy of the loader from this folder (another URL of it, say
  // `mat4lab.js?v=2`) leaves the first one's offer: the iframes then take the
  // wasm that copy compiles for the page's widgets.
  if (Object.prototype.hasOwnProperty.call(window, SHARE_KEY)) return;
  Object.defineProperty(window, SHARE_KEY, {
    value: () =>
      compileWasm().then(() => {
        const c = compiledNow();
        return { build: c.build, module: c.module, turn: c.turn ?? localTurn };
      }),
    configurable: true,
  });
}
