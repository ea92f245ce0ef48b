// The operable accessible twin (issue #34): native HTML controls for every
// input of the lesson, the settings, the tour and the task, in the widget's
// accessibility mirror. They are generated from the option table (CONTROLS in
// generated.ts: each key's label, control and lessons), and a value goes
// through the core's set(), on Enter and on leaving the field, as typing it in
// the canvas would: a rejected value is marked on its field (aria-invalid,
// the core's message as its description), said in the status region, and
// changes nothing. A refused field's text is kept, and goes with the next
// field applied (as the canvas's basis lesson takes a pair once both are
// typed): one component or entry at a time could not make another unit vector
// or orthonormal pair otherwise. Everything reaches the page as textContent
// or value only.

import { LOADER_URL } from "./build";
import { CONTROLS, LESSONS, PRESETS } from "./generated";
import { type MirrorText, entryText } from "./mirror";
import { lessonTitle } from "./options";
import { version } from "./version";

/** What the twin needs of its widget. */
export interface TwinHost {
  /** Applies `options` as the student's own change; the core's message when it refuses them, else null. */
  apply(options: Record<string, unknown>): string | null;
  /** A task action, as the canvas's buttons do. */
  act(action: "check" | "showSolution" | "resetTask"): void;
  /** Says `text` in the widget's status region. */
  say(text: string): void;
}

/** The core's state (state()) as the twin reads it, by key. */
type State = Record<string, any>;

/** The parts of the mirror's text (MirrorText) that the twin reads. */
export type TwinText = Pick<MirrorText, "tour" | "task" | "locked">;

const NUMBER = /^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i;

/** An angle typed in a field shown in `unit`: a bare number is in that unit; any other text (30°, pi/6) goes to the core as is. */
export function angleValue(text: string, unit: string): number | string {
  const t = text.trim();
  if (!NUMBER.test(t)) return t;
  return unit === "rad" ? Number(t) : `${t}deg`;
}

/** How a field names the angle unit `unit`. */
const unitName = (unit: string): string => (unit === "rad" ? "radians" : "degrees");

/** An angle in radians, shown in `unit`. */
export function angleText(rad: number, unit: string): string {
  return entryText(unit === "rad" ? rad : (rad * 180) / Math.PI);
}

/** The text of one component or entry: a single token, else an Error naming what is expected. */
export function oneValue(text: string): string {
  const t = text.trim();
  if (t === "" || /[\s,;]/.test(t)) throw new Error(`expected one number, such as 0.5, got "${t}"`);
  return t;
}

/** The value at `path` in the state's `key`. */
const at = (s: State, key: string, path: (string | number)[]): any => path.reduce((v, p) => v?.[p], s[key]);

/** Sets `value` at `path` (not empty) in `root`. */
export function setAt(root: any, path: (string | number)[], value: unknown): void {
  let o = root;
  for (const p of path.slice(0, -1)) o = o[p];
  o[path[path.length - 1]] = value;
}

/**
 * A value with typed texts in it, as the core's option takes it: a vector (or
 * three angles) as "x y z", a matrix as rows split by ";", steps step by step.
 */
export function encode(v: any): any {
  if (Array.isArray(v)) {
    if (v.some((x) => x !== null && typeof x === "object" && !Array.isArray(x))) return v.map(encode);
    return v.map((x) => (Array.isArray(x) ? x.join(" ") : String(x))).join(Array.isArray(v[0]) ? "; " : " ");
  }
  return v !== null && typeof v === "object" ? Object.fromEntries(Object.entries(v).map(([k, x]) => [k, encode(x)])) : v;
}

/** The explore lesson's new steps, by kind (the canvas's "Add" buttons). */
const NEW_STEPS: Record<string, object> = {
  "axis-angle": { kind: "axis-angle", axis: [0, 0, 1], angle: "30deg" },
  translate: { kind: "translate", translation: [1, 0, 0] },
  basis: { kind: "basis", u: [1, 0, 0], v: [0, 1, 0], a: [0, 1, 0], b: [0, 0, 1] },
  matrix: { kind: "matrix", m: [[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] },
};

const AXES = ["x", "y", "z", "w"];

/** One field: how it shows the state, and what its text sets. */
interface Field {
  el: HTMLInputElement | HTMLSelectElement;
  label: string;
  read(s: State): string;
  /** The text last shown or applied. */
  last: string;
  /** The key and the path in its value that a text field sets (selects and checkboxes: none). */
  key?: string;
  path?: (string | number)[];
  /** The value its text sets at `path` (throws, naming what is expected, when the text cannot be one). */
  value?(text: string, s: State): unknown;
}

let uid = 0;

export class Twin {
  /** The twin's element, in the mirror between its text and its results. */
  readonly root: HTMLElement = document.createElement("div");
  #host: TwinHost;
  #fields: Field[] = [];
  /** The text fields whose texts were refused, kept for the next one applied. */
  #pending = new Set<Field>();
  #state: State = {};
  #shape = "";

  constructor(host: TwinHost) {
    this.#host = host;
    this.root.className = "mat4lab-twin";
    // Leaving a field shows what the core made of it.
    this.root.addEventListener("focusout", () => queueMicrotask(() => this.#sync()));
  }

  /** Shows `state`: rebuilt when the controls it needs changed, else each field's value (not the one being edited). */
  update(state: State, text: TwinText): void {
    this.#state = state;
    const t = state.task;
    const task = text.task;
    const shape = JSON.stringify([
      state.lesson, state.angle_unit, state.euler_order, text.tour, text.locked, t?.blanks,
      task && [task.mode, task.part, task.solved, task.can_reveal],
      (state.steps ?? []).map((s: State) => [s.kind, s.of?.kind]),
    ]);
    if (shape !== this.#shape) {
      this.#shape = shape;
      // The control that had the focus keeps it (by its name) in the new ones.
      const name = (e: Element | null): string | null | undefined => e && (e.getAttribute("aria-label") ?? e.textContent);
      const focused = this.root.contains(document.activeElement) ? name(document.activeElement) : null;
      this.#fields = [];
      this.#pending.clear();
      this.root.replaceChildren(...this.#build(state, text));
      // (Else the mirror itself: the focus stays in the twin, which stays shown.)
      if (focused) ([...this.root.querySelectorAll<HTMLElement>("input, select, button")].find((e) => name(e) === focused) ?? this.root.parentElement)?.focus();
    }
    this.#sync();
  }

  #sync(): void {
    for (const f of this.#fields) {
      if (f.el === document.activeElement || f.el.getAttribute("aria-invalid")) continue;
      f.last = f.read(this.#state);
      if (f.el.type === "checkbox") (f.el as HTMLInputElement).checked = f.last === "true";
      else f.el.value = f.last;
    }
  }

  #build(s: State, text: TwinText): HTMLElement[] {
    const out: HTMLElement[] = [];
    const locked = !!text.locked;
    if (text.tour) {
      const { step, steps } = text.tour;
      out.push(group("Tour", [
        button("Previous step", step === 0, () => this.#apply("Tour", { tour_step: step - 1 })),
        button("Next step", step + 1 >= steps, () => this.#apply("Tour", { tour_step: step + 1 })),
      ]));
    }
    if (text.task) out.push(this.#task(s, text.task));
    const inputs: HTMLElement[] = [];
    const settings: HTMLElement[] = [];
    const unit = s.angle_unit;
    for (const [key, label, control, lessons, choices] of CONTROLS) {
      if (lessons && !lessons.includes(s.lesson)) continue;
      const into = lessons ? inputs : settings;
      if (control === "vector3" || control === "vector4") into.push(this.#vector(label, key, [], locked));
      else if (control === "angle") into.push(this.#angle(`${label} (${unitName(unit)})`, key, [], locked));
      else if (control === "matrix4") into.push(this.#matrix(label, key, [], locked));
      else if (control === "angles3") {
        into.push(group(label, [0, 1, 2].map((k) =>
          this.#angle(`${label}, ${k + 1}: about ${s.euler_order[k].toUpperCase()} (${unitName(unit)})`, key, [k], locked))));
      } else if (control === "steps") into.push(this.#steps(s, locked));
      else if (control === "boolean") into.push(this.#check(label, key));
      else {
        const names = control === "lesson" ? LESSONS.map((l) => l.id) : (choices ?? []);
        const shown = (n: string): string => (control === "lesson" ? lessonTitle(n) : control === "text-scale" ? `${Number(n) * 100} %` : n);
        into.push(this.#select(label, key, names, shown, control === "lesson" && !!s.task));
      }
    }
    // The canvas's "Start from:" examples, while the inputs may change.
    const presets = locked ? [] : PRESETS.filter((p) => p[0] === s.lesson);
    if (presets.length) {
      out.push(group("Start from", presets.map(([, label, hint, set]) => {
        const b = button(label, false, () => this.#preset(label, set));
        if (hint) b.title = hint;
        return b;
      })));
    }
    if (inputs.length) out.push(group(locked ? "Inputs of the lesson (read-only now)" : "Inputs of the lesson", inputs));
    // The About part of the canvas's Settings menu.
    const about = document.createElement("p");
    const notices = document.createElement("a");
    notices.href = new URL("THIRD-PARTY-NOTICES.html", LOADER_URL).href;
    notices.target = "_blank";
    notices.textContent = "Third-party notices";
    about.append(`Mat4 Lab ${version}, license MIT OR Apache-2.0. `, notices);
    out.push(group("Settings", [...settings, about]));
    return out;
  }

  /** The task's controls: an entries task's blanks, Check, Show solution, Start again. */
  #task(s: State, task: NonNullable<TwinText["task"]>): HTMLElement {
    const parts: HTMLElement[] = [];
    if (task.mode === "entries") {
      const blanks: [number, number][] = s.task.blanks ?? [0, 1, 2, 3].flatMap((i) => [0, 1, 2, 3].map((j) => [i, j] as [number, number]));
      for (const [i, j] of blanks) {
        const label = `Answer ${task.part}, row ${i}, column ${j}`;
        parts.push(this.#text(label, `row ${i}, column ${j}`, "answer", [i, j], (st) => String(st.answer?.[i]?.[j] ?? ""), (t) => (t.trim() === "" ? null : oneValue(t)), task.solved));
      }
    }
    parts.push(button("Check", false, () => this.#host.act("check")));
    if (task.can_reveal) parts.push(button("Show solution", false, () => this.#host.act("showSolution")));
    parts.push(button("Start again", false, () => this.#host.act("resetTask")));
    return group("Task", parts);
  }

  /** The explore lesson's steps: each one's fields, Remove, Move up and down; then Add. */
  #steps(s: State, locked: boolean): HTMLElement {
    const steps: State[] = s.steps ?? [];
    // The steps as they are when a button is pressed (edited since the build).
    const now = (): State[] => this.#state.steps ?? [];
    const set = (list: unknown[]): void => this.#apply("Steps", { steps: list });
    const parts = steps.map((step, k) => {
      const name = `Step ${k + 1}`;
      const path: (string | number)[] = [k];
      let inner = step;
      let title = `${name}: ${step.kind}`;
      if (step.kind === "inverse") {
        inner = step.of;
        path.push("of");
        title += ` of ${inner.kind}`;
      }
      const fields: HTMLElement[] = [];
      for (const f of ["axis", "translation", "u", "v", "a", "b"]) {
        if (f in inner) fields.push(this.#vector(`${name}, ${f}`, "steps", [...path, f], locked));
      }
      if ("angle" in inner) fields.push(this.#angle(`${name}, angle (${unitName(s.angle_unit)})`, "steps", [...path, "angle"], locked));
      if ("m" in inner) fields.push(this.#matrix(`${name}, M`, "steps", [...path, "m"], locked));
      const move = (to: number): void => {
        const list = [...now()];
        list.splice(to, 0, ...list.splice(k, 1));
        set(list);
      };
      fields.push(
        button(`Move ${name} up`, locked || k === 0, () => move(k - 1)),
        button(`Move ${name} down`, locked || k === steps.length - 1, () => move(k + 1)),
        button(`Remove ${name}`, locked, () => set(now().filter((_, i) => i !== k))),
      );
      return group(title, fields);
    });
    const kind = document.createElement("select");
    kind.setAttribute("aria-label", "Kind of the new step");
    for (const k of [...Object.keys(NEW_STEPS), "inverse"]) kind.append(new Option(k === "inverse" ? "inverse of the last step" : k, k));
    parts.push(group("New step", [kind, button("Add step", locked, () => {
      const k = kind.value;
      const steps = now();
      if (k === "inverse" && steps.length === 0) return this.#host.say("Add step: not applied: an inverse needs a step before it; add one first");
      set([...steps, k === "inverse" ? { kind: "inverse", of: steps[steps.length - 1] } : NEW_STEPS[k]]);
    })]));
    return group("Steps, in time order", parts);
  }

  #vector(label: string, key: string, path: (string | number)[], locked: boolean): HTMLElement {
    const n = at(this.#state, key, path)?.length ?? 3;
    return group(label, AXES.slice(0, n).map((c, k) =>
      this.#text(`${label}, ${c}`, c, key, [...path, k], (s) => entryText(at(s, key, path)[k]), oneValue, locked)));
  }

  #matrix(label: string, key: string, path: (string | number)[], locked: boolean): HTMLElement {
    // "Matrix M" -> "M, row i, column j", as the canvas names its entries.
    const name = label.replace(/^Matrix /, "");
    return group(label, [0, 1, 2, 3].map((i) => {
      const row = document.createElement("div");
      row.append(...[0, 1, 2, 3].map((j) =>
        this.#text(`${name}, row ${i}, column ${j}`, "", key, [...path, i, j], (s) => entryText(at(s, key, path)[i][j]), oneValue, locked)));
      return row;
    }));
  }

  #angle(label: string, key: string, path: (string | number)[], locked: boolean): HTMLElement {
    return this.#text(label, label, key, path, (s) => angleText(at(s, key, path), s.angle_unit), (t, s) => angleValue(t, s.angle_unit), locked);
  }

  /**
   * A text field named `label` (shown as `short`) for the value at `path` of
   * `key`: shows `read(state)`; on Enter or leaving it, applies `value(text)`.
   */
  #text(label: string, short: string, key: string, path: (string | number)[], read: (s: State) => string, value: (text: string, s: State) => unknown, locked: boolean): HTMLElement {
    const el = document.createElement("input");
    el.setAttribute("aria-label", label);
    el.style.font = "inherit";
    el.size = 7;
    el.readOnly = locked;
    const f: Field = { el, label, read, last: "", key, path, value };
    this.#fields.push(f);
    const apply = (): void => this.#applyField(f);
    el.addEventListener("keydown", (e) => {
      if (e.key === "Enter") apply();
    });
    el.addEventListener("change", apply);
    return short ? labelled(short, el) : el;
  }

  /**
   * Applies field `f`'s text, with the texts of the fields still refused (a
   * unit vector or an orthonormal pair is typed a part at a time); failing
   * that, alone. Refused, it is marked and kept for the next field.
   */
  #applyField(f: Field): void {
    const text = f.el.value;
    if ((f.el as HTMLInputElement).readOnly || text === f.last) return;
    f.last = text;
    try {
      f.value!(text, this.#state);
    } catch (e) {
      return this.#invalid(f, (e as Error).message);
    }
    this.#pending.add(f);
    let message = this.#host.apply(this.#options([...this.#pending]));
    if (message !== null && this.#pending.size > 1 && this.#host.apply(this.#options([f])) === null) {
      this.#pending.delete(f);
      message = null;
      this.#clear(f);
    } else if (message === null) {
      for (const p of this.#pending) this.#clear(p);
      this.#pending.clear();
    }
    if (message !== null) return this.#invalid(f, message);
    this.#sync();
  }

  /** The options the texts of `fields` make together (a field whose text is no value is left out). */
  #options(fields: Field[]): Record<string, unknown> {
    const out: Record<string, any> = {};
    for (const f of fields) {
      let v: unknown;
      try {
        v = f.value!(f.el.value, this.#state);
      } catch {
        continue;
      }
      const key = f.key!;
      if (f.path!.length === 0) out[key] = v;
      else setAt((out[key] ??= structuredClone(this.#state[key] ?? [0, 1, 2, 3].map(() => [null, null, null, null]))), f.path!, v);
    }
    // An answer goes as a list (its blanks may be null); the rest as the core's text.
    for (const k of Object.keys(out)) if (k !== "answer") out[k] = encode(out[k]);
    return out;
  }

  #select(label: string, key: string, names: readonly string[], shown: (n: string) => string, disabled: boolean): HTMLElement {
    const el = document.createElement("select");
    el.setAttribute("aria-label", label);
    el.style.font = "inherit";
    el.disabled = disabled;
    for (const n of names) el.append(new Option(shown(n), n));
    const f: Field = { el, label, read: (s) => String(s[key]), last: "" };
    this.#fields.push(f);
    el.addEventListener("change", () => this.#apply(label, { [key]: key === "text_scale" ? Number(el.value) : el.value }, f));
    return labelled(label, el);
  }

  #check(label: string, key: string): HTMLElement {
    const el = document.createElement("input");
    el.type = "checkbox";
    el.setAttribute("aria-label", label);
    const f: Field = { el, label, read: (s) => String(!!s[key]), last: "" };
    this.#fields.push(f);
    el.addEventListener("change", () => this.#apply(label, { [key]: el.checked }, f));
    return labelled(label, el);
  }

  /** Applies `options` from the control named `label` (`f`: marked when they are refused). */
  #apply(label: string, options: Record<string, unknown>, f?: Field): void {
    const message = this.#host.apply(options);
    if (message !== null) {
      this.#host.say(`${label}: not applied: ${message}`);
      // A select or checkbox shows the state again.
      return this.#sync();
    }
    if (f) this.#clear(f);
    this.#sync();
  }

  /** Applies the example `label` (its values replace any refused text, which is then forgotten). */
  #preset(label: string, set: Readonly<Record<string, string>>): void {
    const message = this.#host.apply(set);
    if (message !== null) this.#host.say(`${label}: not applied: ${message}`);
    else {
      for (const f of this.#pending) this.#clear(f);
      this.#pending.clear();
    }
    this.#sync();
  }

  /** Marks field `f` as refused with `message` (its description) and says it. */
  #invalid(f: Field, message: string): void {
    this.#host.say(`${f.label}: not applied: ${message}`);
    const el = f.el;
    el.setAttribute("aria-invalid", "true");
    let err = el.nextElementSibling;
    if (!err?.classList.contains("mat4lab-twin-error")) {
      err = document.createElement("span");
      err.className = "mat4lab-twin-error";
      err.id = `mat4lab-twin-error-${++uid}`;
      el.after(err);
    }
    err.textContent = ` ${message}`;
    el.setAttribute("aria-describedby", err.id);
  }

  /** Takes the mark of a refused value off field `f`. */
  #clear(f: Field): void {
    f.el.removeAttribute("aria-invalid");
    f.el.removeAttribute("aria-describedby");
    const err = f.el.nextElementSibling;
    if (err?.classList.contains("mat4lab-twin-error")) err.remove();
  }
}

/** A `fieldset` with the `legend` `name` around `parts`. */
function group(name: string, parts: HTMLElement[]): HTMLElement {
  const set = document.createElement("fieldset");
  const legend = document.createElement("legend");
  legend.textContent = name;
  set.append(legend, ...parts);
  return set;
}

/** `el` after a visible label `text` (its accessible name is its aria-label). */
function labelled(text: string, el: HTMLElement): HTMLElement {
  const label = document.createElement("label");
  label.append(`${text} `, el, " ");
  return label;
}

function button(text: string, disabled: boolean, click: () => void): HTMLButtonElement {
  const b = document.createElement("button");
  b.type = "button";
  b.textContent = text;
  b.disabled = disabled;
  b.addEventListener("click", click);
  return b;
}
