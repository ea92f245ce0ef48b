//! The six lessons, one file each, and what they share: the checks with their
//! residuals, number formatting, and the context a lesson draws in.
//!
//! A lesson never changes [`Options`] directly: every edit goes through
//! [`Options::set`] or [`Options::set_all`], so the core validates it once, and
//! the lesson reports `true` so the app can call its change listener.

pub(crate) mod axis_angle;
pub(crate) mod basis;
pub(crate) mod explore;
pub(crate) mod homogeneous;
pub(crate) mod inverse;
pub(crate) mod multiply;

use egui::{RichText, Ui};
use mat4lab_core::options::{AngleUnit, Options, Panel};
use serde_json::Value;

/// What a lesson needs besides its own fields.
pub(crate) struct LessonCtx<'a> {
    /// The options, edited only through `set`/`set_all`.
    pub options: &'a mut Options,
    /// The panels shown.
    pub panels: Vec<Panel>,
    /// The model axis the pointer is over in the 3D view (hover linking).
    pub hovered_column: Option<usize>,
    /// The angle shown right now (animated or set).
    pub shown_angle_rad: f64,
    /// Whether the angle is animated.
    pub animating: bool,
}

impl LessonCtx<'_> {
    /// Whether the panel `p` is shown.
    pub fn shows(&self, p: Panel) -> bool {
        self.panels.contains(&p)
    }

    /// Whether the student may edit.
    pub fn editable(&self) -> bool {
        self.options.editable
    }

    /// Sets one option through the core; the error message on failure.
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), String> {
        self.options.set(key, &value).map_err(|e| e.message)
    }
}

/// The tolerance of the checks: far above f64 rounding of these small
/// products, far below anything a student would see in 3 decimals.
pub(crate) const CHECK_TOL: f64 = 1e-9;

/// The color of a passed check.
pub(crate) fn pass_color() -> egui::Color32 {
    egui::Color32::from_rgb(40, 160, 70)
}

/// One live check: a statement, its residual, and passed/failed against `tol`.
pub(crate) fn check_row(ui: &mut Ui, statement: &str, residual: f64, tol: f64) {
    // `!(residual > tol)` would pass NaN; a NaN residual must fail.
    let ok = residual <= tol;
    let (mark, color) = if ok {
        ("✔", pass_color())
    } else {
        ("✘", ui.visuals().error_fg_color)
    };
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(mark).color(color).strong());
        ui.label(statement);
        // The residual changes with every frame of an animation.
        crate::matrix_ui::live_label(
            ui,
            RichText::new(format!(
                "residual {residual:.1e} (≤ {tol:.0e}: {})",
                if ok { "passed" } else { "failed" }
            ))
            .small()
            .weak(),
        );
    });
}

/// A measured fact that is neither passed nor failed (such as how far MN is from NM).
pub(crate) fn fact_row(ui: &mut Ui, statement: &str, detail: &str) {
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new("•").strong());
        ui.label(statement);
        ui.label(RichText::new(detail).small().weak());
    });
}

/// The lesson's text: what to look at and try, then its formula.
pub(crate) fn lesson_text(ui: &mut Ui, text: &str, formula: &str) {
    ui.label(text);
    ui.label(RichText::new(formula).monospace().strong());
}

/// An error shown in place of a lesson's matrices.
pub(crate) fn error_text(ui: &mut Ui, text: &str) {
    ui.colored_label(ui.visuals().error_fg_color, format!("⚠ {text}"));
}

/// Formats a number so that typing it back gives (almost) the same value.
pub(crate) fn format_number(v: f64) -> String {
    let s = format!("{v}");
    if s.len() > 12 { format!("{v:.6}") } else { s }
}

/// Formats a 3-vector for a text field: `1 0 0`.
pub(crate) fn format_vector(v: [f64; 3]) -> String {
    v.map(format_number).join(" ")
}

/// Formats an angle in degrees for the angle field: `30°`, `22.5°`.
pub(crate) fn format_angle_deg(rad: f64) -> String {
    let deg = rad.to_degrees();
    let rounded = (deg * 1e6).round() / 1e6;
    format!("{rounded}°")
}

/// Formats an angle for an angle field in the chosen unit: `30°`, or
/// `0.5236` (radians, 4 decimals; the parser reads a bare number as radians).
pub(crate) fn format_angle(rad: f64, unit: AngleUnit) -> String {
    match unit {
        AngleUnit::Deg => format_angle_deg(rad),
        AngleUnit::Rad => {
            let rounded = (rad * 1e4).round() / 1e4;
            // No "-0" for a tiny negative angle.
            let rounded = if rounded == 0.0 { 0.0 } else { rounded };
            format!("{rounded}")
        }
    }
}

/// Formats an angle for a label in the chosen unit, with the other unit in
/// brackets: `30.0° (0.5236 rad)` or `0.5236 rad (30.0°)`.
pub(crate) fn angle_label(rad: f64, unit: AngleUnit) -> String {
    match unit {
        AngleUnit::Deg => format!("{:.1}° ({rad:.4} rad)", rad.to_degrees()),
        AngleUnit::Rad => format!("{rad:.4} rad ({:.1}°)", rad.to_degrees()),
    }
}

/// A column vector's rows, for [`crate::matrix_ui::matrix_grid`].
pub(crate) fn column<const N: usize>(v: [f64; N]) -> [[f64; 1]; N] {
    v.map(|x| [x])
}

/// Lays out a row of grids side by side when `width` (their estimated total
/// width, points) fits, one below the other otherwise. A wrapping layout cannot
/// do this for grids, whose width is only known once they are drawn.
pub(crate) fn flow<R>(ui: &mut Ui, width: f32, add: impl FnOnce(&mut Ui) -> R) -> R {
    if ui.available_width() >= width {
        ui.horizontal(add).inner
    } else {
        ui.vertical(add).inner
    }
}

/// Estimated widths of grids, for [`flow`]: a 4 × 4, a 3 × 3 and a column.
pub(crate) const W4: f32 = 235.0;
/// See [`W4`].
pub(crate) const W3: f32 = 180.0;
/// See [`W4`].
pub(crate) const W1: f32 = 70.0;
