//! Lesson `explore` (all sections): a pipeline of steps S1, …, Sn in time
//! order and its composite `Sn ⋯ S1`.

use glam::DMat4;

use super::{Check, LessonInfo, LessonScene, LessonSpec, Moment};
use crate::approx::max_abs_diff4;
use crate::exercise::{Mistake, MistakeKind, Part, grid4};
use crate::inverse::{general_inverse, residual};
use crate::options::Options;
use crate::pipeline::{composite, partial_products, step_matrices};

/// A pipeline of steps.
pub(super) struct Explore;

/// The lesson's id, title, texts and example.
const INFO: LessonInfo = LessonInfo {
    id: "explore",
    title: "Explore",
    text: "Build a transform out of steps that happen one after another: S₁ first, then S₂, \
     and so on. Each new step multiplies on the left, so the composite reads right to \
     left. Swap two steps with the arrows and see whether the composite changes; add \
     \"Undo the last step\" and watch the two cancel. A matrix step takes any 16 \
     numbers, row by row. Press Replay to watch each step happen in turn, or drag the slider.",
    formula: "composite = Sₙ ⋯ S₂ S₁",
    example: r#"{"lesson": "explore", "steps": [{"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"},
        {"kind": "translate", "translation": "1 0 0"}]}"#,
};

impl LessonSpec for Explore {
    fn info(&self) -> &'static LessonInfo {
        &INFO
    }

    fn result(&self, options: &Options) -> Option<DMat4> {
        composite(&options.steps).ok()
    }

    fn overflow_subject(&self) -> &'static str {
        "the composite of the steps"
    }

    /// No steps, no checks: the identity has nothing to show.
    fn checks(&self, options: &Options, _moment: &Moment) -> Vec<Check> {
        let steps = &options.steps;
        if steps.is_empty() {
            return Vec::new();
        }
        let matrices = step_matrices(steps).unwrap_or_default();
        let partials = partial_products(steps).unwrap_or_default();
        let whole = composite(steps).unwrap_or(DMat4::IDENTITY);
        // Section 1: each new step multiplies on the left, "N, then M" is MN.
        let mut left = 0.0_f64;
        let mut acc = DMat4::IDENTITY;
        for (m, p) in matrices.iter().zip(&partials) {
            acc = *m * acc;
            left = left.max(max_abs_diff4(&acc, p));
        }
        let undo = match general_inverse(&whole) {
            Ok(inv) => Check::residual(
                "composite · composite⁻¹ = I (the whole pipeline can be undone)",
                residual(&whole, &inv),
            ),
            Err(e) => Check::Unavailable {
                reason: format!("The composite has no inverse: {e}"),
            },
        };
        vec![
            Check::residual(
                "after step k = Sₖ · (after step k − 1): each step multiplies on the left",
                left,
            ),
            undo,
        ]
    }

    fn scene(&self, options: &Options, _moment: &Moment) -> LessonScene {
        LessonScene::model_at(self.result(options).unwrap_or(DMat4::IDENTITY))
    }

    fn parts(&self, options: &Options) -> Vec<Part> {
        self.result(options)
            .map(|m| Part {
                name: "composite",
                label: "the composite Sₙ ⋯ S₁",
                grid: grid4(&m),
            })
            .into_iter()
            .collect()
    }

    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake> {
        let Ok(matrices) = step_matrices(&options.steps) else {
            return Vec::new();
        };
        match part {
            "composite" => {
                let reversed = matrices.iter().fold(DMat4::IDENTITY, |acc, m| acc * *m);
                vec![Mistake {
                    id: "order",
                    kind: Some(MistakeKind::Order),
                    feedback: "The steps are multiplied in time order, S₁ S₂ ⋯ Sₙ. Each new \
                               step multiplies on the left, so the composite reads right to \
                               left: Sₙ ⋯ S₂ S₁.",
                    grid: grid4(&reversed),
                }]
            }
            _ => Vec::new(),
        }
    }
}
