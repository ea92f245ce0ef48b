// The loader's version: the workspace's (Cargo.toml's `[workspace.package]`
// version, which the npm package has too), written in by the build (esbuild's
// `--define:MAT4LAB_VERSION=…`, crates/xtask/src/loader.rs).

/** Filled in by esbuild's `--define` (a string literal in the bundle). */
declare const MAT4LAB_VERSION: string;

/** This loader's version, as in the npm package's `package.json` (`"0.1.0"`). */
export const version: string = MAT4LAB_VERSION;
