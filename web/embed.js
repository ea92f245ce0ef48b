// embed.html: one widget filling the frame, options from the query string
// (parsed by the same rules as data-* attributes).
import { mountFromQuery } from "./mat4lab.js";

// A start failure is already shown in the element and logged; nothing more to do here.
// Lazy (unless the query says lazy=false): the iframe may sit far down its page.
mountFromQuery(document.getElementById("mat4lab"), location.search, { lazy: true }).catch(() => {});
