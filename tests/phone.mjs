// A mid-range phone, emulated (issue 34, item 9): a 390 × 844 viewport, the
// page's CPU 4 × slower (CDP Emulation.setCPUThrottlingRate) and a 10 Mbit/s
// link each way with 40 ms of latency (Network.emulateNetworkConditions). Used
// by tests/bench.mjs (the throttled first frames) and tests/profile.mjs
// (`phone`, `phonetrace`). The throttle is the page's, set before it navigates;
// the GPU process is not slowed.

import { launch, GPU } from "./lib.mjs";

/** The phone's figures. */
export const PHONE = {
  viewport: { width: 390, height: 844 },
  cpuRate: 4,
  latencyMs: 40,
  bitsPerSecond: 10e6,
};

/** Throttles `page` (of `context`) as PHONE says; returns its CDP session. */
export async function throttle(context, page) {
  const cdp = await context.newCDPSession(page);
  await cdp.send("Network.enable");
  await cdp.send("Network.emulateNetworkConditions", {
    offline: false,
    latency: PHONE.latencyMs,
    downloadThroughput: PHONE.bitsPerSecond / 8,
    uploadThroughput: PHONE.bitsPerSecond / 8,
  });
  await cdp.send("Emulation.setCPUThrottlingRate", { rate: PHONE.cpuRate });
  return cdp;
}

/** Launches a fresh browser (as `launch()`) with the phone's viewport. */
export function launchPhone(gpu = GPU) {
  return launch(gpu, { viewport: PHONE.viewport });
}

/**
 * In the page: the first frame (ms from navigation) of the bare app (`#app`) if
 * the page has one, else of the first widget; undefined until drawn.
 */
export const PHONE_FIRST_FRAME = () => {
  const app = document.querySelector("#app");
  if (app) return app.bare?.firstFrameMs();
  return document.querySelector("[data-mat4lab], .mat4lab-embed")?.mat4lab?.firstFrameMs;
};
