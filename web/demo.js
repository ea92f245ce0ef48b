// The demo page's mount() example (index.html): a widget driven by a text field.
import { mount } from "./mat4lab.js";

const element = document.getElementById("widget-api");
const input = document.getElementById("api-angle");
const out = document.getElementById("api-out");
const matrixOut = document.getElementById("api-matrix");

function showMatrix(w) {
  const rows = w.matrix();
  matrixOut.textContent = rows
    ? rows.map((row) => row.map((x) => x.toFixed(4).padStart(8)).join(" ")).join("\n")
    : "(this lesson has no result matrix yet)";
}

if (element) {
  mount(element, { lesson: "axis-angle", axis: [0, 1, 0], angle: "pi/4", animate: false })
    .then((w) => {
      showMatrix(w);
      w.on("change", () => showMatrix(w));
      document.getElementById("api-set").addEventListener("click", () => {
        try {
          w.set({ angle: input.value });
          out.textContent = "";
          showMatrix(w);
        } catch (e) {
          out.textContent = e.message;
        }
      });
    })
    // The element already shows why; the console has the details.
    .catch(() => {});
}
