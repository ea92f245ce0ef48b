// embed.html: one widget filling the frame, options from the query string
// (parsed by the same rules as data-* attributes).
//
// With the option report_to (an origin, such as https://lms.example.edu) the
// frame tells its parent page about the task, posting to exactly that origin
// (the browser drops a message whose target origin is not the parent's):
//   {source: "mat4lab", type: "ready"}                  once, when the widget has started
//   {source: "mat4lab", type: "check", result, state}   after every check
// Without report_to nothing is posted, and never to "*".
import { mountFromQuery } from "./mat4lab.js";

/** Posts the widget's messages to the parent at `origin`. */
function report(widget, origin) {
  const post = (message) => window.parent.postMessage({ source: "mat4lab", ...message }, origin);
  widget.on("check", (result, state) => post({ type: "check", result, state }));
  post({ type: "ready" });
}

// A start failure is already shown in the element and logged; nothing more to do here.
// Lazy (unless the query says lazy=false): the iframe may sit far down its page.
mountFromQuery(document.getElementById("mat4lab"), location.search, { lazy: true })
  .then((widget) => {
    // The core checked it is an origin (scheme, host, port; no path, never "*").
    const origin = widget.state().report_to;
    if (typeof origin === "string" && origin !== "" && window.parent !== window) report(widget, origin);
  })
  .catch(() => {});
