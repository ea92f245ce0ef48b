//! The lessons' views, one file each, and what they share: the checks with
//! their residuals, number formatting, and the context a lesson draws in.
//!
//! What a lesson *is* (its title, text, result, checks and scene) lives in
//! the core's registry ([`mat4lab_core::lessons`]); a view here adds only the
//! controls and the view's own choices ([`LessonView`]). [`view_for`] is the
//! one place that names each lesson's view.
//!
//! A lesson never changes [`Options`] directly: every edit goes through
//! [`Options::set`] or [`Options::set_all`], so the core validates it once, and
//! the lesson reports `true` so the app can call its change listener.

pub(crate) mod axis_angle;
pub(crate) mod basis;
pub(crate) mod euler;
pub(crate) mod explore;
pub(crate) mod homogeneous;
pub(crate) mod inverse;
pub(crate) mod multiply;

use egui::{RichText, Ui};
use mat4lab_core::lessons::{Check, DEFAULT_POINT, Lesson, Moment};
use mat4lab_core::options::{AngleUnit, Options, Panel};
use mat4lab_render::SceneParams;
use serde_json::Value;

/// A lesson's view: its controls and matrices, drawn over the core's
/// [`mat4lab_core::lessons::LessonSpec`].
pub(crate) trait LessonView {
    /// Rewrites every field from the options (after a `set`, a reset, a lesson switch).
    fn refresh(&mut self, options: &Options);

    /// The lesson's fields, matrices and checks. True when the options changed.
    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool;

    /// What the checks and the scene are computed at now: by default the shown
    /// angle and the default vector p.
    fn moment(&self, _options: &Options, shown_angle_rad: f64) -> Moment {
        Moment {
            angle_rad: shown_angle_rad,
            point: DEFAULT_POINT,
        }
    }

    /// The view's own choices on top of the lesson's scene (which product the
    /// model shows, a replay, a hovered column); by default none.
    fn adjust_scene(&self, _options: &Options, _params: &mut SceneParams) {}
}

/// A fresh view of `lesson`. The match is exhaustive: a lesson without a view
/// does not compile.
pub(crate) fn view_for(lesson: Lesson) -> Box<dyn LessonView> {
    match lesson {
        Lesson::Multiply => Box::<multiply::MultiplyLesson>::default(),
        Lesson::Homogeneous => Box::<homogeneous::HomogeneousLesson>::default(),
        Lesson::Inverse => Box::<inverse::InverseLesson>::default(),
        Lesson::Basis => Box::<basis::BasisLesson>::default(),
        Lesson::AxisAngle => Box::<axis_angle::AxisAngleLesson>::default(),
        Lesson::Euler => Box::<euler::EulerLesson>::default(),
        Lesson::Explore => Box::<explore::ExploreLesson>::default(),
    }
}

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

    /// Whether the student may edit the lesson's inputs: not when read-only,
    /// nor while an entries task is open (its values are the problem).
    pub fn editable(&self) -> bool {
        self.options.editable && !self.options.inputs_locked()
    }

    /// Sets one option through the core; the error message on failure.
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), String> {
        self.options.set(key, &value).map_err(|e| e.message)
    }
}

/// The lesson's checks from the core, under a "Checks" heading.
pub(crate) fn lesson_checks_ui(ui: &mut Ui, options: &Options, moment: &Moment) {
    let checks = options.lesson.spec().checks(options, moment);
    if checks.is_empty() {
        return;
    }
    ui.label(RichText::new("Checks").strong());
    for check in &checks {
        match check {
            Check::Residual {
                statement,
                residual,
                tol,
            } => check_row(ui, statement, *residual, *tol),
            Check::Fact { statement, detail } => fact_row(ui, statement, detail),
            Check::Unavailable { reason } => error_text(ui, reason),
        }
    }
}

/// The checks panel of a lesson whose checks follow the shown angle (the
/// default vector p), after a separator; nothing when the panel is hidden.
pub(crate) fn checks_at_shown_angle_ui(ui: &mut Ui, cx: &LessonCtx<'_>) {
    if cx.shows(Panel::Checks) {
        ui.separator();
        lesson_checks_ui(
            ui,
            cx.options,
            &Moment {
                angle_rad: cx.shown_angle_rad,
                point: DEFAULT_POINT,
            },
        );
    }
}

/// The color of a passed check.
pub(crate) fn pass_color() -> egui::Color32 {
    egui::Color32::from_rgb(40, 160, 70)
}

/// One live check: a statement, its residual, and passed/failed against `tol`.
pub(crate) fn check_row(ui: &mut Ui, statement: &str, residual: f64, tol: f64) {
    // `!(residual > tol)` would pass NaN; a NaN residual must fail.
    let ok = residual <= tol;
    let (mark, color) = if ok {
        let color = if crate::contrast::is_on(ui.visuals()) {
            crate::contrast::PASS
        } else {
            pass_color()
        };
        ("✔", color)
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

/// The lesson's text from the core: what to look at and try, then its formula.
pub(crate) fn text_ui(ui: &mut Ui, lesson: Lesson) {
    let info = lesson.spec().info();
    ui.label(info.text);
    ui.label(RichText::new(info.formula).monospace().strong());
}

/// The lesson's "Start from:" row (the core's presets, as the twin shows them);
/// true when a click applied one.
pub(crate) fn presets_ui(ui: &mut Ui, options: &mut Options, lesson: Lesson) -> bool {
    let mut applied = false;
    ui.horizontal_wrapped(|ui| {
        ui.label("Start from:");
        for preset in mat4lab_core::presets::presets(lesson) {
            let mut button = ui.button(preset.label);
            if !preset.hint.is_empty() {
                button = button.on_hover_text(preset.hint);
            }
            if button.clicked() {
                let values = preset.values();
                applied |= options.set_all(values.iter().map(|(k, v)| (*k, v))).is_ok();
            }
        }
    });
    applied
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
