// Vite config of the scratch app (tests/package.test.mjs builds it), and the
// one docs/authoring.md gives authors.
//
// The mat4lab loader finds its wasm, glue and embed.html beside itself, by
// URLs it builds at run time (relative to import.meta.url). Vite bundles the
// loader into assets/ but cannot see those URLs, so it copies none of the
// files: this plugin copies them from the installed package to assets/.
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
