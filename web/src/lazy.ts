// Starting on scroll, and knowing what is on screen.

import type { LiveWidget } from "./live";

/** Started widgets: which are on screen (frames are held for the others). */
export const visibility =
  typeof IntersectionObserver === "function"
    ? new IntersectionObserver((entries) => {
        for (const e of entries) (e.target.mat4lab as LiveWidget | undefined)?._onScreen(e.isIntersecting);
      })
    : null;

/** How near the viewport (px) a widget comes before it starts. */
const NEAR_MARGIN_PX = 200;
/** Elements waiting to start until they come near the viewport. */
export const lazyStarts = new WeakMap<Element, () => void>();
export const nearViewport =
  typeof IntersectionObserver === "function"
    ? new IntersectionObserver(
        (entries) => {
          for (const e of entries) {
            if (!e.isIntersecting) continue;
            nearViewport?.unobserve(e.target);
            const go = lazyStarts.get(e.target);
            lazyStarts.delete(e.target);
            go?.();
          }
        },
        { rootMargin: `${NEAR_MARGIN_PX}px` },
      )
    : null;

/**
 * Whether `element` is shown and within NEAR_MARGIN_PX of the viewport right
 * now (a layout read; reserve() has just made one). Such a widget starts at
 * once instead of at the observer's first callback, which comes only with the
 * page's first rendering and so held the wasm download back. Clipping by a
 * scrolled ancestor is not seen here (the observer sees it): such a widget
 * just starts a little early.
 */
function nearViewportNow(element: Element): boolean {
  const m = NEAR_MARGIN_PX;
  let win: Window = window;
  for (let el: Element = element; ; ) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 && r.height === 0) return false;
    if (!(r.bottom >= -m && r.right >= -m && r.top <= win.innerHeight + m && r.left <= win.innerWidth + m)) return false;
    if (win.parent === win) return true;
    // In an iframe, the iframe must be near its page's viewport too: an iframe
    // further down a course page waits like an inline widget would. A
    // cross-origin page hides the iframe element (null): the observer decides,
    // since it sees the top page's viewport.
    const frame = win.frameElement;
    if (!frame) return false;
    el = frame;
    win = win.parent;
  }
}

/** Waits until `element` comes near the viewport (at once if it is, or without IntersectionObserver). */
export function whenNearViewport(element: Element): Promise<void> {
  if (!nearViewport || nearViewportNow(element)) return Promise.resolve();
  return new Promise((resolve) => {
    lazyStarts.set(element, resolve);
    nearViewport.observe(element);
  });
}
