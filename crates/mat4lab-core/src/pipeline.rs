//! Composition: a pipeline of steps in time order, its composite `Sn ⋯ S2 S1`
//! and every partial product `Sk ⋯ S1` (tutorial section 1: `MN` is "N, then M").

use glam::{DMat4, DVec3};

use crate::basis::{BasisError, BasisRotation};
use crate::homogeneous::translation;
use crate::inverse::{InverseError, general_inverse};
use crate::rodrigues::{AxisAngleError, RodriguesParts, UnitAxis};

/// Most steps a pipeline may hold: enough for any lesson, small enough that a
/// state pasted from anywhere stays cheap to draw.
pub const MAX_STEPS: usize = 32;

/// Deepest nesting of `inverse` steps (`inverse of inverse of …`).
pub const MAX_STEP_DEPTH: usize = 8;

/// One step of a pipeline: a transform applied after the steps before it.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Rotation by Rodrigues' formula (section 5); the axis as given (non-zero).
    AxisAngle {
        /// The axis as given; normalized when the matrix is built.
        axis: DVec3,
        /// The angle in radians.
        angle_rad: f64,
    },
    /// Translation `T(t)` (section 2).
    Translate {
        /// `t`.
        translation: DVec3,
    },
    /// The rotation `S Rᵀ` taking `u, v` to `a, b` (section 4).
    Basis {
        /// `u`.
        u: DVec3,
        /// `v`.
        v: DVec3,
        /// `a`.
        a: DVec3,
        /// `b`.
        b: DVec3,
    },
    /// Any 4 × 4 matrix, by rows (`m[i][j]` is `M_ij`).
    Matrix {
        /// The rows.
        m: [[f64; 4]; 4],
    },
    /// The inverse of another step (section 3, the general inverse).
    Inverse {
        /// The step inverted.
        of: Box<Step>,
    },
}

/// Why a step has no matrix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// Bad axis or angle.
    #[error(transparent)]
    AxisAngle(#[from] AxisAngleError),
    /// Bad basis pair.
    #[error(transparent)]
    Basis(#[from] BasisError),
    /// An inverse of a singular matrix.
    #[error("cannot invert: {0}")]
    Inverse(#[from] InverseError),
    /// An entry or component is not finite.
    #[error("every number must be finite")]
    NonFinite,
    /// `inverse` nested too deep.
    #[error("inverse steps are nested more than {MAX_STEP_DEPTH} deep")]
    TooDeep,
}

/// A step's failure, with its 0-based index in the pipeline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("step {} ({}): {error}", .index + 1, .kind)]
pub struct PipelineError {
    /// 0-based index of the step (shown 1-based, as S1, S2, …).
    pub index: usize,
    /// The step's kind (`"inverse"`, …).
    pub kind: &'static str,
    /// What went wrong.
    pub error: StepError,
}

impl Step {
    /// The kind as written in options (`"axis-angle"`, `"translate"`, `"basis"`,
    /// `"matrix"`, `"inverse"`).
    pub fn kind(&self) -> &'static str {
        match self {
            Step::AxisAngle { .. } => "axis-angle",
            Step::Translate { .. } => "translate",
            Step::Basis { .. } => "basis",
            Step::Matrix { .. } => "matrix",
            Step::Inverse { .. } => "inverse",
        }
    }

    /// The step's 4 × 4 matrix, or why it has none.
    ///
    /// ```
    /// use mat4lab_core::pipeline::Step;
    /// use mat4lab_core::{assert_approx_eq, DMat4, DVec3};
    /// let t = Step::Translate { translation: DVec3::new(1.0, 2.0, 3.0) };
    /// let back = Step::Inverse { of: Box::new(t.clone()) };
    /// assert_approx_eq!(back.matrix().unwrap() * t.matrix().unwrap(), DMat4::IDENTITY);
    /// let zero = Step::Inverse { of: Box::new(Step::Matrix { m: [[0.0; 4]; 4] }) };
    /// assert!(zero.matrix().is_err());
    /// ```
    pub fn matrix(&self) -> Result<DMat4, StepError> {
        self.matrix_at_depth(0)
    }

    fn matrix_at_depth(&self, depth: usize) -> Result<DMat4, StepError> {
        if depth > MAX_STEP_DEPTH {
            return Err(StepError::TooDeep);
        }
        match self {
            Step::AxisAngle { axis, angle_rad } => {
                // Section 5, homogenized (section 2).
                Ok(RodriguesParts::new(UnitAxis::new(*axis)?, *angle_rad)?.m4())
            }
            Step::Translate { translation: t } => {
                if !t.is_finite() {
                    return Err(StepError::NonFinite);
                }
                Ok(translation(*t))
            }
            Step::Basis { u, v, a, b } => Ok(BasisRotation::new(*u, *v, *a, *b)?.m4()),
            Step::Matrix { m } => {
                let m = crate::from_rows(*m);
                if !m.is_finite() {
                    return Err(StepError::NonFinite);
                }
                Ok(m)
            }
            Step::Inverse { of } => Ok(general_inverse(&of.matrix_at_depth(depth + 1)?)?),
        }
    }

    /// How many `inverse` wrappers deep this step goes (0 for a plain step).
    pub fn depth(&self) -> usize {
        match self {
            Step::Inverse { of } => 1 + of.depth(),
            _ => 0,
        }
    }
}

/// The matrices of every step, in time order.
pub fn step_matrices(steps: &[Step]) -> Result<Vec<DMat4>, PipelineError> {
    steps
        .iter()
        .enumerate()
        .map(|(index, step)| {
            step.matrix().map_err(|error| PipelineError {
                index,
                kind: step.kind(),
                error,
            })
        })
        .collect()
}

/// The partial products `S1`, `S2 S1`, …, `Sn ⋯ S1`: entry `k` is where the
/// model is after steps 1 to k+1.
///
/// ```
/// use mat4lab_core::pipeline::{partial_products, Step};
/// use mat4lab_core::{assert_approx_eq, DVec3};
/// let steps = [
///     Step::AxisAngle { axis: DVec3::Z, angle_rad: std::f64::consts::FRAC_PI_2 },
///     Step::Translate { translation: DVec3::X },
/// ];
/// let p = partial_products(&steps).unwrap();
/// // Turn x to y, then move by x: the point x ends at (1, 1, 0).
/// assert_approx_eq!(p[1].transform_point3(DVec3::X), DVec3::new(1.0, 1.0, 0.0));
/// ```
pub fn partial_products(steps: &[Step]) -> Result<Vec<DMat4>, PipelineError> {
    let mut acc = DMat4::IDENTITY;
    let mut out = Vec::with_capacity(steps.len());
    for m in step_matrices(steps)? {
        // Section 1: the next step multiplies on the left (MN is N, then M).
        acc = crate::multiply::product(&m, &acc);
        out.push(acc);
    }
    Ok(out)
}

/// The composite `Sn ⋯ S2 S1` (the identity for no steps).
///
/// ```
/// use mat4lab_core::pipeline::{composite, Step};
/// use mat4lab_core::{DMat4, DVec3};
/// assert_eq!(composite(&[]).unwrap(), DMat4::IDENTITY);
/// let t = Step::Translate { translation: DVec3::Y };
/// assert_eq!(composite(&[t.clone(), t]).unwrap(), DMat4::from_translation(DVec3::new(0.0, 2.0, 0.0)));
/// ```
pub fn composite(steps: &[Step]) -> Result<DMat4, PipelineError> {
    Ok(partial_products(steps)?
        .last()
        .copied()
        .unwrap_or(DMat4::IDENTITY))
}

/// The matrix of `step` a `fraction` of the way from the identity (0) to the
/// step itself (1), so that a replay can show each step happen: a turn by the
/// same fraction of its angle, a translation by the same fraction of its
/// vector. A basis step or a rigid matrix (a rotation then a translation)
/// turns about its own axis (section 5, read back from the matrix) and moves
/// linearly; any other matrix (a scale, a shear) moves each entry in a straight
/// line from the identity's. An undo step plays its step backwards.
///
/// `fraction` is clamped to `[0, 1]` (NaN counts as 0); at 1 this is exactly
/// [`Step::matrix`].
///
/// ```
/// use mat4lab_core::pipeline::{step_at_fraction, Step};
/// use mat4lab_core::{assert_approx_eq, DVec3};
/// let turn = Step::AxisAngle { axis: DVec3::Z, angle_rad: std::f64::consts::FRAC_PI_2 };
/// let half = step_at_fraction(&turn, 0.5).unwrap();
/// // Half of a quarter turn: x points halfway between x and y.
/// let s = 0.5_f64.sqrt();
/// assert_approx_eq!(half.transform_vector3(DVec3::X), DVec3::new(s, s, 0.0));
/// let shift = Step::Translate { translation: DVec3::new(2.0, 0.0, 0.0) };
/// assert_approx_eq!(step_at_fraction(&shift, 0.25).unwrap().transform_point3(DVec3::ZERO), DVec3::new(0.5, 0.0, 0.0));
/// ```
pub fn step_at_fraction(step: &Step, fraction: f64) -> Result<DMat4, StepError> {
    let full = step.matrix()?;
    let f = if fraction.is_nan() {
        0.0
    } else {
        fraction.clamp(0.0, 1.0)
    };
    if f >= 1.0 {
        return Ok(full);
    }
    Ok(match step {
        Step::AxisAngle { axis, angle_rad } => {
            RodriguesParts::new(UnitAxis::new(*axis)?, angle_rad * f)?.m4()
        }
        Step::Translate { translation: t } => translation(*t * f),
        Step::Basis { .. } | Step::Matrix { .. } => rigid_or_linear(&full, f),
        Step::Inverse { of } => {
            // Backwards along the step's own path; where that path passes a
            // singular matrix, along the inverse's path instead.
            general_inverse(&step_at_fraction(of, f)?).unwrap_or_else(|_| rigid_or_linear(&full, f))
        }
    })
}

/// `m` a fraction `f` of the way from the identity: by its rotation's axis
/// and angle and its translation when `m` is rigid, entry by entry otherwise.
fn rigid_or_linear(m: &DMat4, f: f64) -> DMat4 {
    if crate::convert::is_rigid(m, crate::convert::ROTATION_TOL)
        && let Ok(aa) = crate::convert::matrix_to_axis_angle(&glam::DMat3::from_mat4(*m))
        && let Ok(axis) = UnitAxis::new(aa.axis)
        && let Ok(r) = RodriguesParts::new(axis, aa.angle_rad * f)
    {
        let t = m.w_axis.truncate();
        return crate::homogeneous::world_from_model(&r.m, t * f);
    }
    DMat4::IDENTITY * (1.0 - f) + *m * f
}

/// Where the model is `progress` steps into a replay of `steps`: after
/// `⌊progress⌋` whole steps, and the fraction that is left of the next one
/// (see [`step_at_fraction`]). `progress` is clamped to `[0, steps.len()]`;
/// at a whole number `k` this is the partial product after `k` steps.
///
/// ```
/// use mat4lab_core::pipeline::{composite, replay_matrix, Step};
/// use mat4lab_core::{assert_approx_eq, DMat4, DVec3};
/// let steps = [
///     Step::Translate { translation: DVec3::X },
///     Step::AxisAngle { axis: DVec3::Z, angle_rad: std::f64::consts::PI },
/// ];
/// assert_approx_eq!(replay_matrix(&steps, 0.0).unwrap(), DMat4::IDENTITY);
/// // Halfway through the turn, the moved origin (1, 0, 0) has come to (0, 1, 0).
/// let mid = replay_matrix(&steps, 1.5).unwrap();
/// assert_approx_eq!(mid.transform_point3(DVec3::ZERO), DVec3::Y);
/// assert_approx_eq!(replay_matrix(&steps, 2.0).unwrap(), composite(&steps).unwrap());
/// ```
pub fn replay_matrix(steps: &[Step], progress: f64) -> Result<DMat4, PipelineError> {
    let n = steps.len();
    let p = if progress.is_nan() {
        0.0
    } else {
        progress.clamp(0.0, n as f64)
    };
    let whole = p.floor();
    // `whole` is in 0..=n here, so the cast neither wraps nor truncates.
    let done = whole as usize;
    let partials = partial_products(steps)?;
    let before = match done.checked_sub(1) {
        Some(k) => partials.get(k).copied().unwrap_or(DMat4::IDENTITY),
        None => DMat4::IDENTITY,
    };
    let Some(next) = steps.get(done) else {
        return Ok(before);
    };
    let m = step_at_fraction(next, p - whole).map_err(|error| PipelineError {
        index: done,
        kind: next.kind(),
        error,
    })?;
    // Section 1: the step acts after the ones before it, so it multiplies on the left.
    Ok(crate::multiply::product(&m, &before))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;

    #[test]
    fn composite_is_in_time_order() {
        let r = Step::AxisAngle {
            axis: DVec3::new(0.0, 0.0, 2.0),
            angle_rad: std::f64::consts::FRAC_PI_2,
        };
        let t = Step::Translate {
            translation: DVec3::X,
        };
        let rt = composite(&[r.clone(), t.clone()]).unwrap();
        let tr = composite(&[t.clone(), r.clone()]).unwrap();
        assert_approx_eq!(rt, t.matrix().unwrap() * r.matrix().unwrap());
        assert_approx_eq!(tr.transform_point3(DVec3::ZERO), DVec3::Y);
        let undo = Step::Inverse {
            of: Box::new(r.clone()),
        };
        assert_approx_eq!(composite(&[r, undo]).unwrap(), DMat4::IDENTITY);
    }

    #[test]
    fn steps_happen_gradually_in_a_replay() {
        use crate::approx::max_abs_diff4;
        let quarter = std::f64::consts::FRAC_PI_2;
        let steps = [
            Step::AxisAngle {
                axis: DVec3::Z,
                angle_rad: quarter,
            },
            Step::Translate {
                translation: DVec3::new(0.0, 2.0, 0.0),
            },
            Step::Basis {
                u: DVec3::X,
                v: DVec3::Y,
                a: DVec3::Y,
                b: DVec3::NEG_X,
            },
            Step::Matrix {
                m: [
                    [2.0, 0.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            },
            Step::Inverse {
                of: Box::new(Step::AxisAngle {
                    axis: DVec3::Z,
                    angle_rad: 3.0 * quarter,
                }),
            },
        ];
        let partials = partial_products(&steps).unwrap();
        // At whole numbers the replay is exactly where the steps put the model.
        assert_approx_eq!(replay_matrix(&steps, 0.0).unwrap(), DMat4::IDENTITY);
        for (k, p) in partials.iter().enumerate() {
            assert_approx_eq!(replay_matrix(&steps, (k + 1) as f64).unwrap(), *p);
        }
        // Out of range and NaN are clamped.
        assert_approx_eq!(replay_matrix(&steps, 99.0).unwrap(), partials[4]);
        assert_approx_eq!(replay_matrix(&steps, -1.0).unwrap(), DMat4::IDENTITY);
        assert_approx_eq!(replay_matrix(&steps, f64::NAN).unwrap(), DMat4::IDENTITY);
        // A third of the quarter turn: x has turned by 30°.
        let x = replay_matrix(&steps, 1.0 / 3.0)
            .unwrap()
            .transform_vector3(DVec3::X);
        assert_approx_eq!(x, DVec3::new(0.75_f64.sqrt(), 0.5, 0.0));
        // Halfway through the translation, after the whole turn.
        let mid = replay_matrix(&steps, 1.5).unwrap();
        assert_approx_eq!(mid.transform_point3(DVec3::ZERO), DVec3::new(0.0, 1.0, 0.0));
        assert_approx_eq!(mid.transform_vector3(DVec3::X), DVec3::Y);
        // The basis step (x → y, y → −x: a quarter turn about z) turns by half of it.
        let half_basis = step_at_fraction(&steps[2], 0.5).unwrap();
        let s = 0.5_f64.sqrt();
        assert_approx_eq!(
            half_basis.transform_vector3(DVec3::X),
            DVec3::new(s, s, 0.0)
        );
        // The scale grows linearly: x is stretched by 1.5 halfway.
        let half_scale = step_at_fraction(&steps[3], 0.5).unwrap();
        assert_approx_eq!(
            half_scale.transform_vector3(DVec3::X),
            DVec3::new(1.5, 0.0, 0.0)
        );
        // The undo of a three-quarter turn plays it backwards: a third of the
        // way it has turned back by a quarter (not forwards the short way).
        let back = step_at_fraction(&steps[4], 1.0 / 3.0).unwrap();
        assert_approx_eq!(back.transform_vector3(DVec3::X), DVec3::NEG_Y);
        // Each step is in between its ends: neither where it starts nor where it ends.
        for k in 0..steps.len() {
            let start = replay_matrix(&steps, k as f64).unwrap();
            let end = replay_matrix(&steps, (k + 1) as f64).unwrap();
            let mid = replay_matrix(&steps, k as f64 + 0.5).unwrap();
            assert!(max_abs_diff4(&mid, &start) > 0.1, "step {k}");
            assert!(max_abs_diff4(&mid, &end) > 0.1, "step {k}");
        }
        // An undo of a matrix whose path passes a singular matrix (−I at half
        // way) still has a matrix at every fraction.
        let flip = Step::Matrix {
            m: [
                [-1.0, 0.0, 0.0, 0.0],
                [0.0, -1.0, 0.0, 0.0],
                [0.0, 0.0, -1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
        };
        let undo = Step::Inverse { of: Box::new(flip) };
        assert!(step_at_fraction(&undo, 0.5).unwrap().is_finite());
    }

    #[test]
    fn failures_name_the_step() {
        let steps = [
            Step::Translate {
                translation: DVec3::X,
            },
            Step::Inverse {
                of: Box::new(Step::Matrix { m: [[1.0; 4]; 4] }),
            },
        ];
        let e = composite(&steps).unwrap_err();
        assert_eq!(e.index, 1);
        assert!(
            e.to_string().starts_with("step 2 (inverse): cannot invert"),
            "{e}"
        );
        let mut deep = Step::Translate {
            translation: DVec3::X,
        };
        for _ in 0..=MAX_STEP_DEPTH + 1 {
            deep = Step::Inverse { of: Box::new(deep) };
        }
        assert_eq!(deep.matrix(), Err(StepError::TooDeep));
    }
}
