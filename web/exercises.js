// exercises.html: an LMS-like page. Each `[data-exercise]` slot (a JSON
// object of options) becomes an iframe of embed.html with `report_to` set to
// this page's origin; the frames' messages are logged in the gradebook.
//
// The messages (see embed.js): {source: "mat4lab", type: "ready"} once per
// frame, and {source: "mat4lab", type: "check", result, state} after every
// check, result being check()'s {correct, score, attempts, wrong, mistake,
// cause, message, hints, can_reveal}. Everything shown goes in as textContent.

// Only so the same-origin frames share this page's download and compiled wasm
// (an LMS on another origin than the widget's needs no script but this listener).
import "./mat4lab.js";

const frames = new Map();
const body = document.getElementById("gradebook");
const status = document.getElementById("gradebook-status");

for (const slot of document.querySelectorAll("[data-exercise]")) {
  const options = JSON.parse(slot.dataset.exercise);
  const query = new URLSearchParams();
  for (const [key, value] of Object.entries(options)) query.set(key, typeof value === "string" ? value : JSON.stringify(value));
  query.set("report_to", location.origin);
  const iframe = document.createElement("iframe");
  iframe.title = `Mat4 Lab exercise: ${options.task?.prompt ?? options.lesson}`;
  iframe.src = `embed.html?${query}`;
  slot.append(iframe);
  frames.set(iframe.contentWindow, slot.id);
}

/** Appends one row of plain text cells to the gradebook. */
function row(cells, type) {
  const tr = document.createElement("tr");
  tr.dataset.type = type;
  for (const text of [String(body.rows.length + 1), ...cells]) {
    const td = document.createElement("td");
    td.textContent = text;
    tr.append(td);
  }
  body.append(tr);
}

window.addEventListener("message", (event) => {
  // Only the frames of this page, from this origin, speaking Mat4 Lab.
  if (event.origin !== location.origin) return;
  const data = event.data;
  if (!data || typeof data !== "object" || data.source !== "mat4lab") return;
  const exercise = frames.get(event.source);
  if (exercise === undefined) return;
  if (data.type === "ready") {
    row([exercise, "ready", "", "", "", "", ""], "ready");
  } else if (data.type === "check" && data.result && typeof data.result === "object") {
    const r = data.result;
    row([exercise, "check", String(r.correct), Number(r.score).toFixed(2), String(r.attempts), r.mistake ?? "", String(r.message)], "check");
    status.textContent = `${exercise}: ${r.correct ? "correct" : "not yet"} (attempt ${r.attempts})`;
  }
});
