// The frame gate. eframe's web runner asks for an animation frame on every
// frame, painting or not, so an idle widget would still cost 60 callbacks a
// second. The loader routes window.requestAnimationFrame through this gate,
// which knows each widget's frames (a request made inside a widget's frame is
// that widget's; the frame hook from Rust claims a frame) and holds the request
// of a widget that is off screen, or idle: no paint in its last IDLE_FRAMES
// frames and no repaint wanted by egui. Input on the widget, set(), resizes and
// theme changes let the held request go. Requests of other code pass through.

import { live } from "./live";

const IDLE_FRAMES = 2;
const nativeRaf = window.requestAnimationFrame.bind(window);
const nativeCancel = window.cancelAnimationFrame.bind(window);

/** One frame request through the gate. */
interface FrameRequest {
  cb: FrameRequestCallback;
  owner: FrameOwner | null;
  nativeId: number;
  gatedId: number;
}

/** The gate's record of the frame callback running now. */
let running: FrameRequest | null = null;
/** Held (or released but not yet run) requests by the id handed out. */
const gated = new Map<number, FrameRequest>();
let nextGatedId = 0x40000000;
let gateInstalled = false;

/** One widget's frame bookkeeping. */
export class FrameOwner {
  onScreen = true;
  wantsMore = true;
  emptyRun = 0;
  painted = false;
  /** Native requestAnimationFrame calls made for this widget. */
  requests = 0;
  held = new Set<FrameRequest>();

  get holding(): boolean {
    return !this.onScreen || document.hidden || (!this.wantsMore && this.emptyRun >= IDLE_FRAMES);
  }

  /** Called from Rust after each UI pass. */
  framePainted(wantsMore: boolean): void {
    this.painted = true;
    this.wantsMore = wantsMore;
    if (running && !running.owner) running.owner = this;
    // A pass outside any frame (eframe runs one on a click) is activity too.
    if (!running) this.release();
  }

  /** Lets the held frame request go (if the widget is on screen). */
  release(): void {
    this.emptyRun = 0;
    if (this.holding) return;
    for (const rec of this.held) schedule(rec);
    this.held.clear();
  }

  /** Drops this owner's frame requests: held ones are dropped, scheduled ones cancelled. */
  drop(): void {
    for (const [id, rec] of gated) {
      if (rec.owner !== this) continue;
      if (rec.nativeId) nativeCancel(rec.nativeId);
      gated.delete(id);
    }
    this.held.clear();
  }
}

function schedule(rec: FrameRequest): void {
  if (rec.owner) rec.owner.requests++;
  rec.nativeId = nativeRaf((t) => runFrame(rec, t));
}

function runFrame(rec: FrameRequest, t: number): void {
  if (rec.gatedId) gated.delete(rec.gatedId);
  const previous = running;
  running = rec;
  if (rec.owner) rec.owner.painted = false;
  try {
    rec.cb(t);
  } finally {
    running = previous;
    const o = rec.owner;
    if (o) o.emptyRun = o.painted ? 0 : o.emptyRun + 1;
  }
}

function gatedRequestAnimationFrame(cb: FrameRequestCallback): number {
  const owner = running?.owner ?? null;
  const rec: FrameRequest = { cb, owner, nativeId: 0, gatedId: 0 };
  if (!owner) {
    schedule(rec);
    return rec.nativeId;
  }
  rec.gatedId = nextGatedId++;
  gated.set(rec.gatedId, rec);
  if (owner.holding) owner.held.add(rec);
  else schedule(rec);
  return rec.gatedId;
}

function gatedCancelAnimationFrame(id: number): void {
  const rec = gated.get(id);
  if (!rec) return nativeCancel(id);
  gated.delete(id);
  rec.owner?.held.delete(rec);
  if (rec.nativeId) nativeCancel(rec.nativeId);
}

/** Routes the page's animation frames through the gate (once), and wakes widgets on page-wide changes. */
export function installGate(): void {
  if (gateInstalled) return;
  gateInstalled = true;
  window.requestAnimationFrame = gatedRequestAnimationFrame;
  window.cancelAnimationFrame = gatedCancelAnimationFrame;
  document.addEventListener("visibilitychange", () => {
    for (const w of live) w._visibilityChanged();
  });
  // Runs before eframe's own listener picks the change up in its next frame.
  window.matchMedia?.("(prefers-color-scheme: dark)").addEventListener?.("change", () => {
    for (const w of live) w._wake();
  });
  // A drag that leaves the widget still belongs to it.
  for (const type of ["pointerup", "pointermove", "touchmove", "touchend"]) {
    document.addEventListener(
      type,
      (e) => {
        if (type === "pointermove" && (e as PointerEvent).buttons === 0) return;
        for (const w of live) w._wake();
      },
      { capture: true, passive: true },
    );
  }
}
