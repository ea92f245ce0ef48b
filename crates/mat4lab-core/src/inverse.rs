//! Tutorial section 3: the transpose, the rigid inverse `(TM)⁻¹ = Mᵀ T⁻¹`, the
//! general inverse for comparison, and the residual `|(TM)(TM)⁻¹ − I|` of each.

use glam::{DMat3, DMat4, DVec3};

use crate::approx::max_abs_diff4;
use crate::homogeneous::{translation, world_from_model};

/// Why [`rigid_inverse`] refused a matrix: which check failed, and by how much.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigidError {
    /// An entry is NaN or infinite.
    #[error("entry M_{row}{col} is {value}; every entry must be a finite number")]
    NonFinite {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The value.
        value: f64,
    },
    /// `MᵀM` differs from `I`, so the upper-left block is not a rotation (or reflection).
    #[error(
        "the upper-left 3 × 3 block is not orthonormal: Mᵀ M differs from I by {error:e} (tolerance {tol:e}), so Mᵀ is not its inverse; use the general inverse"
    )]
    NotOrthonormal {
        /// `max |(MᵀM − I)_ij|`.
        error: f64,
        /// The tolerance it was checked against.
        tol: f64,
    },
    /// The last row is not `0 0 0 1`.
    #[error(
        "the last row is not 0 0 0 1 (it differs by {error:e}, tolerance {tol:e}), so the matrix is not a rotation followed by a translation"
    )]
    LastRow {
        /// `max |last row − (0 0 0 1)|`.
        error: f64,
        /// The tolerance it was checked against.
        tol: f64,
    },
}

/// Why [`general_inverse`] refused a matrix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InverseError {
    /// The determinant is zero (or too small relative to the entries), so no inverse exists.
    #[error("the matrix is singular (determinant {det:e}); it has no inverse")]
    Singular {
        /// The determinant.
        det: f64,
    },
    /// An entry is NaN or infinite.
    #[error("the matrix has an entry that is not a finite number")]
    NonFinite,
    /// The inverse computed in f64 is dominated by rounding: `M M⁻¹` misses `I`.
    #[error(
        "the matrix is nearly singular: computed in f64, its inverse misses M M⁻¹ = I by {residual:e} (more than {NEARLY_SINGULAR_RESIDUAL:e}), so it would be rounding noise"
    )]
    NearlySingular {
        /// `max |(M M⁻¹ − I)_ij|` (or of `M⁻¹ M`), whichever is larger.
        residual: f64,
    },
}

/// Largest residual `|M M⁻¹ − I|` that [`general_inverse`] accepts; above it the
/// computed inverse is dominated by rounding (condition number beyond ~1e10).
pub const NEARLY_SINGULAR_RESIDUAL: f64 = 1e-6;

/// The transpose `Mᵀ` of a 3 × 3 matrix: `(Mᵀ)_ij = M_ji` (tutorial section 3).
///
/// ```
/// use mat4lab_core::{inverse::transpose3, rows3, DMat3};
/// let m = DMat3::from_cols_array(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
/// assert_eq!(rows3(&transpose3(&m))[0][1], rows3(&m)[1][0]);
/// ```
pub fn transpose3(m: &DMat3) -> DMat3 {
    m.transpose()
}

/// The transpose of a 4 × 4 matrix: `(Mᵀ)_ij = M_ji`.
pub fn transpose4(m: &DMat4) -> DMat4 {
    m.transpose()
}

/// The parts of the rigid inverse `(TM)⁻¹ = Mᵀ T⁻¹` (tutorial section 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidInverse {
    /// `M`, the upper-left block of the input.
    pub m: DMat3,
    /// `t`, the last column of the input.
    pub t: DVec3,
    /// `Mᵀ`, which is `M⁻¹` for a rotation.
    pub m_transpose: DMat3,
    /// `T⁻¹ = T(−t)`.
    pub t_inverse: DMat4,
    /// `−Mᵀ t`, the last column of the inverse.
    pub last_column: DVec3,
    /// `(TM)⁻¹ = [Mᵀ  −Mᵀt; 0 1]`.
    pub inverse: DMat4,
}

/// The largest `|(MᵀM − I)_ij|`: 0 for an orthonormal `M`.
pub fn orthonormality_error(m: &DMat3) -> f64 {
    crate::approx::max_abs_diff3(&(m.transpose() * *m), &DMat3::IDENTITY)
}

fn check_finite(m: &DMat4) -> Result<(), RigidError> {
    for (row, r) in crate::rows(m).iter().enumerate() {
        for (col, value) in r.iter().enumerate() {
            if !value.is_finite() {
                return Err(RigidError::NonFinite {
                    row,
                    col,
                    value: *value,
                });
            }
        }
    }
    Ok(())
}

/// The rigid inverse `(TM)⁻¹ = Mᵀ T⁻¹` of a rotation followed by a translation
/// (tutorial section 3), with its last column `−Mᵀ t`.
///
/// The input must have an orthonormal upper-left block and the last row
/// `0 0 0 1`, each within `tol`; otherwise the error names the failed check and
/// its size. (A reflection passes: `Mᵀ` is its inverse too.)
///
/// ```
/// use mat4lab_core::inverse::rigid_inverse;
/// use mat4lab_core::homogeneous::world_from_model;
/// use mat4lab_core::{assert_approx_eq, DMat3, DMat4, DVec3};
/// let tm = world_from_model(&DMat3::from_rotation_z(1.0), DVec3::new(1.0, 2.0, 3.0));
/// let inv = rigid_inverse(&tm, 1e-9).unwrap();
/// assert_approx_eq!(tm * inv.inverse, DMat4::IDENTITY);
/// assert_approx_eq!(inv.last_column, -(inv.m_transpose * DVec3::new(1.0, 2.0, 3.0)));
/// // A scale is not rigid:
/// let err = rigid_inverse(&DMat4::from_scale(DVec3::splat(2.0)), 1e-9).unwrap_err();
/// assert!(err.to_string().contains("not orthonormal"));
/// ```
pub fn rigid_inverse(tm: &DMat4, tol: f64) -> Result<RigidInverse, RigidError> {
    check_finite(tm)?;
    let r = crate::rows(tm);
    let last_row_error = r[3]
        .iter()
        .zip([0.0, 0.0, 0.0, 1.0])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if last_row_error > tol {
        return Err(RigidError::LastRow {
            error: last_row_error,
            tol,
        });
    }
    let m = DMat3::from_mat4(*tm);
    let error = orthonormality_error(&m);
    if !(error <= tol) {
        return Err(RigidError::NotOrthonormal { error, tol });
    }
    let t = tm.col(3).truncate();
    // Section 3: (TM)⁻¹ = M⁻¹ T⁻¹ = Mᵀ T(−t), whose last column is −Mᵀ t.
    let m_transpose = m.transpose();
    let last_column = -(m_transpose * t);
    Ok(RigidInverse {
        m,
        t,
        m_transpose,
        t_inverse: translation(-t),
        last_column,
        inverse: world_from_model(&m_transpose, last_column),
    })
}

/// The general inverse `M⁻¹` (by cofactors, as glam computes it), for
/// comparison with the rigid one; an error for a singular matrix.
///
/// A matrix counts as singular when its determinant is 0, and as nearly
/// singular when the computed inverse misses `M M⁻¹ = I` by more than
/// [`NEARLY_SINGULAR_RESIDUAL`]. When the determinant itself overflows or
/// underflows (entries near 1e±80 and beyond), each row is first scaled by a
/// power of two, which is exact in binary floating point.
///
/// (Until issue #8 the test was `|det M| ≤ 1e-12 · s⁴` with `s` the largest
/// entry, which called a translation by 1000, of determinant 1, singular.)
///
/// ```
/// use mat4lab_core::inverse::general_inverse;
/// use mat4lab_core::{assert_approx_eq, DMat4, DVec3};
/// let m = DMat4::from_scale(DVec3::new(2.0, 4.0, 8.0));
/// assert_approx_eq!(general_inverse(&m).unwrap() * m, DMat4::IDENTITY);
/// assert!(general_inverse(&DMat4::ZERO).is_err());
/// let far = DMat4::from_translation(DVec3::new(1e30, 0.0, 0.0));
/// assert_eq!(general_inverse(&far).unwrap(), DMat4::from_translation(DVec3::new(-1e30, 0.0, 0.0)));
/// ```
pub fn general_inverse(m: &DMat4) -> Result<DMat4, InverseError> {
    if !m.is_finite() {
        return Err(InverseError::NonFinite);
    }
    // The inverse and its residual, when the determinant is a usable number.
    let attempt = |x: &DMat4| -> Option<(DMat4, f64)> {
        let det = x.determinant();
        if !(det.abs() > 0.0) || !det.is_finite() {
            return None;
        }
        let inv = x.inverse();
        if !inv.is_finite() {
            return None;
        }
        Some((inv, residual(x, &inv).max(residual(&inv, x))))
    };
    let accept = |(inv, miss): (DMat4, f64)| {
        if miss <= NEARLY_SINGULAR_RESIDUAL {
            Ok(inv)
        } else {
            Err(InverseError::NearlySingular { residual: miss })
        }
    };
    if let Some(found) = attempt(m) {
        return accept(found);
    }
    let singular = InverseError::Singular {
        det: m.determinant(),
    };
    // Row equilibration: D M with D = diag(2^-e_i) brings each row's largest
    // entry near 1; powers of two scale exactly, and M⁻¹ = (D M)⁻¹ D.
    let mut rows = crate::rows(m);
    let mut exponents = [0i32; 4];
    for (row, e) in rows.iter_mut().zip(&mut exponents) {
        let largest = row.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        if largest == 0.0 {
            return Err(singular);
        }
        // The exponent of a finite non-zero f64 is within ±1075: the cast is lossless.
        #[allow(clippy::cast_possible_truncation)]
        let exponent = largest.log2().round() as i32;
        *e = exponent;
        for x in row.iter_mut() {
            *x = times_pow2(*x, -exponent);
        }
    }
    let Some(found) = attempt(&crate::from_rows(rows)) else {
        return Err(singular);
    };
    let mut inv = crate::rows(&accept(found)?);
    for row in &mut inv {
        for (x, e) in row.iter_mut().zip(exponents) {
            *x = times_pow2(*x, -e);
        }
    }
    let inv = crate::from_rows(inv);
    if !inv.is_finite() {
        return Err(singular);
    }
    Ok(inv)
}

/// `x · 2^e`, exact unless the result overflows or goes subnormal; in two
/// halves, so that `2^e` itself stays in range for `|e|` up to about 2000.
fn times_pow2(x: f64, e: i32) -> f64 {
    let half = e / 2;
    x * 2f64.powi(half) * 2f64.powi(e - half)
}

/// The residual `max |(M M⁻¹ − I)_ij|` of a claimed inverse: how far the
/// check `(TM)(TM)⁻¹ = I` of tutorial section 3 is from exact.
///
/// ```
/// use mat4lab_core::inverse::residual;
/// use mat4lab_core::DMat4;
/// assert_eq!(residual(&DMat4::IDENTITY, &DMat4::IDENTITY), 0.0);
/// ```
pub fn residual(m: &DMat4, inverse: &DMat4) -> f64 {
    max_abs_diff4(&(*m * *inverse), &DMat4::IDENTITY)
}

/// Both inverses of one `T M` side by side, with their residuals, as the
/// inverse lesson shows them.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseComparison {
    /// The rigid inverse, or why it does not apply.
    pub rigid: Result<RigidInverse, RigidError>,
    /// The general inverse, or why it does not exist.
    pub general: Result<DMat4, InverseError>,
    /// `|(TM)(TM)⁻¹ − I|` for the rigid inverse.
    pub rigid_residual: Option<f64>,
    /// `|(TM)(TM)⁻¹ − I|` for the general inverse.
    pub general_residual: Option<f64>,
}

/// Computes both inverses of `tm` and their residuals.
///
/// ```
/// use mat4lab_core::inverse::compare_inverses;
/// use mat4lab_core::homogeneous::world_from_model;
/// use mat4lab_core::{DMat3, DVec3};
/// let c = compare_inverses(&world_from_model(&DMat3::from_rotation_x(0.4), DVec3::ONE), 1e-9);
/// assert!(c.rigid_residual.unwrap() < 1e-12);
/// assert!(c.general_residual.unwrap() < 1e-12);
/// ```
pub fn compare_inverses(tm: &DMat4, tol: f64) -> InverseComparison {
    let rigid = rigid_inverse(tm, tol);
    let general = general_inverse(tm);
    InverseComparison {
        rigid_residual: rigid.as_ref().ok().map(|r| residual(tm, &r.inverse)),
        general_residual: general.as_ref().ok().map(|g| residual(tm, g)),
        rigid,
        general,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;
    use crate::rodrigues::rotation;

    #[test]
    fn rigid_inverse_spells_out_the_last_column() {
        let r = DMat3::from_mat4(rotation(DVec3::new(1.0, 2.0, 2.0), 0.7).unwrap());
        let t = DVec3::new(3.0, -1.0, 0.5);
        let tm = world_from_model(&r, t);
        let inv = rigid_inverse(&tm, 1e-9).unwrap();
        // Entry by entry as in the tutorial: −M_00 t_0 − M_10 t_1 − M_20 t_2, …
        let rows = crate::rows3(&r);
        for (i, got) in inv.last_column.to_array().into_iter().enumerate() {
            let expected = -(rows[0][i] * t.x + rows[1][i] * t.y + rows[2][i] * t.z);
            assert_approx_eq!(got, expected);
        }
        assert_approx_eq!(inv.inverse, homogenize_t(&inv.m_transpose) * inv.t_inverse);
        assert_approx_eq!(inv.inverse, general_inverse(&tm).unwrap());
        assert!(residual(&tm, &inv.inverse) < 1e-14);
    }

    fn homogenize_t(m: &DMat3) -> DMat4 {
        crate::homogenize(m)
    }

    #[test]
    fn rigid_inverse_names_the_failed_check() {
        let mut m = DMat4::IDENTITY;
        m.col_mut(0)[3] = 0.5;
        match rigid_inverse(&m, 1e-9) {
            Err(RigidError::LastRow { error, .. }) => assert_approx_eq!(error, 0.5),
            other => panic!("{other:?}"),
        }
        let shear = crate::from_rows([
            [1.0, 0.25, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        match rigid_inverse(&shear, 1e-9) {
            Err(RigidError::NotOrthonormal { error, .. }) => assert_approx_eq!(error, 0.25),
            other => panic!("{other:?}"),
        }
        let mut nan = DMat4::IDENTITY;
        nan.col_mut(2)[1] = f64::NAN;
        assert!(matches!(
            rigid_inverse(&nan, 1e-9),
            Err(RigidError::NonFinite { row: 1, col: 2, .. })
        ));
    }

    #[test]
    fn general_inverse_of_a_non_rigid_matrix() {
        let m = crate::from_rows([
            [2.0, 1.0, 0.0, 1.0],
            [0.0, 3.0, 1.0, 0.0],
            [1.0, 0.0, 1.0, 2.0],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        let inv = general_inverse(&m).unwrap();
        assert!(residual(&m, &inv) < 1e-12);
        let c = compare_inverses(&m, 1e-9);
        assert!(c.rigid.is_err());
        assert!(c.rigid_residual.is_none());
        let singular = crate::from_rows([
            [1.0, 2.0, 0.0, 0.0],
            [2.0, 4.0, 0.0, 0.0],
            [0.0; 4],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        assert!(matches!(
            general_inverse(&singular),
            Err(InverseError::Singular { .. })
        ));
    }
}
