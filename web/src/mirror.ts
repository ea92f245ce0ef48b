// The accessibility mirror: a visually hidden region, first in the widget's
// Tab order, with the lesson's text (or the author's caption), the task, the
// result matrix as a table (row and column headers, M_ij) and the checks; a
// polite live region, shown while it has the focus. Beside it a status region
// that announces each check of the task once (not each frame or change).
// Everything the author wrote reaches the page as textContent only.

import { VISUALLY_HIDDEN, css } from "./dom";
import { lessonTitle } from "./options";

/** What the mirror shows. */
export interface MirrorContent {
  lesson: string;
  /** The result matrix by rows, or null. */
  rows: number[][] | null;
  /** The checks: [name, value] (a determinant's value, or a residual). */
  checks: [string, number][];
  /** The text, tour step and task (Widget.mirror() in crates/mat4lab-web). */
  text: MirrorText;
  shareLink: () => string;
}

/** What the Rust side says beside the matrix (`mirror_json` in crates/mat4lab-web/src/lib.rs). */
export interface MirrorText {
  /** The author's caption (or a tour step's) in place of the lesson's "What to look at", else the lesson's text. */
  text: string;
  /** Whether `text` is the author's. */
  caption: boolean;
  tour: { step: number; steps: number } | null;
  task: MirrorTask | null;
  /** An open entries task: the matrix and checks are not shown (they would give the answer away). */
  results_hidden?: boolean;
  /** The lesson's inputs are read-only (an open entries task, or `editable: false`). */
  locked?: boolean;
}

/** The task, as the mirror shows it. */
export interface MirrorTask {
  prompt: string;
  mode: "pose" | "entries";
  /** The part an entries task asks for. */
  part: string;
  attempts: number;
  solved: boolean;
  /** The last check's message, or null before one. */
  message: string | null;
  hints: string[];
  /** Whether "Show solution" is offered. */
  can_reveal?: boolean;
}

/** The lines of the mirror's task section, in order. */
export function taskLines(task: MirrorTask): string[] {
  const how =
    task.mode === "pose"
      ? "Task (pose): change the lesson's values until the model reaches the target pose."
      : `Task (entries): type the entries of ${task.part} in the answer grid.`;
  const lines = [how, `Prompt: ${task.prompt}`];
  if (task.message !== null) lines.push(`Last check: ${task.message}`);
  lines.push(`Attempts: ${task.attempts}${task.solved ? " (solved)" : ""}.`);
  task.hints.forEach((h, k) => lines.push(`Hint ${k + 1}: ${h}`));
  return lines;
}

/**
 * What the status region announces after a check: once per check (the attempt
 * number makes each new), with the newest hint after a wrong one.
 */
export function announceText(result: { correct: boolean; attempts: number; message: string; hints: string[] }): string {
  const hint = !result.correct && result.hints.length > 0 ? ` Hint: ${result.hints[result.hints.length - 1]}` : "";
  return `Check ${result.attempts}: ${result.message}${hint}`;
}

/**
 * The status region of the widget in `element` that announces each check
 * (visually hidden, after the mirror; its text changes only on a check).
 */
export function createAnnouncer(element: Element): HTMLElement {
  const status = document.createElement("div");
  status.className = "mat4lab-announce";
  status.setAttribute("role", "status");
  status.setAttribute("aria-live", "polite");
  status.setAttribute("aria-atomic", "true");
  css(status, VISUALLY_HIDDEN);
  element.append(status);
  return status;
}

/** Formats a matrix entry for the mirror: 6 significant digits, tiny values as 0. */
export function entryText(x: number): string {
  if (Math.abs(x) < 5e-13) return "0";
  return String(Number(x.toPrecision(6)));
}

/** How the mirror says a check: a determinant by its value, anything else by its residual. */
export function checkText(name: string, value: number): string {
  return name.startsWith("det") ? `${name} = ${value.toFixed(6)}` : `${name}: residual ${value.toExponential(1)}`;
}

/** The results as the status region says them after a change (debounced by the widget). */
export function resultsText(rows: number[][] | null, checks: [string, number][]): string {
  if (!rows) return "";
  const matrix = rows.map((row, i) => `row ${i}: ${row.map(entryText).join(", ")}`).join("; ");
  return `Result M: ${matrix}. ${checks.map(([n, v]) => checkText(n, v)).join("; ")}`;
}

/**
 * The mirror of the widget in `element` (its first child): its text, then
 * `twin` (the controls, kept across renders so a field keeps the focus), then
 * the results. Shown while it has the focus, and always in the text view
 * (see showTextView).
 */
export function createMirror(element: Element, twin: HTMLElement): HTMLElement {
  const box = document.createElement("div");
  box.className = "mat4lab-mirror";
  box.tabIndex = 0;
  box.setAttribute("role", "region");
  box.append(document.createElement("div"), twin, document.createElement("div"));
  place(box, false);
  box.addEventListener("focusin", () => place(box, true));
  box.addEventListener("focusout", (e) => place(box, box.contains(e.relatedTarget as Node | null)));
  element.prepend(box);
  return box;
}

/** The mirror's styles while it is shown. */
const SHOWN: Record<string, string> = {
  position: "absolute",
  inset: "0 auto auto 0",
  padding: "0.75em",
  "z-index": "10",
  "max-height": "100%",
  "overflow-y": "auto",
  "font-family": "system-ui, sans-serif",
  "line-height": "1.4",
};

/** The colours of the shown mirror, following the widget's theme (`color-scheme` also darkens its native controls). */
const MIRROR_PALETTES = {
  light: { background: "#fff", color: "#111", border: "2px solid #236", "color-scheme": "light" },
  dark: { background: "#1b1b1b", color: "#eee", border: "2px solid #8ab4f8", "color-scheme": "dark" },
  // White on black, as the canvas's contrast theme (21:1), with a yellow frame.
  contrast: { background: "#000", color: "#fff", border: "2px solid #ff0", "color-scheme": "dark" },
} as const;

/** A theme of the shown mirror. */
export type MirrorPalette = keyof typeof MIRROR_PALETTES;

/** Shows the mirror `box` (it has the focus, or the text view is on) or hides it visually. */
function place(box: HTMLElement, focused: boolean): void {
  const view = !!box.dataset.textView;
  const on = view || focused;
  const palette = MIRROR_PALETTES[(box.dataset.palette as MirrorPalette | undefined) ?? "light"] ?? MIRROR_PALETTES.light;
  for (const k of Object.keys(on ? VISUALLY_HIDDEN : { ...SHOWN, ...palette })) box.style.removeProperty(k);
  css(box, on ? { ...SHOWN, ...palette, inset: view ? "0" : SHOWN.inset, "font-size": `${14 * Number(box.dataset.scale ?? 1)}px` } : VISUALLY_HIDDEN);
}

/**
 * Shows the mirror `box` in place of the 3D view (the `text_view` option), at
 * `scale` times the text size and in the colours of `palette`, or hides it again.
 */
export function showTextView(box: HTMLElement, on: boolean, scale: number, palette: MirrorPalette = "light"): void {
  if (on) box.dataset.textView = "1";
  else delete box.dataset.textView;
  box.dataset.scale = String(scale);
  box.dataset.palette = palette;
  place(box, box.contains(document.activeElement));
}

export function renderMirror(box: HTMLElement, { lesson, rows, checks, text, shareLink }: MirrorContent): void {
  const title = lessonTitle(lesson);
  box.setAttribute("aria-label", `Mat4 Lab, ${title}: the lesson's values and results as text and fields`);
  const parts: HTMLElement[] = [];
  const heading = document.createElement("p");
  heading.textContent = `Lesson: ${title}.`;
  parts.push(heading);
  if (text.tour) {
    const p = document.createElement("p");
    p.className = "mat4lab-mirror-tour";
    p.textContent = `Tour: step ${text.tour.step + 1} of ${text.tour.steps}.`;
    parts.push(p);
  }
  // The author's caption (plain text: textContent, never markup), or the lesson's.
  const look = document.createElement("p");
  look.className = "mat4lab-mirror-text";
  look.textContent = text.text;
  parts.push(look);
  if (text.task) {
    const section = document.createElement("div");
    section.className = "mat4lab-mirror-task";
    // Announced once per check by the status region (createAnnouncer), not again here.
    section.setAttribute("aria-live", "off");
    for (const line of taskLines(text.task)) {
      const p = document.createElement("p");
      p.textContent = line;
      section.append(p);
    }
    parts.push(section);
  }
  // The text before the twin's controls, the results after them (the twin itself is not touched).
  const [head, , results] = box.children;
  head.replaceChildren(...parts.splice(0));
  if (text.results_hidden) {
    // An open entries task: the result would give the answer away (as in the canvas).
    const p = document.createElement("p");
    p.className = "mat4lab-mirror-hidden";
    p.textContent = "The result matrix and the checks are hidden until the task is solved.";
    parts.push(p);
  }
  if (rows && !text.results_hidden) {
    const table = document.createElement("table");
    table.className = "mat4lab-mirror-matrix";
    const caption = document.createElement("caption");
    caption.textContent = "The result matrix M (M_ij: row i, column j)";
    const head = document.createElement("tr");
    head.append(document.createElement("td"));
    for (let j = 0; j < 4; j++) {
      const th = document.createElement("th");
      th.scope = "col";
      th.textContent = `column ${j}`;
      head.append(th);
    }
    const thead = document.createElement("thead");
    thead.append(head);
    const tbody = document.createElement("tbody");
    rows.forEach((row, i) => {
      const tr = document.createElement("tr");
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = `row ${i}`;
      tr.append(th);
      row.forEach((x, j) => {
        const td = document.createElement("td");
        td.dataset.value = String(x);
        td.setAttribute("aria-label", `M_${i}${j} = ${entryText(x)}`);
        td.textContent = entryText(x);
        tr.append(td);
      });
      tbody.append(tr);
    });
    table.append(caption, thead, tbody);
    parts.push(table);
  }
  if (checks.length > 0 && !text.results_hidden) {
    const list = document.createElement("ul");
    list.className = "mat4lab-mirror-checks";
    for (const [name, value] of checks) {
      const li = document.createElement("li");
      li.textContent = checkText(name, value);
      list.append(li);
    }
    parts.push(list);
  }
  // The share action, for keyboard and screen-reader users (and anyone who tabs here).
  const share = document.createElement("p");
  const button = document.createElement("button");
  button.type = "button";
  button.className = "mat4lab-copy-link";
  button.textContent = "Copy a link to this view";
  const status = document.createElement("span");
  status.setAttribute("role", "status");
  button.addEventListener("click", () => {
    const link = shareLink();
    // No clipboard (permissions, an insecure origin): show the link to copy by hand.
    const shown = (): void => void (status.textContent = ` ${link}`);
    const copying = navigator.clipboard?.writeText(link);
    if (copying) copying.then(() => void (status.textContent = " Copied."), shown);
    else shown();
  });
  share.append(button, status);
  parts.push(share);
  results.replaceChildren(...parts);
}
