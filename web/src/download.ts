// The download of the wasm: its progress in bytes, for the placeholders.

/** Bytes of the wasm downloaded so far, and its Content-Length (0 when unknown). */
export const download = { loaded: 0, total: 0, done: false, listeners: new Set<() => void>() };

// The placeholders show the progress at most this often (ms). Each update is a
// style, layout and paint of every placeholder and a new frame of the page, and
// the download arrives in dozens of chunks: on a software-rendered browser each
// frame of a long page costs its GPU process tens of milliseconds, which the
// widgets' own WebGPU requests then wait behind.
const PROGRESS_INTERVAL_MS = 250;
let progressTimer: ReturnType<typeof setTimeout> | 0 = 0;

function showProgress(): void {
  progressTimer = 0;
  for (const cb of download.listeners) cb();
}

function downloadChanged(): void {
  if (download.done) {
    clearTimeout(progressTimer);
    showProgress();
  } else if (!progressTimer) {
    progressTimer = setTimeout(showProgress, PROGRESS_INTERVAL_MS);
  }
}

/**
 * The bytes the body will give, from the response's headers (0 when unknown):
 * a compressing host's Content-Length counts the encoded bytes, the body the
 * decoded ones.
 */
export function expectedBytes(headers: Headers): number {
  const encoding = (headers.get("Content-Encoding") ?? "identity").trim().toLowerCase();
  return encoding === "identity" ? Number(headers.get("Content-Length")) || 0 : 0;
}

/**
 * Fetches `url` as a Response whose body counts its bytes into `download` as
 * it streams (wasm-bindgen's init still compiles it while it downloads).
 */
export async function fetchWithProgress(url: URL): Promise<Response> {
  const response = await fetch(url);
  if (!response.ok || !response.body) return response;
  download.total = expectedBytes(response.headers);
  const reader = response.body.getReader();
  const stream = new ReadableStream<Uint8Array>({
    async pull(controller) {
      const { done, value } = await reader.read();
      if (done) {
        download.done = true;
        downloadChanged();
        controller.close();
        return;
      }
      download.loaded += value.byteLength;
      // From another origin the encoding may not be readable: past the length, it is unknown.
      if (download.loaded > download.total) download.total = 0;
      downloadChanged();
      controller.enqueue(value);
    },
    cancel(reason) {
      return reader.cancel(reason);
    },
  });
  return new Response(stream, { status: response.status, statusText: response.statusText, headers: response.headers });
}

/** Bytes as megabytes with one decimal: `"1.2 MB"`. */
export function megabytes(bytes: number): string {
  return `${(bytes / 1e6).toFixed(1)} MB`;
}
