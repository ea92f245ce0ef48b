// The same app built without vite.config.js's plugin: what Vite does with the
// package on its own (a test of tests/package.test.mjs).
export default { build: { outDir: "dist-noplugin" } };
