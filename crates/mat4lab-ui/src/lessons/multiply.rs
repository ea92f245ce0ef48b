//! Lesson `multiply` (tutorial section 1): `M v` and `M N`, every entry of a
//! product expandable into its four products by hovering it.

use egui::{RichText, Ui};
use glam::{DMat4, DVec4};
use mat4lab_core::lessons::Lesson;
use mat4lab_core::multiply::{apply, mn_products, mv_products, product};
use mat4lab_core::options::{Options, Panel};
use mat4lab_core::{from_rows, parse, rows};
use mat4lab_render::SceneParams;
use serde_json::json;

use super::{LessonCtx, LessonView, W4, column, format_number};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::{Marks, editable_grid, format_entry, matrix_grid_marked, sub};

/// Which product entry the pointer is over (from the previous frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hover {
    /// `(MN)_ij`.
    Mn(usize, usize),
    /// `(M v)_i`.
    Mv(usize),
}

/// What the 3D view puts the model under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum ViewOf {
    /// `M N`: N first, then M.
    #[default]
    Mn,
    /// `N M`: M first, then N.
    Nm,
    /// `N` alone: halfway.
    N,
}

/// The multiply lesson's fields and hover state.
#[derive(Default)]
pub(crate) struct MultiplyLesson {
    m: [[ParsedField; 4]; 4],
    n: [[ParsedField; 4]; 4],
    v: [[ParsedField; 1]; 4],
    hover: Option<Hover>,
    view_of: ViewOf,
}

fn parse_entry(t: &str) -> Result<f64, String> {
    parse::parse_number(t).map_err(|e| e.to_string())
}

impl LessonView for MultiplyLesson {
    /// Rewrites every field from the options.
    fn refresh(&mut self, options: &Options) {
        let grid = |r: &[[f64; 4]; 4]| {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| ParsedField::new(format_number(r[i][j])))
            })
        };
        self.m = grid(&options.m);
        self.n = grid(&options.n);
        self.v = std::array::from_fn(|i| [ParsedField::new(format_number(options.vector[i]))]);
    }

    /// The lesson. Returns true when the options changed.
    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let mut changed = false;
        let m = from_rows(cx.options.m);
        let n = from_rows(cx.options.n);
        let v = DVec4::from_array(cx.options.vector);
        let mn = product(&m, &n);
        let mv = apply(&m, v);
        let (m_marks, n_marks, v_marks) = match self.hover {
            Some(Hover::Mn(i, j)) => (Marks::row(i), Marks::col(j), Marks::default()),
            Some(Hover::Mv(i)) => (Marks::row(i), Marks::default(), Marks::col(0)),
            None => Default::default(),
        };
        let editable = cx.editable();
        let mut hover = None;

        if editable && super::presets_ui(ui, cx.options, Lesson::Multiply) {
            self.refresh(cx.options);
            changed = true;
        }

        if cx.shows(Panel::Matrix) || editable {
            super::flow(ui, 2.0 * W4, |ui| {
                if let Some((i, j, x)) = editable_grid(
                    ui,
                    "M",
                    "M",
                    &mut self.m,
                    &cx.options.m,
                    editable,
                    m_marks,
                    parse_entry,
                ) {
                    let mut rows = cx.options.m;
                    rows[i][j] = x;
                    changed |= set_or_mark(cx, "m", json!(rows), &mut self.m[i][j]);
                }
                if let Some((i, j, x)) = editable_grid(
                    ui,
                    "N",
                    "N",
                    &mut self.n,
                    &cx.options.n,
                    editable,
                    n_marks,
                    parse_entry,
                ) {
                    let mut rows = cx.options.n;
                    rows[i][j] = x;
                    changed |= set_or_mark(cx, "n", json!(rows), &mut self.n[i][j]);
                }
            });
        }
        if cx.shows(Panel::Matrix) {
            super::flow(ui, 2.0 * W4, |ui| {
                if let Some((i, j)) = matrix_grid_marked(
                    ui,
                    "MN",
                    "MN (N, then M)",
                    &rows(&mn),
                    None,
                    match self.hover {
                        Some(Hover::Mn(i, j)) => Marks::cell(i, j),
                        _ => Marks::default(),
                    },
                ) {
                    hover = Some(Hover::Mn(i, j));
                }
                matrix_grid_marked(
                    ui,
                    "NM",
                    "NM (M, then N)",
                    &rows(&product(&n, &m)),
                    None,
                    Marks::default(),
                );
            });
            expansion_ui(ui, self.hover, &m, &n, v, &mn, &mv);
            ui.add_space(4.0);
            ui.horizontal_wrapped(|ui| {
                if let Some((i, 0, x)) = editable_grid(
                    ui,
                    "v",
                    "v",
                    &mut self.v,
                    &column(cx.options.vector),
                    editable,
                    v_marks,
                    parse_entry,
                ) {
                    let mut vector = cx.options.vector;
                    vector[i] = x;
                    changed |= set_or_mark(cx, "vector", json!(vector), &mut self.v[i][0]);
                }
                if let Some((i, _)) = matrix_grid_marked(
                    ui,
                    "Mv",
                    "M v",
                    &column(mv.to_array()),
                    None,
                    match self.hover {
                        Some(Hover::Mv(i)) => Marks::row(i),
                        _ => Marks::default(),
                    },
                ) {
                    hover = Some(Hover::Mv(i));
                }
            });
        }
        if hover != self.hover {
            self.hover = hover;
            ui.ctx().request_repaint();
        }

        if cx.shows(Panel::View) {
            ui.horizontal_wrapped(|ui| {
                ui.label("The model shows:");
                ui.selectable_value(&mut self.view_of, ViewOf::Mn, "MN");
                ui.selectable_value(&mut self.view_of, ViewOf::Nm, "NM");
                ui.selectable_value(&mut self.view_of, ViewOf::N, "N alone");
            });
        }
        if cx.shows(Panel::Checks) {
            ui.separator();
            super::lesson_checks_ui(ui, cx.options, &self.moment(cx.options, cx.shown_angle_rad));
        }
        changed
    }

    /// The scene: the model under MN (or NM, or N, as picked).
    fn adjust_scene(&self, options: &Options, params: &mut SceneParams) {
        let m = from_rows(options.m);
        let n = from_rows(options.n);
        params.world_from_model = match self.view_of {
            ViewOf::Mn => product(&m, &n),
            ViewOf::Nm => product(&n, &m),
            ViewOf::N => n,
        };
    }
}

/// Sets `key` through the core; on failure marks `field` with the reason.
fn set_or_mark(
    cx: &mut LessonCtx<'_>,
    key: &str,
    value: serde_json::Value,
    field: &mut ParsedField,
) -> bool {
    match cx.set(key, value) {
        Ok(()) => true,
        Err(e) => {
            field.error = Some(e);
            false
        }
    }
}

/// The hovered entry written out as its four products, or a hint.
fn expansion_ui(
    ui: &mut Ui,
    hover: Option<Hover>,
    m: &DMat4,
    n: &DMat4,
    v: DVec4,
    mn: &DMat4,
    mv: &DVec4,
) {
    let (symbolic, products, factors, total) = match hover {
        Some(Hover::Mn(i, j)) => {
            let p = mn_products(m, n, i, j);
            let symbolic = format!(
                "(MN){}{} = {}",
                sub(i),
                sub(j),
                (0..4)
                    .map(|k| format!("M{}{} N{}{}", sub(i), sub(k), sub(k), sub(j)))
                    .collect::<Vec<_>>()
                    .join(" + ")
            );
            let factors: Vec<(f64, f64)> = (0..4)
                .map(|k| {
                    (
                        mat4lab_core::entry(m, i, k).unwrap_or(0.0),
                        mat4lab_core::entry(n, k, j).unwrap_or(0.0),
                    )
                })
                .collect();
            (
                symbolic,
                p,
                factors,
                mat4lab_core::entry(mn, i, j).unwrap_or(0.0),
            )
        }
        Some(Hover::Mv(i)) => {
            let p = mv_products(m, v, i);
            let symbolic = format!(
                "(M v){} = {}",
                sub(i),
                (0..4)
                    .map(|k| format!("M{}{} v{}", sub(i), sub(k), sub(k)))
                    .collect::<Vec<_>>()
                    .join(" + ")
            );
            let factors: Vec<(f64, f64)> = (0..4)
                .map(|k| (mat4lab_core::entry(m, i, k).unwrap_or(0.0), v[k]))
                .collect();
            (symbolic, p, factors, mv[i])
        }
        None => {
            note(
                ui,
                "Hover an entry of MN or of M v: its row of M and its column of N (or v) light up, \
                 and its four products are written out here.",
            );
            return;
        }
    };
    let numeric = factors
        .iter()
        .map(|(a, b)| format!("({})·({})", format_entry(*a), format_entry(*b)))
        .collect::<Vec<_>>()
        .join(" + ");
    let summed = products
        .iter()
        .map(|p| format_entry(*p))
        .collect::<Vec<_>>()
        .join(" + ");
    egui::Frame::group(ui.style()).show(ui, |ui| {
        ui.label(RichText::new(symbolic).monospace().strong());
        ui.label(RichText::new(format!("= {numeric}")).monospace());
        ui.label(RichText::new(format!("= {summed} = {}", format_entry(total))).monospace());
    });
}
