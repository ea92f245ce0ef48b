//! The high-contrast theme (#34): every text and line colour at WCAG AAA
//! (7:1) against black, in the 3D view too; the model's axes still told
//! apart; `auto` becomes it when the page prefers contrast; a snapshot.

mod common;

use common::{harness, lesson};
use egui::Color32;
use egui_kittest::kittest::Queryable as _;
use mat4lab_core::options::Theme;
use mat4lab_ui::contrast::{contrast_ratio, text_colors};
use serde_json::json;

const SIZE: [f32; 2] = [1100.0, 720.0];

fn rgb(c: [f32; 3]) -> Color32 {
    let [r, g, b] = c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    Color32::from_rgb(r, g, b)
}

#[test]
fn every_text_and_line_colour_is_aaa_on_black() {
    let mut h = harness(lesson("inverse", json!({ "theme": "contrast" })), SIZE);
    h.run();
    let visuals = h.ctx.global_style().visuals.clone();
    assert_eq!(visuals.panel_fill, Color32::BLACK);
    for (what, color) in text_colors(&visuals) {
        let ratio = contrast_ratio(color, visuals.panel_fill);
        assert!(ratio >= 7.0, "{what}: {color:?} is {ratio:.2}:1 on black");
    }
    // The selection (under white text) and the 3D view's grid lines.
    for (what, fill) in mat4lab_ui::contrast::fills_under_white(&visuals) {
        let ratio = contrast_ratio(Color32::WHITE, fill);
        assert!(ratio >= 7.0, "white on the {what}: {ratio:.2}:1");
        // A rail or box must itself be seen on the black panel.
        assert!(
            fill == Color32::BLACK || contrast_ratio(fill, Color32::BLACK) > 1.5,
            "{what}"
        );
    }
    let grid = contrast_ratio(
        rgb(mat4lab_render::grid_line_color(true, true)),
        rgb(mat4lab_render::backdrop_color(true, true)),
    );
    assert!(grid >= 7.0, "grid lines: {grid:.2}:1");
    // The model's three axes keep three different colours, each visible on black.
    let axes = mat4lab_render::ARROW_COLORS.map(rgb);
    for (k, a) in axes.iter().enumerate() {
        assert!(contrast_ratio(*a, Color32::BLACK) >= 3.0, "axis {k}");
        for b in &axes[k + 1..] {
            assert_ne!(a, b);
        }
    }
    h.snapshot("contrast_inverse");
}

#[test]
fn auto_becomes_high_contrast_when_the_page_asks_and_state_keeps_auto() {
    let mut h = harness(lesson("axis-angle", json!({ "animate": false })), SIZE);
    h.run();
    assert_ne!(h.ctx.global_style().visuals.panel_fill, Color32::BLACK);
    h.state_mut().set_prefers_contrast(true);
    h.run();
    assert_eq!(h.state().effective_theme(), Theme::Contrast);
    assert_eq!(h.ctx.global_style().visuals.panel_fill, Color32::BLACK);
    assert_eq!(h.state().options().to_json()["theme"], json!("auto"));
    // An author's theme wins.
    h.state_mut()
        .set(&json!({ "theme": "light" }))
        .unwrap_or_else(|e| panic!("{e}"));
    h.run();
    assert_eq!(h.state().effective_theme(), Theme::Light);
    assert!(!h.ctx.global_style().visuals.dark_mode);
    // And back to auto and dark: egui's own dark visuals again.
    h.state_mut().set_prefers_contrast(false);
    h.state_mut()
        .set(&json!({ "theme": "dark" }))
        .unwrap_or_else(|e| panic!("{e}"));
    h.run();
    assert_ne!(h.ctx.global_style().visuals.panel_fill, Color32::BLACK);
}

#[test]
fn the_settings_menu_turns_high_contrast_on_and_off() {
    let mut h = harness(lesson("axis-angle", json!({ "animate": false })), SIZE);
    h.run();
    h.get_by_label("Settings ▾").click();
    h.run();
    h.get_by_label("High contrast").click();
    h.run();
    assert_eq!(h.state().options().theme, Theme::Contrast);
    // A click in the menu closes it, as for every choice there.
    if h.query_by_label("High contrast").is_none() {
        h.get_by_label("Settings ▾").click();
        h.run();
    }
    h.get_by_label("High contrast").click();
    h.run();
    assert_eq!(h.state().options().theme, Theme::Auto);
}
