//! Lesson `basis` (tutorial section 4): the rotation taking `u, v` to `a, b`,
//! built as `M = S Rᵀ` from `R = [u v u×v]` and `S = [a b a×b]`.

use egui::Ui;
use glam::DVec3;
use mat4lab_core::basis::gram_schmidt;
use mat4lab_core::lessons::Lesson;
use mat4lab_core::options::{Options, Panel};
use mat4lab_core::{parse, rows, rows3};
use mat4lab_render::SceneParams;
use serde_json::json;

use super::{LessonCtx, LessonView, W1, W3, column, format_vector};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::{Marks, matrix_grid, matrix_grid_marked};

const NAMES: [&str; 4] = ["u", "v", "a", "b"];

/// The basis lesson's four vector fields.
#[derive(Default)]
pub(crate) struct BasisLesson {
    fields: [ParsedField; 4],
    /// The column of M the pointer is over (its axis is emphasized in the view).
    hovered_col: Option<usize>,
}

fn values(options: &Options) -> [DVec3; 4] {
    [options.u, options.v, options.a, options.b]
}

impl LessonView for BasisLesson {
    /// Rewrites every field from the options.
    fn refresh(&mut self, options: &Options) {
        let v = values(options);
        self.fields = std::array::from_fn(|k| ParsedField::new(format_vector(v[k].to_array())));
    }

    /// The lesson. Returns true when the options changed.
    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let mut changed = false;
        if cx.editable() {
            if super::presets_ui(ui, cx.options, Lesson::Basis) {
                self.refresh(cx.options);
                changed = true;
            }
            for pair in 0..2 {
                let mut edited = false;
                ui.horizontal_wrapped(|ui| {
                    for k in [2 * pair, 2 * pair + 1] {
                        let label = format!("Vector {}", NAMES[k]);
                        if self.fields[k]
                            .ui(ui, &label, 110.0, true, |t| {
                                parse::parse_vector::<3>(t).map_err(|e| e.to_string())
                            })
                            .is_some()
                        {
                            edited = true;
                        }
                    }
                });
                if edited {
                    changed |= self.set_pair(cx, pair, None);
                }
                let (n0, n1) = (NAMES[2 * pair], NAMES[2 * pair + 1]);
                if ui
                    .small_button(format!("Make {n0}, {n1} orthonormal (Gram–Schmidt)"))
                    .on_hover_text(format!("Keeps the direction of {n0}, makes {n1} perpendicular to it, and scales both to length 1"))
                    .clicked()
                    && let (Some(x), Some(y)) = (self.parsed(2 * pair), self.parsed(2 * pair + 1))
                {
                    match gram_schmidt((n0, x), (n1, y)) {
                        Ok((x, y)) => {
                            if self.set_pair(cx, pair, Some([x, y])) {
                                self.refresh(cx.options);
                                changed = true;
                            }
                        }
                        Err(e) => self.fields[2 * pair].error = Some(e.to_string()),
                    }
                }
            }
            note(
                ui,
                "Each pair must be unit vectors at right angles; type both, then the pair is used.",
            );
            ui.separator();
        }
        let Some(br) = cx.options.basis() else {
            super::error_text(ui, "The vectors are not two orthonormal pairs.");
            return changed;
        };
        if cx.shows(Panel::Matrix) {
            super::flow(ui, W1 + 2.0 * W3, |ui| {
                matrix_grid(ui, "w", "w = u × v", &column(br.w.to_array()), None);
                matrix_grid(ui, "R", "R = [u v w]", &rows3(&br.r), None);
                matrix_grid(ui, "Rᵀ", "Rᵀ", &rows3(&br.r.transpose()), None);
            });
            super::flow(ui, W1 + W3, |ui| {
                matrix_grid(ui, "a × b", "a × b", &column(br.a_cross_b.to_array()), None);
                matrix_grid(ui, "S", "S = [a b a×b]", &rows3(&br.s), None);
            });
            ui.add_space(4.0);
            let marks = cx
                .hovered_column
                .or(self.hovered_col)
                .map(Marks::col)
                .unwrap_or_default();
            let hovered = matrix_grid_marked(
                ui,
                "M",
                "M = S Rᵀ, homogenized",
                &rows(&br.m4()),
                None,
                marks,
            )
            .map(|(_, j)| j)
            .filter(|j| *j < 3);
            if hovered != self.hovered_col {
                self.hovered_col = hovered;
                ui.ctx().request_repaint();
            }
            note(
                ui,
                "Column j of M is where the model's axis j lands: hover a column to light up its arrow, or an arrow tip to find its column.",
            );
        }
        if cx.shows(Panel::Checks) {
            ui.separator();
            super::lesson_checks_ui(ui, cx.options, &self.moment(cx.options, cx.shown_angle_rad));
        }
        changed
    }

    /// The scene: the model under M; its arrows are the columns of M, and the
    /// one whose column the pointer is over is emphasized.
    fn adjust_scene(&self, options: &Options, params: &mut SceneParams) {
        if let Some(br) = options.basis() {
            params.world_from_model = br.m4();
        }
        params.highlight_column = params.highlight_column.or(self.hovered_col);
    }
}

impl BasisLesson {
    fn parsed(&self, k: usize) -> Option<DVec3> {
        let f = self.fields.get(k)?;
        parse::parse_vector::<3>(&f.text)
            .ok()
            .map(DVec3::from_array)
    }

    /// Sets one pair (0: u, v; 1: a, b) from the typed texts, as a whole so
    /// that both vectors may change; marks the fields the core blames.
    fn set_pair(&mut self, cx: &mut LessonCtx<'_>, pair: usize, given: Option<[DVec3; 2]>) -> bool {
        let (k0, k1) = (2 * pair, 2 * pair + 1);
        let Some([x, y]) = given.or_else(|| Some([self.parsed(k0)?, self.parsed(k1)?])) else {
            return false;
        };
        let (n0, n1) = (NAMES[k0], NAMES[k1]);
        match cx
            .options
            .set_all([(n0, &json!(x.to_array())), (n1, &json!(y.to_array()))])
        {
            Ok(()) => {
                self.fields[k0].error = None;
                self.fields[k1].error = None;
                true
            }
            Err(e) => {
                for (k, name) in [(k0, n0), (k1, n1)] {
                    if e.key.split(", ").any(|part| part == name) {
                        self.fields[k].error = Some(e.message.clone());
                    }
                }
                false
            }
        }
    }
}
