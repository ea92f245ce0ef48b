// Print: under @media print a widget prints its accessibility mirror (lesson
// title, text, task, the result matrix as a table, the checks) and an image of
// its canvas's last frame, never the canvas itself (printed, it is an empty
// box), and no widget is cut across pages.
//
// The image: neither backend keeps its drawing buffer after a frame is shown
// (eframe asks no preserveDrawingBuffer; a WebGPU canvas's texture expires):
// read outside its frame, the canvas is transparent on both, in Chromium. And
// the print is laid out right after `beforeprint`, before any frame. So the
// widget copies its canvas ahead, in the microtask right after a paint (the
// frame's buffer is still there): after a settled frame that followed changes,
// every SNAP_PASSES passes while it animates, and after the frame a print asks
// for (`beforeprint`, the print media query), which a later print shows. The
// copy is a 2D canvas, in the page while it prints, in place of the widget's
// (a data: or blob: <img> would break a strict CSP's img-src). A canvas that reads blank is not copied:
// the copy stays the last good one, or there is none and the table alone prints.

const SNAP_PASSES = 300;

const CSS = `@media print{
.mat4lab-host{height:auto!important;overflow:visible!important;break-inside:avoid;page-break-inside:avoid}
.mat4lab-canvas,.mat4lab-host>input,.mat4lab-loading,.mat4lab-notice,.mat4lab-paused,.mat4lab-copy-link,.mat4lab-twin{display:none!important}
.mat4lab-mirror{position:static!important;width:auto!important;height:auto!important;max-height:none!important;border:0!important;overflow:visible!important;clip:auto!important;white-space:normal!important;padding:0 .5em;font:11pt/1.4 system-ui,sans-serif;color:#000}
.mat4lab-mirror table{border-collapse:collapse}
.mat4lab-mirror th,.mat4lab-mirror td{border:1px solid #888;padding:1px 6px;text-align:right}
.mat4lab-print-view[width]:not([width="0"]){display:block!important;max-width:100%;max-height:9cm;margin:0 .5em .5em}}`;

const views = new Set<PrintView>();
let printing = false;
let probe: CanvasRenderingContext2D | null = null;

const printMedia = matchMedia("print");

function printAll(on: boolean): void {
  printing = on;
  for (const v of views) v.print(on);
}

function install(): void {
  if (probe) return;
  probe = document.createElement("canvas").getContext("2d", { willReadFrequently: true });
  try {
    const sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
    document.adoptedStyleSheets = [...document.adoptedStyleSheets, sheet];
  } catch {
    // No constructable stylesheets: the page prints as before.
  }
  addEventListener("beforeprint", () => printAll(true));
  addEventListener("afterprint", () => printAll(printMedia.matches));
  printMedia.addEventListener?.("change", (e) => printAll(e.matches));
}

/** Whether `source` reads as one colour (a cleared or expired drawing buffer). */
function blank(source: HTMLCanvasElement): boolean {
  const p = probe!;
  p.canvas.width = p.canvas.height = 8;
  p.drawImage(source, 0, 0, 8, 8);
  const d = new Uint32Array(p.getImageData(0, 0, 8, 8).data.buffer);
  return d.every((x) => x === d[0]);
}

/** One widget's printed copy of its canvas: a 2D canvas (a data: or blob: <img> breaks a strict CSP's img-src). */
export class PrintView {
  readonly snap = document.createElement("canvas");
  #mirror: HTMLElement;
  #canvas: () => HTMLCanvasElement;
  #wake: () => void;
  #dirty = true;
  #want = false;
  #passes = 0;

  constructor(mirror: HTMLElement, canvas: () => HTMLCanvasElement, wake: () => void) {
    install();
    this.#mirror = mirror;
    this.#canvas = canvas;
    this.#wake = wake;
    const snap = this.snap;
    snap.className = "mat4lab-print-view";
    snap.setAttribute("role", "img");
    snap.setAttribute("aria-label", "The 3D view, as last drawn");
    snap.width = snap.height = 0;
    snap.style.display = "none";
    views.add(this);
  }

  /** Called after each UI pass, before its paint. */
  painted(wantsMore: boolean): void {
    if (wantsMore) this.#dirty = true;
    if (this.#want || (this.#dirty && !wantsMore) || ++this.#passes > SNAP_PASSES) {
      this.#want = false;
      queueMicrotask(() => this.#grab());
    }
  }

  #grab(): void {
    const c = this.#canvas();
    if (!c.isConnected || !c.width || !c.height || blank(c)) return;
    this.snap.width = c.width;
    this.snap.height = c.height;
    this.snap.getContext("2d")!.drawImage(c, 0, 0);
    this.#dirty = false;
    this.#passes = 0;
    if (printing) this.#mirror.after(this.snap);
  }

  /**
   * A print starts: the copy goes into the page (only while printing: the page's
   * own `canvas` selectors see one canvas), and a fresh one after the next frame.
   * It ends: the copy leaves.
   */
  print(on: boolean): void {
    if (!on) return this.snap.remove();
    if (this.snap.width) this.#mirror.after(this.snap);
    this.#want = true;
    this.#wake();
  }

  drop(): void {
    views.delete(this);
    this.snap.remove();
  }
}
