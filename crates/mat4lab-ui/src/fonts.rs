//! The fonts Mat4 Lab ships: subsets of DejaVu Sans and DejaVu Sans Mono that
//! hold what the lessons write. On the web they are the only fonts (egui's
//! `default_fonts` is off there, issue #7), so every character the UI writes
//! must be in them: `tests/fonts.rs` checks what every
//! lesson and menu draws and every string of the UI and core sources.
//!
//! - Sans, the UI's face: Latin-1, the Greek letters (and ϑ ϕ ϖ ϵ), ᵀ, the
//!   superscripts and subscripts (and ᵢ ⱼ), the arrows ← ↑ → ↓ ↔ ↕ ↦ ⇐ ⇑ ⇒ ⇓ ⇔ ⇕,
//!   the math operators a lesson or a student might write (∀ ∂ ∃ ∅ ∆ ∇ ∈ ∉ ∏ ∑
//!   − ∓ ∗ ∘ ∙ √ ∝ ∞ ∠ ∥ ∧ ∨ ∩ ∪ ∫ ∼ ≃ ≅ ≈ ≠ ≡ ≤ ≥ ⊂ ⊃ ⊆ ⊇ ⊕ ⊗ ⊤ ⊥ ⋅ ⋮ ⋯ ⋰ ⋱),
//!   the common punctuation (dashes, ‖, quotes, • … ′ ″, spaces), and the UI's
//!   symbols (▲ ▶ ▼ ▾ ◀ ⚠ ✔ ✕ ✘ ❚ ⟲).
//! - Mono, the matrices' and formulas' face: ASCII, ° ± ² ³ µ · ¹ × ÷, the
//!   Greek letters, ᵀ, superscripts and subscripts, the same arrows, and the
//!   operators of formulas. A character it lacks is drawn from Sans (the
//!   monospace family falls back to it), so nothing goes missing; the test
//!   checks that the monospace text of the lessons is in Mono itself, so
//!   their columns line up.
//!
//! Both are trimmed to what a lesson or a student writes, since every glyph
//! is in every page's download (a student types digits, `+ - * / ^ ( )`, and
//! the parser's π τ ° √ ² − × · ÷). Beyond the glyphs they keep only what
//! egui reads: the layout features of Sans are its kerning and its f-ligatures
//! (ff fi fl ffi ffl; without them "different" and "first" are laid out a
//! little wider), Mono none (monospace has no kerning); no MATH or gasp table
//! (egui lays out no math and does not hint); in the name table only the
//! copyright notice (ID 0) and the family and style (IDs 1, 2), the license
//! text being in fonts/LICENSE-DejaVu.txt and the third-party notices; and no
//! bidi-mirrored partners (∌ ∽ ≌ …) of the characters, egui lays out no
//! right-to-left text.
//!
//! Made from Debian's fonts-dejavu-core 2.37 with fonttools 4.69
//! (license: fonts/LICENSE-DejaVu.txt):
//! - `pyftsubset DejaVuSans.ttf --no-hinting --desubroutinize
//!   --layout-features=kern,liga --drop-tables+=MATH,gasp --name-IDs=0,1,2
//!   --no-bidi-closure --unicodes=U+0020-007E,U+00A0-00FF,U+0391-03A1,
//!   U+03A3-03A9,U+03B1-03C9,U+03D1,U+03D5-03D6,U+03F5,U+1D40,U+1D62,U+2002-200B,
//!   U+2010-2014,U+2016,U+2018-2019,U+201C-201D,U+2022,U+2026,U+2032-2033,U+205F,
//!   U+2070-2071,U+2074-208E,U+2090-209C,U+2190-2195,U+21A6,U+21D0-21D5,U+2200,
//!   U+2202-2203,U+2205-2209,U+220F,U+2211-2213,U+2217-221A,U+221D-221E,U+2220,
//!   U+2225,U+2227-222B,U+223C,U+2243,U+2245,U+2248,U+2260-2265,U+2282-2283,
//!   U+2286-2287,U+2295,U+2297,U+22A4-22A5,U+22C5,U+22EE-22F1,U+25B2,U+25B6,
//!   U+25BC,U+25BE,U+25C0,U+26A0,U+2714-2715,U+2718,U+275A,U+27F2,U+2C7C,U+FFFD`
//! - `pyftsubset DejaVuSansMono.ttf --no-hinting --desubroutinize
//!   --drop-tables+=gasp,GSUB,GPOS,GDEF --name-IDs=0,1,2 --no-bidi-closure
//!   --unicodes=U+0020-007E,U+00A0,U+00B0-00B3,U+00B5,U+00B7,U+00B9,U+00D7,
//!   U+00F7,U+0391-03A1,U+03A3-03A9,U+03B1-03C9,U+03D1,U+03D5-03D6,U+03F5,U+1D40,
//!   U+1D62,U+2013-2014,U+2022,U+2026,U+2032-2033,U+2070-2071,U+2074-208E,
//!   U+2090-209C,U+2190-2195,U+21A6,U+21D0-21D5,U+2212-2213,U+2218-221A,U+221E,
//!   U+2248,U+2260-2265,U+22C5,U+22EF,U+2C7C,U+FFFD`

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily};

/// The name of the Sans subset in [`font_definitions`].
pub const SANS_NAME: &str = "dejavu-sans";
/// The name of the Mono subset in [`font_definitions`].
pub const MONO_NAME: &str = "dejavu-mono";

const SANS: &[u8] = include_bytes!("../fonts/DejaVuSans-subset.ttf");
const MONO: &[u8] = include_bytes!("../fonts/DejaVuSansMono-subset.ttf");

/// The font definitions of Mat4 Lab: DejaVu first, egui's own fonts (when the
/// `default_fonts` feature is on) as fallback for egui's built-in icons.
///
/// Glyphs sit on whole pixels (no subpixel binning): egui would otherwise
/// rasterize a glyph up to four times, once per quarter-pixel offset, and each
/// widget rasterizes its own, so on a page of widgets glyph rasterization is a
/// large part of every start. egui notes that the bins also make text blurrier;
/// at 1× the letters are as crisp or crisper, and the spacing of these faces
/// stays even.
///
/// No hinting either. The subsets carry no TrueType instructions, so egui
/// would run skrifa's autohinter on every glyph (and again for every size):
/// about half of each fresh widget's glyph work. Keeping DejaVu's own
/// instructions instead was barely faster and adds bytes to every download.
/// The letters' stems are a little softer at 1×, as on macOS, which never
/// hints; at 2× and on a projector's large text there is no difference.
pub fn font_definitions() -> FontDefinitions {
    let mut defs = FontDefinitions::default();
    let tweak = egui::FontTweak {
        subpixel_binning: Some(false),
        hinting: Some(false),
        ..Default::default()
    };
    defs.font_data.insert(
        SANS_NAME.to_owned(),
        Arc::new(FontData::from_static(SANS).tweak(tweak.clone())),
    );
    defs.font_data.insert(
        MONO_NAME.to_owned(),
        Arc::new(FontData::from_static(MONO).tweak(tweak)),
    );
    let prop = defs.families.entry(FontFamily::Proportional).or_default();
    prop.insert(0, SANS_NAME.to_owned());
    let mono = defs.families.entry(FontFamily::Monospace).or_default();
    mono.insert(0, MONO_NAME.to_owned());
    mono.insert(1, SANS_NAME.to_owned());
    defs
}

/// The widest font atlas egui may make, in texels.
///
/// egui makes its glyph atlas as wide as the GPU allows (8192 with egui-wgpu's
/// device limits) and 32 rows tall at first: 1 MiB of RGBA per widget, kept in
/// wasm memory and uploaded whole at the first frame, for glyphs that fill a
/// few percent of it. 2048 wide, the glyphs of any lesson still fit in the first
/// 32 rows (a UI test checks this), a quarter of the bytes; the atlas grows in
/// height when a page zooms in.
pub const MAX_ATLAS_SIDE: usize = 2048;

/// Caps the texture side egui sees (and so its font atlas) at [`MAX_ATLAS_SIDE`].
/// The shells call it on each frame's input (`eframe::App::raw_input_hook`).
pub fn cap_texture_side(raw_input: &mut egui::RawInput) {
    raw_input.max_texture_side = Some(
        raw_input
            .max_texture_side
            .map_or(MAX_ATLAS_SIDE, |side| side.min(MAX_ATLAS_SIDE)),
    );
}

/// Installs [`font_definitions`] into `ctx`.
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(font_definitions());
}
