//! Helpers shared by the desktop's integration tests: running the binary, scratch
//! directories, reading pixels, reference images.

#![allow(
    dead_code,
    reason = "each test binary uses a different part of this module"
)]
#![allow(
    clippy::expect_used,
    clippy::unwrap_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU32, Ordering};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_mat4lab-desktop");

/// A fresh, empty scratch directory under the target directory's tmp, unique per
/// test binary and call.
pub fn scratch_dir(name: &str) -> PathBuf {
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("mat4lab-desktop-{name}-{}-{n}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    dir
}

/// The binary with lavapipe requested and its settings in `config_dir` (never the
/// user's own), not yet run.
pub fn command(config_dir: &Path) -> Command {
    let mut command = Command::new(BIN);
    command
        .env("WGPU_ADAPTER_NAME", "llvmpipe")
        .env("XDG_CONFIG_HOME", config_dir)
        .env_remove("RUST_LOG");
    command
}

/// Runs the binary with `args` (settings in a scratch directory) and returns its output.
pub fn run(args: &[&str]) -> Output {
    let config = scratch_dir("config");
    command(&config)
        .args(args)
        .output()
        .expect("run mat4lab-desktop")
}

/// The text of a stream.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A pixel's dominant hue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hue {
    Red,
    Green,
    Blue,
    Other,
}

/// The dominant hue of a pixel, with a clear margin (lighting only scales colors).
pub fn hue(pixel: &image::Rgba<u8>) -> Hue {
    let [r, g, b, _] = pixel.0.map(i32::from);
    if r > g + 60 && r > b + 60 {
        Hue::Red
    } else if g > r + 50 && g > b + 40 {
        Hue::Green
    } else if b > r + 50 && b > g + 30 {
        Hue::Blue
    } else {
        Hue::Other
    }
}

/// How many of the 5x5 pixels around `at` have hue `wanted`.
pub fn count_hue(image: &image::RgbaImage, at: [f32; 2], wanted: Hue) -> usize {
    let (cx, cy) = (at[0].floor() as i64, at[1].floor() as i64);
    let mut count = 0;
    for dy in -2..=2 {
        for dx in -2..=2 {
            let x = u32::try_from(cx + dx).expect("inside the image");
            let y = u32::try_from(cy + dy).expect("inside the image");
            count += usize::from(hue(image.get_pixel(x, y)) == wanted);
        }
    }
    count
}

/// The hue most of the 5x5 pixels around `at` share, asserting at least 20 of 25 agree.
pub fn hue_around(image: &image::RgbaImage, at: [f32; 2]) -> Hue {
    let (cx, cy) = (at[0].floor() as i64, at[1].floor() as i64);
    let mut hues = Vec::new();
    for dy in -2..=2 {
        for dx in -2..=2 {
            let x = u32::try_from(cx + dx).expect("inside the image");
            let y = u32::try_from(cy + dy).expect("inside the image");
            hues.push(hue(image.get_pixel(x, y)));
        }
    }
    let counted = [Hue::Red, Hue::Green, Hue::Blue, Hue::Other]
        .map(|h| (h, hues.iter().filter(|&&x| x == h).count()));
    let (best, count) = counted.into_iter().max_by_key(|&(_, n)| n).unwrap();
    assert!(count >= 20, "no clear hue around {at:?}: {counted:?}");
    best
}

/// A channel may differ from the reference by this much (of 255) and still count
/// as equal. The colors are computed in f32 and rounded once to 8 bits; another
/// LLVM (lavapipe JIT-compiles the shaders) may fuse or reorder operations and
/// move a value by a rounding step or two, far below this. A real change of
/// color or lighting moves whole faces by 20 or more.
pub const CHANNEL_TOLERANCE: u8 = 6;

/// At most this fraction of pixels may differ by more than [`CHANNEL_TOLERANCE`].
/// Those are edge pixels: 4x MSAA resolves an edge pixel to the average of 4
/// samples, so one sample landing on the other side of an edge (float
/// differences in the vertex transforms between LLVM versions) changes the pixel
/// by a quarter of the contrast across the edge. The 320x240 view has a few
/// thousand edge pixels (about 4% of the image); 1% lets a quarter of them flip,
/// while a moved or missing object (an arrow, the arc, the ghost) changes more.
pub const MAX_DIFFERING_FRACTION: f64 = 0.01;

/// Compares `actual` with `tests/reference/<name>.png` within the tolerances
/// above. `UPDATE_REFERENCES=1` rewrites the reference; on failure the actual
/// image is written beside it as `<name>.new.png`.
pub fn assert_matches_reference(name: &str, actual: &image::RgbaImage) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("reference");
    let path = dir.join(format!("{name}.png"));
    let new_path = dir.join(format!("{name}.new.png"));
    if std::env::var_os("UPDATE_REFERENCES").is_some_and(|v| v == "1") {
        actual.save(&path).expect("write the reference image");
        std::fs::remove_file(&new_path).ok();
        return;
    }
    let fail = |why: String| -> ! {
        actual.save(&new_path).expect("write the .new.png image");
        panic!(
            "{why}\n  reference: {}\n  actual:    {}\n  (UPDATE_REFERENCES=1 accepts the actual image)",
            path.display(),
            new_path.display()
        );
    };
    let Ok(reference) = image::open(&path) else {
        fail(format!(
            "cannot read the reference image {}",
            path.display()
        ));
    };
    let reference = reference.to_rgba8();
    if reference.dimensions() != actual.dimensions() {
        fail(format!(
            "size {:?}, the reference is {:?}",
            actual.dimensions(),
            reference.dimensions()
        ));
    }
    let differing = reference
        .pixels()
        .zip(actual.pixels())
        .filter(|(a, b)| {
            a.0.iter()
                .zip(b.0.iter())
                .any(|(x, y)| x.abs_diff(*y) > CHANNEL_TOLERANCE)
        })
        .count();
    let fraction = differing as f64 / f64::from(actual.width() * actual.height());
    if fraction > MAX_DIFFERING_FRACTION {
        fail(format!(
            "{differing} pixels ({:.2}%) differ by more than {CHANNEL_TOLERANCE}; at most {:.2}% may",
            fraction * 100.0,
            MAX_DIFFERING_FRACTION * 100.0
        ));
    }
    std::fs::remove_file(&new_path).ok();
}
