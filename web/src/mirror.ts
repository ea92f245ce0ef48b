// The accessibility mirror: a visually hidden region, first in the widget's
// Tab order, with the result matrix as a table (row and column headers, M_ij)
// and the checks; a polite live region, shown while it has the focus.

import { VISUALLY_HIDDEN, css } from "./dom";
import { lessonTitle } from "./options";

/** What the mirror shows. */
export interface MirrorContent {
  lesson: string;
  /** The result matrix by rows, or null. */
  rows: number[][] | null;
  /** The checks: [name, value] (a determinant's value, or a residual). */
  checks: [string, number][];
  shareLink: () => string;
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

/** The mirror of the widget in `element` (its first child). */
export function createMirror(element: Element): HTMLElement {
  const box = document.createElement("div");
  box.className = "mat4lab-mirror";
  box.tabIndex = 0;
  box.setAttribute("role", "region");
  box.setAttribute("aria-live", "polite");
  const hidden = (): void => {
    for (const k of ["inset", "padding", "background", "color", "z-index", "max-height", "overflow-y", "border"]) {
      box.style.removeProperty(k);
    }
    css(box, VISUALLY_HIDDEN);
  };
  const shown = (): void => {
    for (const k of Object.keys(VISUALLY_HIDDEN)) box.style.removeProperty(k);
    css(box, {
      position: "absolute",
      inset: "0 auto auto 0",
      padding: "0.75em",
      background: "#fff",
      color: "#111",
      border: "2px solid #236",
      "z-index": "10",
      "max-height": "100%",
      "overflow-y": "auto",
      font: "14px/1.4 system-ui, sans-serif",
    });
  };
  hidden();
  box.addEventListener("focusin", shown);
  box.addEventListener("focusout", hidden);
  element.prepend(box);
  return box;
}

export function renderMirror(box: HTMLElement, { lesson, rows, checks, shareLink }: MirrorContent): void {
  const title = lessonTitle(lesson);
  box.setAttribute("aria-label", `Mat4 Lab, ${title}: the matrix and checks as text`);
  const parts: HTMLElement[] = [];
  const heading = document.createElement("p");
  heading.textContent = `Lesson: ${title}.`;
  parts.push(heading);
  if (rows) {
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
  if (checks.length > 0) {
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
  box.replaceChildren(...parts);
}
