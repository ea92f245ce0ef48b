//! Tutorial section 4: the rotation taking an orthonormal pair `u, v` to another
//! pair `a, b`, as `M = S Rᵀ` with `R = [u v u×v]` and `S = [a b a×b]`.
//!
//! Pairs that are not unit or not perpendicular are errors with the measured
//! error; [`gram_schmidt`] is a separate, explicit fix the UI can offer.

use glam::{DMat3, DMat4, DVec3};

/// How far from unit length and from perpendicular a pair may be (tutorial
/// section 4 assumes both exactly).
///
/// 1e-6 accepts values typed as expressions (`sqrt(2)/2`) and anything computed
/// in f64, and rejects four-digit roundings such as `0.7071` (error 1.4e-5),
/// for which the UI offers [`gram_schmidt`]. With errors below 1e-6, `S Rᵀ` is
/// a rotation to within about 1e-6, far below what the screen shows.
pub const BASIS_TOL: f64 = 1e-6;

/// Why a pair was rejected, naming the vector(s) by their tutorial names.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BasisError {
    /// A component is NaN or infinite.
    #[error("{name} has a component that is not a finite number")]
    NonFinite {
        /// `"u"`, `"v"`, `"a"` or `"b"`.
        name: &'static str,
    },
    /// The vector is not of length 1.
    #[error(
        "{name} has length {length}, not 1 (off by {error:.3e}, tolerance {tol:e}); normalize it or use Gram–Schmidt"
    )]
    NotUnit {
        /// `"u"`, `"v"`, `"a"` or `"b"`.
        name: &'static str,
        /// `|name|`.
        length: f64,
        /// `| |name| − 1 |`.
        error: f64,
        /// The tolerance.
        tol: f64,
    },
    /// The two vectors are not perpendicular.
    #[error(
        "{first} and {second} are not perpendicular: {first} · {second} = {dot:.3e} (tolerance {tol:e}); use Gram–Schmidt to fix {second}"
    )]
    NotPerpendicular {
        /// `"u"` or `"a"`.
        first: &'static str,
        /// `"v"` or `"b"`.
        second: &'static str,
        /// The dot product (the cosine of the angle between them).
        dot: f64,
        /// The tolerance.
        tol: f64,
    },
    /// Gram–Schmidt cannot fix a zero vector or a parallel pair.
    #[error(
        "{name} is zero or parallel to the first vector, so no perpendicular direction can be made from it"
    )]
    Degenerate {
        /// The vector that cannot be used.
        name: &'static str,
    },
}

impl BasisError {
    /// The names of the vectors the error is about (`["u"]`, `["u", "v"]`, …).
    pub fn names(&self) -> Vec<&'static str> {
        match self {
            BasisError::NonFinite { name }
            | BasisError::NotUnit { name, .. }
            | BasisError::Degenerate { name } => vec![name],
            BasisError::NotPerpendicular { first, second, .. } => vec![first, second],
        }
    }
}

/// Checks that `x` (called `name` in errors) is finite and of length 1 within `tol`.
pub fn check_unit(name: &'static str, x: DVec3, tol: f64) -> Result<(), BasisError> {
    if !x.is_finite() {
        return Err(BasisError::NonFinite { name });
    }
    let length = x.length();
    let error = (length - 1.0).abs();
    if !(error <= tol) {
        return Err(BasisError::NotUnit {
            name,
            length,
            error,
            tol,
        });
    }
    Ok(())
}

/// Checks that `(first, second)` is an orthonormal pair within `tol`: each of
/// length 1, and `first · second` = 0.
///
/// ```
/// use mat4lab_core::basis::{check_pair, BasisError};
/// use glam::DVec3;
/// assert!(check_pair(("u", DVec3::X), ("v", DVec3::Y), 1e-6).is_ok());
/// let e = check_pair(("u", DVec3::X), ("v", DVec3::new(0.6, 0.8, 0.0)), 1e-6).unwrap_err();
/// assert!(matches!(e, BasisError::NotPerpendicular { .. }));
/// ```
pub fn check_pair(
    first: (&'static str, DVec3),
    second: (&'static str, DVec3),
    tol: f64,
) -> Result<(), BasisError> {
    check_unit(first.0, first.1, tol)?;
    check_unit(second.0, second.1, tol)?;
    let dot = first.1.dot(second.1);
    if !(dot.abs() <= tol) {
        return Err(BasisError::NotPerpendicular {
            first: first.0,
            second: second.0,
            dot,
            tol,
        });
    }
    Ok(())
}

/// The 3 × 3 matrix with columns `x`, `y`, `x × y` (tutorial section 4: `R`
/// from `u, v`; `S` from `a, b`).
pub fn frame(x: DVec3, y: DVec3) -> DMat3 {
    DMat3::from_cols(x, y, x.cross(y))
}

/// Every part of `M = S Rᵀ` (tutorial section 4), with the checks `M u = a`
/// and `M v = b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasisRotation {
    /// `u`.
    pub u: DVec3,
    /// `v`.
    pub v: DVec3,
    /// `w = u × v`.
    pub w: DVec3,
    /// `a`.
    pub a: DVec3,
    /// `b`.
    pub b: DVec3,
    /// `a × b`.
    pub a_cross_b: DVec3,
    /// `R = [u v w]`.
    pub r: DMat3,
    /// `S = [a b a×b]`.
    pub s: DMat3,
    /// `M = S Rᵀ`.
    pub m: DMat3,
}

impl BasisRotation {
    /// Builds `M = S Rᵀ` from two orthonormal pairs, checked within [`BASIS_TOL`].
    ///
    /// ```
    /// use mat4lab_core::basis::BasisRotation;
    /// use mat4lab_core::assert_approx_eq;
    /// use glam::DVec3;
    /// // Take x to y and y to z.
    /// let b = BasisRotation::new(DVec3::X, DVec3::Y, DVec3::Y, DVec3::Z).unwrap();
    /// assert_approx_eq!(b.m * DVec3::X, DVec3::Y);
    /// assert_approx_eq!(b.m * DVec3::Z, DVec3::X); // w = z goes to a × b = x
    /// assert!(BasisRotation::new(DVec3::X, DVec3::X, DVec3::Y, DVec3::Z).is_err());
    /// ```
    pub fn new(u: DVec3, v: DVec3, a: DVec3, b: DVec3) -> Result<Self, BasisError> {
        Self::with_tol(u, v, a, b, BASIS_TOL)
    }

    /// Like [`BasisRotation::new`] with a chosen tolerance.
    pub fn with_tol(u: DVec3, v: DVec3, a: DVec3, b: DVec3, tol: f64) -> Result<Self, BasisError> {
        check_pair(("u", u), ("v", v), tol)?;
        check_pair(("a", a), ("b", b), tol)?;
        // Section 4: R = [u v u×v], S = [a b a×b], M = S Rᵀ.
        let r = frame(u, v);
        let s = frame(a, b);
        Ok(Self {
            u,
            v,
            w: r.z_axis,
            a,
            b,
            a_cross_b: s.z_axis,
            r,
            s,
            m: s * r.transpose(),
        })
    }

    /// `M` homogenized to 4 × 4 (tutorial section 2).
    pub fn m4(&self) -> DMat4 {
        crate::homogenize(&self.m)
    }

    /// `|M u − a|`, the residual of the check `M u = a`.
    pub fn mu_error(&self) -> f64 {
        (self.m * self.u - self.a).length()
    }

    /// `|M v − b|`, the residual of the check `M v = b`.
    pub fn mv_error(&self) -> f64 {
        (self.m * self.v - self.b).length()
    }
}

/// Gram–Schmidt: the orthonormal pair closest in spirit to `(x, y)`: `x`
/// normalized, and `y` minus its part along `x`, normalized.
///
/// This is the explicit fix the UI offers for a rejected pair; nothing calls
/// it silently. `names` are used in errors.
///
/// ```
/// use mat4lab_core::basis::{gram_schmidt, check_pair};
/// use glam::DVec3;
/// let (u, v) = gram_schmidt(("u", DVec3::new(0.7071, 0.7071, 0.0)), ("v", DVec3::new(0.0, 1.0, 0.0))).unwrap();
/// assert!(check_pair(("u", u), ("v", v), 1e-12).is_ok());
/// assert!(gram_schmidt(("u", DVec3::X), ("v", DVec3::X * 2.0)).is_err());
/// ```
pub fn gram_schmidt(
    x: (&'static str, DVec3),
    y: (&'static str, DVec3),
) -> Result<(DVec3, DVec3), BasisError> {
    for (name, vector) in [x, y] {
        if !vector.is_finite() {
            return Err(BasisError::NonFinite { name });
        }
    }
    let scale = x.1.abs().max_element();
    if !(scale > 0.0) {
        return Err(BasisError::Degenerate { name: x.0 });
    }
    let e0 = (x.1 / scale).normalize_or_zero();
    let y_scale = y.1.abs().max_element();
    if !(y_scale > 0.0) {
        return Err(BasisError::Degenerate { name: y.0 });
    }
    let y_scaled = y.1 / y_scale;
    let rest = y_scaled - e0 * y_scaled.dot(e0);
    // A remainder below 1e-9 of y's size is rounding noise: y is parallel to x.
    if !(rest.length() > 1e-9 * y_scaled.length()) {
        return Err(BasisError::Degenerate { name: y.0 });
    }
    let e1 = rest.normalize_or_zero();
    // A second pass removes what rounding left along e0.
    let e1 = (e1 - e0 * e1.dot(e0)).normalize_or_zero();
    Ok((e0, e1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;

    #[test]
    fn s_r_transpose_takes_u_to_a_and_v_to_b() {
        let h = 0.5f64.sqrt();
        let (u, v) = (DVec3::new(h, h, 0.0), DVec3::new(-h, h, 0.0));
        let (a, b) = (DVec3::Z, DVec3::X);
        let br = BasisRotation::new(u, v, a, b).unwrap();
        assert_approx_eq!(br.m * u, a);
        assert_approx_eq!(br.m * v, b);
        assert_approx_eq!(br.w, DVec3::Z);
        assert_approx_eq!(br.a_cross_b, DVec3::Y);
        assert_approx_eq!(br.m.determinant(), 1.0);
        assert_approx_eq!(br.m.transpose() * br.m, DMat3::IDENTITY);
        assert!(br.mu_error() < 1e-15 && br.mv_error() < 1e-15);
        // The columns of M are the images of the axes.
        assert_approx_eq!(br.m4().col(0).truncate(), br.m * DVec3::X);
    }

    #[test]
    fn same_pair_gives_the_identity() {
        let br = BasisRotation::new(DVec3::Y, DVec3::Z, DVec3::Y, DVec3::Z).unwrap();
        assert_approx_eq!(br.m, DMat3::IDENTITY);
    }

    #[test]
    #[allow(clippy::approx_constant)] // 0.7071 is the student's rounding of 1/√2, on purpose.
    fn errors_carry_the_measured_error() {
        match BasisRotation::new(DVec3::X * 2.0, DVec3::Y, DVec3::Y, DVec3::Z) {
            Err(BasisError::NotUnit {
                name: "u", error, ..
            }) => assert_approx_eq!(error, 1.0),
            other => panic!("{other:?}"),
        }
        let s = 0.6;
        match BasisRotation::new(DVec3::X, DVec3::Y, DVec3::Y, DVec3::new(0.0, s, 0.8)) {
            Err(e @ BasisError::NotPerpendicular { .. }) => {
                assert_eq!(e.names(), vec!["a", "b"]);
                assert!(e.to_string().contains("6.000e-1"), "{e}");
            }
            other => panic!("{other:?}"),
        }
        // Four-digit roundings are rejected with the error shown …
        let e = BasisRotation::new(
            DVec3::new(0.7071, 0.7071, 0.0),
            DVec3::Z,
            DVec3::X,
            DVec3::Y,
        )
        .unwrap_err();
        assert!(matches!(e, BasisError::NotUnit { name: "u", .. }), "{e}");
        // … and Gram–Schmidt fixes them.
        let (u, v) = gram_schmidt(("u", DVec3::new(0.7071, 0.7071, 0.0)), ("v", DVec3::Z)).unwrap();
        assert!(BasisRotation::new(u, v, DVec3::X, DVec3::Y).is_ok());
        assert!(matches!(
            gram_schmidt(("u", DVec3::ZERO), ("v", DVec3::Z)),
            Err(BasisError::Degenerate { name: "u" })
        ));
        assert!(matches!(
            gram_schmidt(("u", DVec3::X), ("v", DVec3::NAN)),
            Err(BasisError::NonFinite { name: "v" })
        ));
    }
}
