//! Every `.wgsl` file of the crate parses and validates with naga (the WGSL front
//! end wgpu uses), so a broken shader fails here rather than at pipeline creation.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

use std::path::{Path, PathBuf};

fn wgsl_files(dir: &Path, found: &mut Vec<PathBuf>) {
    let entries =
        std::fs::read_dir(dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()));
    for entry in entries {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            wgsl_files(&path, found);
        } else if path.extension().is_some_and(|ext| ext == "wgsl") {
            found.push(path);
        }
    }
}

#[test]
fn every_wgsl_file_parses_and_validates() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    wgsl_files(&src, &mut files);
    files.sort();
    let names: Vec<_> = files
        .iter()
        .filter_map(|p| p.file_name()?.to_str().map(str::to_owned))
        .collect();
    assert!(
        names.contains(&"scene.wgsl".to_owned()) && names.contains(&"blit.wgsl".to_owned()),
        "expected scene.wgsl and blit.wgsl in {}, found {names:?}",
        src.display()
    );
    for path in &files {
        let source = std::fs::read_to_string(path).expect("read shader");
        let module = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| {
            panic!(
                "{} does not parse:\n{}",
                path.display(),
                e.emit_to_string(&source)
            )
        });
        // The capabilities WebGL2 has: none beyond the base set.
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| {
            panic!(
                "{} does not validate:\n{}",
                path.display(),
                e.emit_to_string(&source)
            )
        });
    }
}
