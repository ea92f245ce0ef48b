// Input guards: what the loader keeps from eframe, or adds, so that a widget
// behaves as a part of a course page rather than as the whole page.

import { KEYBOARD_HINT, NOTICE_MS, showNotice } from "./dom";

// ---------------------------------------------------------------------------
// No focus grab on start.
//
// eframe focuses its hidden text input as an app starts ("focus the app on
// startup"): right for an app that is the whole page, wrong for a widget in a
// course page. Each start took the keyboard from whatever the reader was in
// (an answer field of the LMS, which got a blur and lost the keys typed next,
// or the page itself, so Tab went on from inside the last widget started), and
// a screen reader was moved into the widget unasked. While a widget starts,
// focus() on an element inside it does nothing unless the focus is already in
// that widget; the reader's own clicks and Tab focus it as before.

/** Elements whose widget is starting, with how many starts of each run now. */
const focusGuarded = new Map<Element, number>();
const nativeFocus = HTMLElement.prototype.focus;

function guardedFocus(this: HTMLElement, ...args: Parameters<HTMLElement["focus"]>): void {
  for (const element of focusGuarded.keys()) {
    if (element.contains(this) && !element.contains(document.activeElement)) return;
  }
  return nativeFocus.apply(this, args);
}

/** Runs `start` (a widget's start in `element`) with focus() inside `element` guarded. */
export async function withoutFocusGrab<T>(element: Element, start: () => Promise<T>): Promise<T> {
  if (focusGuarded.size === 0) HTMLElement.prototype.focus = guardedFocus;
  focusGuarded.set(element, (focusGuarded.get(element) ?? 0) + 1);
  try {
    return await start();
  } finally {
    const n = (focusGuarded.get(element) ?? 1) - 1;
    if (n > 0) focusGuarded.set(element, n);
    else focusGuarded.delete(element);
    // (Unless other code of the page has replaced focus() meanwhile.)
    if (focusGuarded.size === 0 && HTMLElement.prototype.focus === guardedFocus) HTMLElement.prototype.focus = nativeFocus;
  }
}

// ---------------------------------------------------------------------------
// The wheel, touch and the keyboard over a running widget.

/** What a swipe does over a widget that does not have the focus (see InputGuards' onTouch). */
const TOUCH_HINT = "Swipes scroll the page: tap the widget first to use it";
/** The touch events (and touch pointers) a widget without the focus keeps from eframe. */
const TOUCH_EVENTS = ["touchstart", "touchmove", "touchend", "touchcancel", "pointerdown", "pointermove", "pointerup", "pointercancel"];
/** What the wheel does over a widget that does not have the focus (see InputGuards' onWheel). */
const WHEEL_HINT = "The wheel scrolls the page: click the widget first (or hold Ctrl) to zoom or scroll in it";

/** Events on a widget's element after which eframe needs a frame. */
export const INPUT_EVENTS = [
  "pointerdown", "pointermove", "pointerup", "pointerleave", "pointerout", "mousemove", "mouseleave",
  "wheel", "touchstart", "keydown", "keyup", "input", "compositionend", "paste", "copy", "cut",
  "focus", "blur", "focusin", "focusout", "dragover", "drop",
];

/** The parts of a widget the guards look at (they change when its graphics restart). */
export interface GuardedParts {
  /** The widget's canvas now. */
  canvas(): HTMLCanvasElement;
  /** Its accessibility mirror. */
  mirror(): Element;
  /** eframe's hidden text input (focused while a field is edited), or null. */
  agent(): Element | null;
}

/**
 * The listeners of one widget's element: the input that wakes its frames
 * (`onInput`), and the wheel, touch and keyboard guards, in this order (a
 * guard that stops an event registers before the input listener, so a wheel
 * or swipe that scrolls the page wakes nothing; the keyboard's after it).
 */
export class InputGuards {
  /** When the wheel hint was last shown (ms, performance.now()). */
  #wheelHintAt = -Infinity;
  /** When the touch hint was last shown (ms, performance.now()). */
  #touchHintAt = -Infinity;
  /** Escape was the last key pressed in the canvas: the next Tab leaves the widget. */
  #escaped = false;

  constructor(
    private readonly element: Element,
    private readonly parts: GuardedParts,
    private readonly onInput: () => void,
  ) {}

  // The wheel scrolls the page. eframe prevents the default of every wheel
  // event over the canvas, so a course page stopped scrolling wherever a
  // widget passed under the pointer (a Chromebook's touchpad scrolls with
  // wheel events too). Now, as with embedded maps, the wheel goes to the widget
  // only while the focus is in it (after a click or Tab) or with Ctrl held (a
  // touchpad's pinch); otherwise it scrolls the page, and a hint says how to zoom.
  #onWheel = (e: WheelEvent): void => {
    if (e.ctrlKey || e.metaKey || this.element.contains(document.activeElement)) return;
    if (e.target !== this.parts.canvas()) return;
    e.stopImmediatePropagation();
    const now = performance.now();
    if (now - this.#wheelHintAt > NOTICE_MS) {
      this.#wheelHintAt = now;
      showNotice(this.element, WHEEL_HINT);
    }
  };

  // Touch, likewise: eframe prevents the default of touchstart and touchmove
  // over its canvas, so a swipe over a widget never scrolled the page (on a
  // phone, where a widget is the page's width, there was nowhere else to
  // swipe). While the focus is not in the widget, its touches (and touch
  // pointers) are kept from eframe: a swipe scrolls the page, and a tap only
  // focuses the widget (the browser's own focus on tap), after which touch
  // works the widget as before.
  #onTouch = (e: Event): void => {
    if (e.target !== this.parts.canvas() || this.element.contains(document.activeElement)) return;
    if (e.type.startsWith("pointer") && (e as PointerEvent).pointerType !== "touch") return;
    e.stopImmediatePropagation();
    const now = performance.now();
    if ((e.type === "touchstart" || e.type === "pointerdown") && now - this.#touchHintAt > NOTICE_MS) {
      this.#touchHintAt = now;
      showNotice(this.element, TOUCH_HINT);
    }
  };

  // No keyboard trap (WCAG 2.1.2). While the canvas has the focus, eframe keeps
  // Tab from the browser, for egui's own Tab order through the controls, so
  // Tab alone never left the widget. Escape, then Tab (or Shift+Tab), now
  // leaves it: the Tab goes to the browser and not to eframe. Said in the
  // canvas's label and shown when the canvas gets the focus from the keyboard.
  #onKeyDown = (e: KeyboardEvent): void => {
    if (e.target === this.parts.mirror() || !(e.target instanceof Node) || !this.element.contains(e.target)) return;
    if (e.key === "Escape") {
      this.#escaped = true;
    } else if (e.key === "Tab" && this.#escaped) {
      this.#escaped = false;
      e.stopImmediatePropagation();
    } else if (!["Shift", "Control", "Alt", "Meta"].includes(e.key)) {
      this.#escaped = false;
    }
  };

  /** The hint, when the keyboard brings the focus to the canvas from another element. */
  #onFocusIn = (e: FocusEvent): void => {
    // eframe moves the focus between the canvas and its text input (through
    // none, when it blurs one first) as fields are edited: that is not coming in.
    const from = e.relatedTarget;
    const canvas = this.parts.canvas();
    if (!from || from === canvas || from === this.parts.agent()) return;
    if (e.target === canvas && canvas.matches(":focus-visible")) showNotice(this.element, KEYBOARD_HINT);
  };

  /** The focus went to an element outside the widget: an Escape pressed before no longer counts. */
  #onFocusOut = (e: FocusEvent): void => {
    if (e.relatedTarget instanceof Node && !this.element.contains(e.relatedTarget)) this.#escaped = false;
  };

  /** Adds the listeners to the element. */
  attach(): void {
    const element = this.element;
    // Before the input listeners: a wheel or swipe that scrolls the page wakes nothing.
    element.addEventListener("wheel", this.#onWheel as EventListener, { capture: true, passive: true });
    for (const type of TOUCH_EVENTS) element.addEventListener(type, this.#onTouch, { capture: true, passive: true });
    for (const type of INPUT_EVENTS) element.addEventListener(type, this.onInput, { capture: true, passive: true });
    element.addEventListener("keydown", this.#onKeyDown as EventListener, { capture: true });
    element.addEventListener("focusin", this.#onFocusIn as EventListener);
    element.addEventListener("focusout", this.#onFocusOut as EventListener);
  }

  /** Removes them. */
  detach(): void {
    const element = this.element;
    for (const type of INPUT_EVENTS) element.removeEventListener(type, this.onInput, { capture: true });
    element.removeEventListener("wheel", this.#onWheel as EventListener, { capture: true });
    for (const type of TOUCH_EVENTS) element.removeEventListener(type, this.#onTouch, { capture: true });
    element.removeEventListener("keydown", this.#onKeyDown as EventListener, { capture: true });
    element.removeEventListener("focusin", this.#onFocusIn as EventListener);
    element.removeEventListener("focusout", this.#onFocusOut as EventListener);
  }
}
