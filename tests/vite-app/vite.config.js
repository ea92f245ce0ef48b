// Vite config of the scratch app (tests/package.test.mjs builds it), and the
// one docs/authoring.md gives authors.
//
// Vite copies the loader's wasm and glue files into assets/ by itself (the
// loader names each with a literal new URL(…, import.meta.url)). This plugin
// also copies the rest of the package there, for shareLink(): its links point
// at embed.html beside the loader. Without it everything but those links works.
// In `vite dev`, the loader is served from the package's folder as it is
// (optimizeDeps.exclude), so its files are beside it there.
import { cpSync, readdirSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { defineConfig } from "vite";

const MAT4LAB = dirname(fileURLToPath(import.meta.resolve("mat4lab/package.json")));

function mat4labFiles() {
  let assets;
  return {
    name: "mat4lab-files",
    apply: "build",
    configResolved(config) {
      assets = resolve(config.root, config.build.outDir, config.build.assetsDir);
    },
    writeBundle() {
      for (const file of readdirSync(MAT4LAB)) {
        if (!["package.json", "README.md", "mat4lab.d.ts"].includes(file)) {
          cpSync(join(MAT4LAB, file), join(assets, file));
        }
      }
    },
  };
}

export default defineConfig({
  plugins: [mat4labFiles()],
  optimizeDeps: { exclude: ["mat4lab"] },
});
