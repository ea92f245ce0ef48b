//! Tutorial section 5: rotation from an axis and an angle (Rodrigues' formula),
//! with every part of the sum kept for display.

use glam::{DMat3, DMat4, DVec3};

/// Why an axis or an angle was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxisAngleError {
    /// The axis has length zero (or too small to normalize reliably).
    #[error(
        "the axis has length {length:e}; a rotation axis needs a non-zero direction, such as 0 0 1"
    )]
    ZeroAxis {
        /// The measured length.
        length: f64,
    },
    /// An axis component is NaN or infinite.
    #[error("axis component {index} is {value}; every component must be a finite number")]
    NonFiniteAxis {
        /// Which component (0, 1 or 2).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The angle is NaN or infinite.
    #[error("the angle is {0}; it must be a finite number (radians, or with a unit such as 30deg)")]
    NonFiniteAngle(f64),
}

/// Axes shorter than this are rejected: normalizing them would amplify rounding
/// noise into the direction.
pub const MIN_AXIS_LENGTH: f64 = 1e-12;

/// A rotation axis of length 1, made from any non-zero finite vector.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UnitAxis {
    unit: DVec3,
    /// Length of the vector as given, before normalizing.
    given_length: f64,
}

impl UnitAxis {
    /// Normalizes `axis`; errors on a zero, tiny or non-finite vector.
    ///
    /// ```
    /// use mat4lab_core::rodrigues::UnitAxis;
    /// let a = UnitAxis::new(glam::DVec3::new(0.0, 0.0, 2.0)).unwrap();
    /// assert_eq!(a.get(), glam::DVec3::Z);
    /// assert!(a.was_normalized());
    /// assert!(UnitAxis::new(glam::DVec3::ZERO).is_err());
    /// ```
    pub fn new(axis: DVec3) -> Result<Self, AxisAngleError> {
        for (index, value) in axis.to_array().into_iter().enumerate() {
            if !value.is_finite() {
                return Err(AxisAngleError::NonFiniteAxis { index, value });
            }
        }
        // Scale first so that huge components (1e200) do not overflow the length.
        let scale = axis.abs().max_element();
        let length = if scale > 0.0 {
            (axis / scale).length() * scale
        } else {
            0.0
        };
        if !(length >= MIN_AXIS_LENGTH) || !length.is_finite() {
            return Err(AxisAngleError::ZeroAxis { length });
        }
        let unit = (axis / scale).normalize();
        Ok(Self {
            unit,
            given_length: length,
        })
    }

    /// The unit vector `u`.
    pub fn get(&self) -> DVec3 {
        self.unit
    }

    /// The length of the vector as it was given.
    pub fn given_length(&self) -> f64 {
        self.given_length
    }

    /// True when the given vector was not already of length 1 (within 1e-12),
    /// so the UI should say that it normalized it.
    pub fn was_normalized(&self) -> bool {
        (self.given_length - 1.0).abs() > 1e-12
    }
}

/// The cross-product matrix `U` of `u` (tutorial section 5): `U x = u × x`.
///
/// ```
/// use mat4lab_core::rodrigues::cross_matrix;
/// use glam::DVec3;
/// let u = DVec3::new(1.0, 2.0, 3.0);
/// let x = DVec3::new(-1.0, 0.5, 4.0);
/// assert!((cross_matrix(u) * x - u.cross(x)).length() < 1e-12);
/// ```
pub fn cross_matrix(u: DVec3) -> DMat3 {
    // Written by rows as in the tutorial, stored by columns for glam.
    DMat3::from_cols(
        DVec3::new(0.0, u.z, -u.y),
        DVec3::new(-u.z, 0.0, u.x),
        DVec3::new(u.y, -u.x, 0.0),
    )
}

/// Every term of Rodrigues' formula `M = I + (sin α) U + (1 − cos α) U²`
/// (tutorial section 5), as 3 × 3 matrices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodriguesParts {
    /// The unit axis `u`.
    pub axis: DVec3,
    /// The angle `α` in radians.
    pub angle_rad: f64,
    /// `U`, the cross-product matrix of `u`.
    pub u: DMat3,
    /// `U² = U U`.
    pub u2: DMat3,
    /// `(sin α) U`.
    pub sin_u: DMat3,
    /// `(1 − cos α) U²`.
    pub one_minus_cos_u2: DMat3,
    /// `M = I + (sin α) U + (1 − cos α) U²`.
    pub m: DMat3,
}

impl RodriguesParts {
    /// Computes every part for a unit axis and a finite angle.
    ///
    /// ```
    /// use mat4lab_core::rodrigues::{RodriguesParts, UnitAxis};
    /// use mat4lab_core::assert_approx_eq;
    /// let u = UnitAxis::new(glam::DVec3::Z).unwrap();
    /// let p = RodriguesParts::new(u, std::f64::consts::FRAC_PI_2).unwrap();
    /// // A quarter turn about z takes x to y.
    /// assert_approx_eq!(p.m * glam::DVec3::X, glam::DVec3::Y);
    /// ```
    pub fn new(axis: UnitAxis, angle_rad: f64) -> Result<Self, AxisAngleError> {
        if !angle_rad.is_finite() {
            return Err(AxisAngleError::NonFiniteAngle(angle_rad));
        }
        let u_vec = axis.get();
        let u = cross_matrix(u_vec);
        let u2 = u * u;
        let (s, c) = angle_rad.sin_cos();
        let sin_u = u * s;
        let one_minus_cos_u2 = u2 * (1.0 - c);
        let m = DMat3::IDENTITY + sin_u + one_minus_cos_u2;
        Ok(Self {
            axis: u_vec,
            angle_rad,
            u,
            u2,
            sin_u,
            one_minus_cos_u2,
            m,
        })
    }

    /// `M` homogenized to 4 × 4.
    pub fn m4(&self) -> DMat4 {
        DMat4::from_mat3(self.m)
    }
}

/// Rodrigues' rotation matrix, homogenized to 4 × 4, from any non-zero axis
/// (normalized here) and an angle in radians.
///
/// ```
/// use mat4lab_core::rodrigues::rotation;
/// let m = rotation(glam::DVec3::new(0.0, 0.0, 5.0), 0.0).unwrap();
/// assert_eq!(m, glam::DMat4::IDENTITY);
/// assert!(rotation(glam::DVec3::ZERO, 1.0).is_err());
/// ```
pub fn rotation(axis: DVec3, angle_rad: f64) -> Result<DMat4, AxisAngleError> {
    Ok(RodriguesParts::new(UnitAxis::new(axis)?, angle_rad)?.m4())
}
