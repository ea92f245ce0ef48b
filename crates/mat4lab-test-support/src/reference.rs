//! Rendered images against the reference images of `<crate>/tests/reference/`.

use std::path::{Path, PathBuf};

/// A channel may differ from the reference by this much (of 255) and still count
/// as equal. Colors and lighting are computed in f32 and rounded once to 8 bits;
/// another LLVM (lavapipe JIT-compiles the shaders) may fuse or reorder
/// operations and move a value by a rounding step or two, far below this. A real
/// change of color or lighting moves whole faces by 20 or more.
pub const CHANNEL_TOLERANCE: u8 = 6;

/// At most this fraction of pixels may differ by more than [`CHANNEL_TOLERANCE`].
/// Those are edge pixels: 4x MSAA resolves an edge pixel to the average of 4
/// samples, so one sample landing on the other side of an edge (float
/// differences in the vertex transforms between LLVM versions) changes the pixel
/// by a quarter of the contrast across the edge. A 320x240 view has a few
/// thousand edge pixels (about 4% of the image); 1% lets a quarter of them flip,
/// while a moved or missing object (an arrow, the arc, the ghost) changes more.
pub const MAX_DIFFERING_FRACTION: f64 = 0.01;

/// The reference images of the crate at `crate_dir` (pass
/// `env!("CARGO_MANIFEST_DIR")`): its `tests/reference/`.
pub fn reference_dir(crate_dir: impl AsRef<Path>) -> PathBuf {
    crate_dir.as_ref().join("tests").join("reference")
}

/// Compares `actual` with `<crate_dir>/tests/reference/<name>.png` (pass
/// `env!("CARGO_MANIFEST_DIR")` as `crate_dir`) within [`CHANNEL_TOLERANCE`] and
/// [`MAX_DIFFERING_FRACTION`], and panics when it differs.
///
/// `UPDATE_REFERENCES=1` rewrites the reference instead. A missing reference
/// fails. On failure the actual image is written beside it as `<name>.new.png`.
pub fn assert_matches_reference(
    crate_dir: impl AsRef<Path>,
    name: &str,
    actual: &image::RgbaImage,
) {
    let dir = reference_dir(crate_dir);
    let path = dir.join(format!("{name}.png"));
    let new_path = dir.join(format!("{name}.new.png"));
    if std::env::var_os("UPDATE_REFERENCES").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(&dir)
            .unwrap_or_else(|e| panic!("create the reference directory {}: {e}", dir.display()));
        actual
            .save(&path)
            .unwrap_or_else(|e| panic!("write the reference image {}: {e}", path.display()));
        std::fs::remove_file(&new_path).ok();
        return;
    }
    let fail = |why: String| -> ! {
        if let Err(e) = actual.save(&new_path) {
            panic!("{why}\n  (and writing {} failed: {e})", new_path.display());
        }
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
    let (differing, worst) = differing_pixels(&expected, actual);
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

/// How many pixels of two images of one size have a channel that differs by
/// more than [`CHANNEL_TOLERANCE`], and the largest channel difference.
fn differing_pixels(expected: &image::RgbaImage, actual: &image::RgbaImage) -> (usize, u8) {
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
    (differing, worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pixel_counts_as_differing_only_beyond_the_channel_tolerance() {
        let grey = image::RgbaImage::from_pixel(4, 1, image::Rgba([100, 100, 100, 255]));
        let mut other = grey.clone();
        other.put_pixel(0, 0, image::Rgba([106, 100, 100, 255]));
        assert_eq!(differing_pixels(&grey, &other), (0, 6));
        other.put_pixel(1, 0, image::Rgba([100, 93, 100, 255]));
        assert_eq!(differing_pixels(&grey, &other), (1, 7));
    }
}
