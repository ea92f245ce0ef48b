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
