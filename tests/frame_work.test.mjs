// What one animating frame asks of the GPU (issue #7), for one graphics backend
// (MAT4LAB_GPU, as browser.test.mjs): the calls the page makes to WebGPU or
// WebGL2 and the bytes it uploads, counted per frame of the axis-angle lesson
// while it animates, at the bench's widget size (960 × 540, embed.html).
//
// Counts, not times: they are the same on every run, so they can be held to
// bounds. A steady frame creates no GPU object (beyond WebGPU's command encoder
// and the view of the canvas's texture), uploads no texture (a glyph atlas
// that grows every frame, or a target made anew, would show here), waits for no
// answer from the GPU process (on WebGL2 every such query is a round trip that
// waits for what the GPU process is still drawing), and stays within a number
// of calls and bytes: egui-wgpu spends five calls per mesh, so a lesson whose
// panel splits into more meshes, or a scene that draws more, shows up here.

import { describe, it, before, after } from "node:test";
import assert from "node:assert/strict";
import { launch, watch, gpuWorkOver, BASE, GPU, COUNT_GPU_CALLS } from "./lib.mjs";

const TIMEOUT = { timeout: 120_000 };
/** Let the lesson run before counting: its first frames upload the glyphs and build the targets. */
const SETTLE_MS = 3000;
/** How long the frames are counted (ms). */
const WINDOW_MS = 3000;
/** At least this many frames in the window, or the counts say nothing. */
const MIN_FRAMES = 5;

/**
 * Bounds per frame. Measured on 2026-12-20 (the bench's build of 2c8447f): WebGPU
 * 67 calls, WebGL2 404, both about 140,700 B uploaded (egui's vertices and
 * indices, about 127,000 B, the scene's uniforms and its turning arc). On
 * 2026-12-21 (92b2fc5, 4-point widget corners) the same calls and about 120,400 B
 * on bench/heavy.html (`node profile.mjs calls`); with the grids between
 * brackets (35a9be4) about 111,500 B: the byte bound fails if the grids' rounded
 * frames (120,400) or egui's 6-point corners come back.
 */
const MAX_CALLS = { webgpu: 80, webgl2: 560 };
const MAX_BYTES = 116_000;

/** The only objects a steady WebGPU frame may create: its command encoder and the canvas texture's view. */
const WEBGPU_PER_FRAME_OBJECTS = new Set(["GPUDevice.createCommandEncoder", "GPUTexture.createView"]);
/** Texture uploads (the glyph atlas, images). */
const TEXTURE_UPLOADS = [
  "GPUQueue.writeTexture",
  "GPUQueue.copyExternalImageToTexture",
  "WebGL2RenderingContext.texImage2D",
  "WebGL2RenderingContext.texSubImage2D",
  "WebGL2RenderingContext.texImage3D",
  "WebGL2RenderingContext.texSubImage3D",
  "WebGL2RenderingContext.texStorage2D",
];
/**
 * WebGL2 calls that wait for the GPU process's answer. (`getSyncParameter` is
 * not one: WebGL answers it from what the browser last learned, without a round trip.)
 */
const WEBGL_ROUND_TRIPS = [
  "getParameter", "getError", "checkFramebufferStatus", "getShaderParameter", "getProgramParameter",
  "getShaderInfoLog", "getProgramInfoLog", "getUniformLocation", "getUniformBlockIndex", "getActiveUniform",
  "getAttribLocation", "getExtension", "getSupportedExtensions", "readPixels", "clientWaitSync",
  "getBufferSubData", "finish", "getQueryParameter", "getFramebufferAttachmentParameter",
  "getRenderbufferParameter", "getTexParameter", "getVertexAttrib",
].map((m) => `WebGL2RenderingContext.${m}`);

let browser;
before(async () => {
  browser = await launch(GPU);
});
after(async () => {
  await browser?.close();
});

/** The calls (by name) and bytes per frame of `path`'s widget over WINDOW_MS, while `during(page)` runs. */
async function perFrameWork(path, during = async () => {}) {
  const page = await browser.context.newPage();
  try {
    await page.setViewportSize({ width: 960, height: 540 });
    await page.addInitScript(COUNT_GPU_CALLS);
    const log = watch(page);
    await page.goto(BASE + path);
    await page.waitForFunction(() => document.querySelector("#mat4lab")?.mat4lab?.firstFrameMs !== undefined, null, TIMEOUT);
    await page.waitForTimeout(SETTLE_MS);
    const [work] = await Promise.all([gpuWorkOver(page, WINDOW_MS, "#mat4lab"), during(page)]);
    assert.deepEqual(log.errors, [], "no console errors");
    const backend = await page.evaluate(() => document.querySelector("#mat4lab").mat4lab.backend);
    return { backend, ...work };
  } finally {
    await page.close();
  }
}

describe(`one animating frame's GPU work (${GPU})`, () => {
  let work;
  before(async () => {
    work = await perFrameWork("embed.html?lesson=axis-angle&animate=true");
  }, TIMEOUT);

  it("animates on the backend under test", () => {
    assert.equal(work.backend, GPU);
    assert.ok(work.frames >= MIN_FRAMES, `${work.frames} frames in ${WINDOW_MS} ms (at least ${MIN_FRAMES} expected)`);
  });

  it("creates no GPU objects in a steady frame", () => {
    const made = [...work.calls].filter(([name]) => {
      const method = name.slice(name.indexOf(".") + 1);
      return /^(create|delete|compile|link)/.test(method) && !WEBGPU_PER_FRAME_OBJECTS.has(name) && method !== "deleteSync";
    });
    assert.deepEqual(made, [], "calls that make or drop GPU objects while animating");
    for (const name of WEBGPU_PER_FRAME_OBJECTS) {
      const n = work.calls.get(name) ?? 0;
      assert.ok(n <= work.frames, `${name}: ${n} calls in ${work.frames} frames (one a frame at most)`);
    }
  });

  it("uploads no texture while animating", () => {
    const uploads = TEXTURE_UPLOADS.filter((name) => work.calls.has(name)).map((name) => [name, work.calls.get(name)]);
    assert.deepEqual(uploads, [], "texture uploads in the window (the glyph atlas should be complete after the first frames)");
  });

  // A WebGL2 check only: WebGPU has no query that blocks (its waits are promises).
  if (GPU === "webgl2") {
    it("waits for no answer from the GPU process", () => {
      const waits = WEBGL_ROUND_TRIPS.filter((name) => work.calls.has(name)).map((name) => [name, work.calls.get(name)]);
      assert.deepEqual(waits, [], "round-trip queries in the window");
    });
  }

  it("stays within its calls and bytes a frame", () => {
    const total = [...work.calls.values()].reduce((s, n) => s + n, 0);
    const callsPerFrame = total / work.frames;
    const bytesPerFrame = work.bytes / work.frames;
    const top = [...work.calls]
      .sort((x, y) => y[1] - x[1])
      .slice(0, 8)
      .map(([name, n]) => `${name} ${(n / work.frames).toFixed(1)}`)
      .join(", ");
    assert.ok(callsPerFrame <= MAX_CALLS[GPU], `${callsPerFrame.toFixed(1)} calls a frame (at most ${MAX_CALLS[GPU]}): ${top}`);
    assert.ok(bytesPerFrame > 0, "a frame uploads its vertices");
    assert.ok(bytesPerFrame <= MAX_BYTES, `${bytesPerFrame.toFixed(0)} bytes uploaded a frame (at most ${MAX_BYTES})`);
  });
});

// A still widget repaints for its UI alone: the pointer over its controls, a
// typed digit, egui's settling passes after the start. The 3D view's image is
// the same, so such a frame draws no scene pass (4x multisampled, on a software
// renderer most of a frame) and shows the image it has.
describe(`a still widget's frames for its UI alone (${GPU})`, () => {
  let work;
  before(async () => {
    // The pointer moves over the lesson's controls (left half), each step a frame.
    const hover = async (page) => {
      for (let i = 0; i < 40; i++) {
        await page.mouse.move(30 + (i % 20) * 18, 120 + (i % 7) * 45);
        await page.waitForTimeout(WINDOW_MS / 50);
      }
    };
    work = await perFrameWork("embed.html?lesson=axis-angle&animate=false", hover);
  }, TIMEOUT);

  it("repaints as the pointer moves", () => {
    assert.equal(work.backend, GPU);
    assert.ok(work.frames >= MIN_FRAMES, `${work.frames} frames in ${WINDOW_MS} ms (at least ${MIN_FRAMES} expected)`);
  });

  it("draws one pass a frame: egui's, not the scene's", () => {
    // WebGPU: a render pass each; WebGL2: wgpu resolves the scene's samples and
    // presents the canvas with a blit each.
    const name = GPU === "webgpu" ? "GPUCommandEncoder.beginRenderPass" : "WebGL2RenderingContext.blitFramebuffer";
    const n = work.calls.get(name) ?? 0;
    assert.ok(n > 0, `${name}: none in ${work.frames} frames`);
    assert.ok(n <= work.frames, `${name}: ${n} calls in ${work.frames} frames (one a frame expected; two mean the scene was drawn again)`);
  });
});
