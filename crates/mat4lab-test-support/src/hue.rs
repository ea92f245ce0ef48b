//! The colour classifier: which of the scene's marker colours a pixel shows.

/// A pixel's dominant hue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hue {
    /// The +x marker's colour.
    Red,
    /// The +y marker's colour.
    Green,
    /// The +z marker's colour.
    Blue,
    /// None of them with a clear margin (grey, background, an edge).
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

/// The hues of the 5x5 pixels around `at` (in pixels, origin top-left).
/// Panics when they are not all inside the image.
fn hues_around(image: &image::RgbaImage, at: [f32; 2]) -> Vec<Hue> {
    let (cx, cy) = (at[0].floor() as i64, at[1].floor() as i64);
    let mut hues = Vec::new();
    for dy in -2..=2 {
        for dx in -2..=2 {
            let inside = |v: i64| {
                u32::try_from(v).unwrap_or_else(|_| panic!("{at:?}: not inside the image"))
            };
            hues.push(hue(image.get_pixel(inside(cx + dx), inside(cy + dy))));
        }
    }
    hues
}

/// How many of the 5x5 pixels around `at` have hue `wanted`.
pub fn count_hue(image: &image::RgbaImage, at: [f32; 2], wanted: Hue) -> usize {
    hues_around(image, at)
        .into_iter()
        .filter(|&h| h == wanted)
        .count()
}

/// The hue most of the 5x5 pixels around `at` (in pixels, origin top-left) share,
/// asserting at least 20 of the 25 agree.
pub fn hue_around(image: &image::RgbaImage, at: [f32; 2]) -> Hue {
    let hues = hues_around(image, at);
    let counted = [Hue::Red, Hue::Green, Hue::Blue, Hue::Other]
        .map(|h| (h, hues.iter().filter(|&&x| x == h).count()));
    let (best, count) = counted
        .into_iter()
        .max_by_key(|&(_, n)| n)
        .unwrap_or((Hue::Other, 0));
    assert!(count >= 20, "no clear hue around {at:?}: {counted:?}");
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_marker_colours_are_told_apart_and_grey_is_other() {
        assert_eq!(hue(&image::Rgba([200, 40, 40, 255])), Hue::Red);
        assert_eq!(hue(&image::Rgba([40, 200, 40, 255])), Hue::Green);
        assert_eq!(hue(&image::Rgba([40, 60, 200, 255])), Hue::Blue);
        assert_eq!(hue(&image::Rgba([128, 128, 128, 255])), Hue::Other);
    }

    #[test]
    fn hue_around_needs_20_of_25_pixels() {
        let mut image = image::RgbaImage::from_pixel(9, 9, image::Rgba([200, 40, 40, 255]));
        assert_eq!(hue_around(&image, [4.5, 4.5]), Hue::Red);
        assert_eq!(count_hue(&image, [4.5, 4.5], Hue::Red), 25);
        for x in 2..=7 {
            image.put_pixel(x, 2, image::Rgba([128, 128, 128, 255]));
        }
        assert_eq!(count_hue(&image, [4.5, 4.5], Hue::Red), 20);
        assert_eq!(hue_around(&image, [4.5, 4.5]), Hue::Red);
        image.put_pixel(2, 3, image::Rgba([128, 128, 128, 255]));
        let result = std::panic::catch_unwind(|| hue_around(&image, [4.5, 4.5]));
        assert!(result.is_err(), "19 of 25 is no clear hue");
    }
}
