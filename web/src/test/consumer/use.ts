// A TypeScript page using the shipped mat4lab.d.ts as the README shows: the
// loader's unit-test step copies this beside the generated d.ts and runs tsc
// on it, so the API's types are checked as a user sees them. Each line marked
// as an expected error must be one (tsc fails if it is not).

import {
  type Mat4LabCheck,
  type Mat4LabOptions,
  type Mat4LabState,
  type Mat4LabWidget,
  type MistakeId,
  type TaskOption,
  autoMount,
  mount,
  mountFromQuery,
  ready,
  version,
} from "./mat4lab.js";

export async function page(element: Element): Promise<void> {
  const w: Mat4LabWidget = await mount(element, { lesson: "axis-angle", axis: [0, 0, 1], angle: "30deg", persist: false });
  const rows: number[][] | null = w.matrix();
  w.set({ angle: "45deg" });
  const state: Mat4LabState = w.state();
  const off: () => void = w.on("change", (s) => console.log(s.lesson, rows));
  off();
  const link: string = w.shareLink();
  const copied: Promise<string> = w.copyLink();
  const backend: "webgpu" | "webgl2" = w.backend;
  const scheme: "light" | "dark" = w.colorScheme;
  const frames: number = w.stats.frames;
  const first: number | undefined = w.firstFrameMs;
  const messages: string[] = w.messages;
  w.reset();
  // Exercises: a task, check(), on("check"), the solution and a reset.
  const task: TaskOption = { prompt: "Fill in the last column.", mode: "entries", of: "inverse", blanks: [[0, 3], [1, 3], [2, 3]], reveal: true };
  w.set({ lesson: "inverse", task, answer: [[null, null, null, -1], [null, null, null, 0], [null, null, null, 0], [null, null, null, null]] });
  const result: Mat4LabCheck = w.check();
  const mistake: MistakeId | null = result.mistake;
  const wrong: [number, number][] = result.wrong;
  const offCheck: () => void = w.on("check", (r, s) => console.log(r.correct, r.score, r.attempts, r.hints, r.can_reveal, s.progress));
  offCheck();
  if (result.can_reveal) w.showSolution();
  w.resetTask();
  w.set({ tour: [{ caption: "One", set: { angle: "90deg" } }, { caption: "Two" }], tour_step: 1, seed: 42, report_to: "https://lms.example.edu" });
  console.log(mistake, wrong);
  await mount("#other", state);
  await mount(element, { lesson: "explore", steps: [{ kind: "inverse", of: { kind: "translate", translation: [0, 1, 0] } }] });
  await mountFromQuery(element, "?lesson=basis", { lazy: true });
  const all: Mat4LabWidget[] = await autoMount(document);
  const started: Mat4LabWidget[] = await ready;
  const mine: Mat4LabWidget | undefined = element.mat4lab;
  const options: Mat4LabOptions = { theme: "dark", angle_unit: "rad", panels: ["matrix", "view"], animate: "false", lazy: true };
  const loaderVersion: string = version;
  console.log(link, copied, backend, scheme, frames, first, messages, all, started, mine, options, loaderVersion);
  w.destroy();

  // @ts-expect-error not an option key
  await mount(element, { nope: 1 });
  // @ts-expect-error not a lesson
  await mount(element, { lesson: "nope" });
  // @ts-expect-error the loader's keys are not in the state
  const withPersist: Mat4LabState = { lesson: "basis", persist: true };
  // @ts-expect-error the events are "change" and "check"
  w.on("input", () => {});
  // @ts-expect-error a check listener gets a result, not a state
  w.on("check", (r: Mat4LabState) => console.log(r));
  // @ts-expect-error the widget's internals are not in the API
  w._restart("gpu");
  console.log(withPersist);
}

// The page's backend choice, set before the loader's script.
window.MAT4LAB_BACKEND = "webgl2";
// @ts-expect-error not a backend
window.MAT4LAB_BACKEND = "vulkan";
