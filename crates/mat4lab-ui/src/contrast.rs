//! The high-contrast theme: white text and lines on black, every text and
//! line colour at WCAG AAA contrast (7:1) against its background, the
//! model's faces and axes still told apart by their own colours.

use egui::{Color32, Stroke, Visuals};

/// The selection and the focused widget: deep blue under white text (10:1).
const SELECTION: Color32 = Color32::from_rgb(0, 60, 150);
/// Links and the active widget's outline: yellow (19:1 on black).
pub(crate) const YELLOW: Color32 = Color32::from_rgb(255, 255, 0);
/// Sliders' rails and checkboxes' boxes (white on it: 9:1).
const RAIL: Color32 = Color32::from_gray(70);
/// A passed check in the high-contrast theme (13:1 on black).
pub(crate) const PASS: Color32 = Color32::from_rgb(90, 230, 120);

/// The high-contrast visuals, from egui's dark ones (so every widget keeps
/// its shape and spacing).
pub(crate) fn visuals(dark: &Visuals) -> Visuals {
    let mut v = dark.clone();
    let (white, black) = (Color32::WHITE, Color32::BLACK);
    v.override_text_color = Some(white);
    v.weak_text_color = Some(Color32::from_gray(225));
    v.panel_fill = black;
    v.window_fill = black;
    v.extreme_bg_color = black;
    v.text_edit_bg_color = Some(black);
    v.faint_bg_color = Color32::from_gray(16);
    v.code_bg_color = Color32::from_gray(16);
    v.window_stroke = Stroke::new(1.5, white);
    v.hyperlink_color = YELLOW;
    v.warn_fg_color = Color32::from_rgb(255, 214, 10);
    v.error_fg_color = Color32::from_rgb(255, 130, 130);
    v.selection.bg_fill = SELECTION;
    v.selection.stroke = Stroke::new(1.5, white);
    let w = &mut v.widgets;
    for (state, outline) in [
        (
            &mut w.noninteractive,
            Stroke::new(1.0, Color32::from_gray(200)),
        ),
        (&mut w.inactive, Stroke::new(1.0, Color32::from_gray(220))),
        (&mut w.hovered, Stroke::new(1.5, white)),
        (&mut w.active, Stroke::new(2.0, YELLOW)),
        (&mut w.open, Stroke::new(1.5, white)),
    ] {
        state.fg_stroke = Stroke::new(state.fg_stroke.width.max(1.5), white);
        // Sliders' rails and checkboxes' boxes: dark grey, seen on black,
        // under white text at 9:1. Buttons keep black with their outline.
        state.bg_fill = RAIL;
        state.weak_bg_fill = black;
        state.bg_stroke = outline;
    }
    v
}

/// Whether `visuals` are the high-contrast ones.
pub(crate) fn is_on(visuals: &Visuals) -> bool {
    visuals.panel_fill == Color32::BLACK && visuals.override_text_color == Some(Color32::WHITE)
}

/// WCAG's contrast ratio of two colours, 1 to 21.
pub fn contrast_ratio(a: Color32, b: Color32) -> f64 {
    let luminance = |c: Color32| {
        let channel = |v: u8| {
            let s = f64::from(v) / 255.0;
            if s <= 0.040_45 {
                s / 12.92
            } else {
                ((s + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * channel(c.r()) + 0.7152 * channel(c.g()) + 0.0722 * channel(c.b())
    };
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// Every text and line colour of `visuals` that is drawn over the panel's
/// fill, with what it is: for the contrast test.
pub fn text_colors(visuals: &Visuals) -> Vec<(&'static str, Color32)> {
    let w = &visuals.widgets;
    vec![
        (
            "text",
            visuals.override_text_color.unwrap_or(visuals.text_color()),
        ),
        ("weak text", visuals.weak_text_color()),
        ("link", visuals.hyperlink_color),
        ("warning", visuals.warn_fg_color),
        ("error", visuals.error_fg_color),
        ("passed check", PASS),
        ("note", crate::fields::note_color(visuals)),
        ("separator and brackets", w.noninteractive.bg_stroke.color),
        ("field outline", w.inactive.bg_stroke.color),
        ("button text", w.inactive.fg_stroke.color),
        ("hovered outline", w.hovered.bg_stroke.color),
        ("active outline", w.active.bg_stroke.color),
        ("rail outline", w.inactive.bg_stroke.color),
    ]
}

/// The fills that carry white text or marks, for the contrast test.
pub fn fills_under_white(visuals: &Visuals) -> Vec<(&'static str, Color32)> {
    vec![
        ("selection", visuals.selection.bg_fill),
        ("rail and box", visuals.widgets.inactive.bg_fill),
        ("button", visuals.widgets.inactive.weak_bg_fill),
    ]
}
