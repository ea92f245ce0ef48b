//! Approximate float comparison: the one helper every test and check goes through.

use glam::{DMat3, DMat4, DVec3};

/// The default tolerance for comparing results of the tutorial's constructions.
///
/// Rodrigues, S Rᵀ and the inverses take a few dozen f64 operations on values of
/// size about 1, so their rounding error is far below 1e-12; 1e-9 leaves room for
/// inputs of size up to about 1e3 without hiding a real mistake (which is of size
/// 1e-2 or more).
pub const DEFAULT_TOL: f64 = 1e-9;

/// True when `a` and `b` differ by at most `tol`, absolutely or relative to the
/// larger magnitude (so it works for both tiny and huge values).
///
/// NaN is never approximately equal to anything.
///
/// ```
/// use mat4lab_core::approx::approx_eq;
/// assert!(approx_eq(0.1 + 0.2, 0.3, 1e-12));
/// assert!(!approx_eq(1.0, 1.001, 1e-6));
/// assert!(!approx_eq(f64::NAN, f64::NAN, 1.0));
/// ```
pub fn approx_eq(a: f64, b: f64, tol: f64) -> bool {
    if a.is_nan() || b.is_nan() {
        return false;
    }
    if a == b {
        return true;
    }
    let diff = (a - b).abs();
    diff <= tol || diff <= tol * a.abs().max(b.abs())
}

/// The largest absolute entry-wise difference of two 4 × 4 matrices.
pub fn max_abs_diff4(a: &DMat4, b: &DMat4) -> f64 {
    let (a, b) = (a.to_cols_array(), b.to_cols_array());
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The largest absolute entry-wise difference of two 3 × 3 matrices.
pub fn max_abs_diff3(a: &DMat3, b: &DMat3) -> f64 {
    let (a, b) = (a.to_cols_array(), b.to_cols_array());
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Values that can be compared approximately, entry by entry.
pub trait ApproxEq {
    /// True when every entry of `self` and `other` is within `tol` (see [`approx_eq`]).
    fn approx_eq(&self, other: &Self, tol: f64) -> bool;
}

impl ApproxEq for f64 {
    fn approx_eq(&self, other: &Self, tol: f64) -> bool {
        approx_eq(*self, *other, tol)
    }
}

impl ApproxEq for DVec3 {
    fn approx_eq(&self, other: &Self, tol: f64) -> bool {
        self.to_array()
            .iter()
            .zip(other.to_array().iter())
            .all(|(a, b)| approx_eq(*a, *b, tol))
    }
}

impl ApproxEq for glam::DVec4 {
    fn approx_eq(&self, other: &Self, tol: f64) -> bool {
        self.to_array()
            .iter()
            .zip(other.to_array().iter())
            .all(|(a, b)| approx_eq(*a, *b, tol))
    }
}

impl ApproxEq for DMat3 {
    fn approx_eq(&self, other: &Self, tol: f64) -> bool {
        self.to_cols_array()
            .iter()
            .zip(other.to_cols_array().iter())
            .all(|(a, b)| approx_eq(*a, *b, tol))
    }
}

impl ApproxEq for DMat4 {
    fn approx_eq(&self, other: &Self, tol: f64) -> bool {
        self.to_cols_array()
            .iter()
            .zip(other.to_cols_array().iter())
            .all(|(a, b)| approx_eq(*a, *b, tol))
    }
}

impl ApproxEq for [[f64; 4]; 4] {
    fn approx_eq(&self, other: &Self, tol: f64) -> bool {
        self.iter()
            .flatten()
            .zip(other.iter().flatten())
            .all(|(a, b)| approx_eq(*a, *b, tol))
    }
}

impl<const N: usize> ApproxEq for [f64; N] {
    fn approx_eq(&self, other: &Self, tol: f64) -> bool {
        self.iter()
            .zip(other.iter())
            .all(|(a, b)| approx_eq(*a, *b, tol))
    }
}

/// Asserts that two values are approximately equal (see [`ApproxEq`]), with
/// [`DEFAULT_TOL`] or a given tolerance, printing both on failure.
///
/// ```
/// use mat4lab_core::assert_approx_eq;
/// assert_approx_eq!(0.1 + 0.2, 0.3);
/// assert_approx_eq!(1.0, 1.0 + 1e-7, 1e-6);
/// ```
#[macro_export]
macro_rules! assert_approx_eq {
    ($a:expr, $b:expr) => {
        $crate::assert_approx_eq!($a, $b, $crate::approx::DEFAULT_TOL)
    };
    ($a:expr, $b:expr, $tol:expr) => {{
        let (a, b, tol) = (&$a, &$b, $tol);
        assert!(
            $crate::approx::ApproxEq::approx_eq(a, b, tol),
            "not approximately equal (tol {}):\n  left: {:?}\n right: {:?}",
            tol,
            a,
            b
        );
    }};
}
