import { mount } from "mat4lab";

const widget = await mount(document.getElementById("mat4lab"), {
  lesson: "axis-angle",
  axis: [0, 0, 1],
  angle: "30deg",
});
console.log("M =", widget.matrix());
