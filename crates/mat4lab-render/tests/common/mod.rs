//! Helpers shared by the render tests: the lavapipe device and reference images.

#![allow(
    dead_code,
    reason = "each test binary uses a different part of this module"
)]

use mat4lab_render::Headless;
use std::path::PathBuf;
use std::sync::OnceLock;

/// The lavapipe device, shared by the tests of one binary. Panics (the test fails,
/// never skips) with the install hint when lavapipe is missing.
pub fn lavapipe() -> &'static Headless {
    static DEVICE: OnceLock<Headless> = OnceLock::new();
    DEVICE.get_or_init(|| Headless::lavapipe().unwrap_or_else(|error| panic!("{error}")))
}

/// A channel may differ from the reference by this much (of 255) and still count
/// as equal. Lighting is computed in f32 and rounded once to 8 bits; a different
/// LLVM (lavapipe JIT-compiles the shaders) may fuse or reorder operations and move
/// a value by a rounding step or two, far below this. A real change in color or
/// lighting moves whole faces by 20 or more.
pub const CHANNEL_TOLERANCE: u8 = 6;

/// At most this fraction of pixels may differ by more than `CHANNEL_TOLERANCE`.
/// Those are edge pixels: 4x MSAA resolves each edge pixel to the average of 4
/// samples, so one sample falling on the other side of an edge (from float
/// differences in vertex transforms between LLVM versions) changes that pixel by
/// a quarter of the contrast across the edge. The 320x240 scene has a few thousand
/// edge pixels (about 4% of the image); 1% allows a quarter of them to flip, while
/// a moved or missing object (an arrow, the arc) changes more than that.
pub const MAX_DIFFERING_FRACTION: f64 = 0.01;

/// The directory of the reference images.
pub fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("reference")
}

/// Compares `actual` with `tests/reference/<name>.png`.
///
/// `UPDATE_REFERENCES=1` rewrites the reference instead. A missing reference
/// fails. On failure the actual image is written beside it as `<name>.new.png`.
pub fn assert_matches_reference(name: &str, actual: &image::RgbaImage) {
    let dir = reference_dir();
    let path = dir.join(format!("{name}.png"));
    let new_path = dir.join(format!("{name}.new.png"));
    if std::env::var_os("UPDATE_REFERENCES").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(&dir).expect("create the reference directory");
        actual.save(&path).expect("write the reference image");
        std::fs::remove_file(&new_path).ok();
        return;
    }
    let fail = |why: String| -> ! {
        actual.save(&new_path).expect("write the .new.png image");
        panic!(
            "{why}\n  reference: {}\n  actual:    {}\n  (run with UPDATE_REFERENCES=1 to accept the actual image)",
            path.display(),
            new_path.display()
        );
    };
    let expected = match image::open(&path) {
        Ok(image) => image.to_rgba8(),
        Err(error) => fail(format!(
            "reference image {name}.png is missing or unreadable: {error}"
        )),
    };
    if expected.dimensions() != actual.dimensions() {
        fail(format!(
            "size differs: reference {:?}, actual {:?}",
            expected.dimensions(),
            actual.dimensions()
        ));
    }
    let mut differing = 0_usize;
    let mut worst = 0_u8;
    for (e, a) in expected.pixels().zip(actual.pixels()) {
        let diff =
            e.0.iter()
                .zip(a.0.iter())
                .map(|(x, y)| x.abs_diff(*y))
                .max()
                .unwrap_or(0);
        worst = worst.max(diff);
        if diff > CHANNEL_TOLERANCE {
            differing += 1;
        }
    }
    let total = (actual.width() * actual.height()) as usize;
    let fraction = differing as f64 / total as f64;
    if fraction > MAX_DIFFERING_FRACTION {
        fail(format!(
            "{name}: {differing} of {total} pixels ({:.3}%) differ by more than {CHANNEL_TOLERANCE} \
             (allowed {:.3}%); largest channel difference {worst}",
            fraction * 100.0,
            MAX_DIFFERING_FRACTION * 100.0
        ));
    }
    std::fs::remove_file(&new_path).ok();
}
