//! Tutorial section 1: `M v`, `M N`, and the four products behind every entry.
//!
//! The UI expands an output entry into the sum it comes from; these functions
//! return those products so the expansion and the result have one source.

use glam::{DMat4, DVec4};

use crate::entry;

/// The 4 × 4 identity `I` (tutorial section 1): `I v = v` and `I M = M = M I`.
///
/// ```
/// use mat4lab_core::multiply::{identity, apply};
/// let v = glam::DVec4::new(1.0, 2.0, 3.0, 1.0);
/// assert_eq!(apply(&identity(), v), v);
/// ```
pub fn identity() -> DMat4 {
    DMat4::IDENTITY
}

/// `M v` (tutorial section 1): entry `i` is `M_i0 v_0 + M_i1 v_1 + M_i2 v_2 + M_i3 v_3`.
///
/// ```
/// use mat4lab_core::{from_rows, multiply::apply};
/// let m = from_rows([[1.0, 0.0, 0.0, 5.0], [0.0, 2.0, 0.0, 0.0], [0.0, 0.0, 3.0, 0.0], [0.0, 0.0, 0.0, 1.0]]);
/// let v = glam::DVec4::new(1.0, 1.0, 1.0, 1.0);
/// assert_eq!(apply(&m, v), glam::DVec4::new(6.0, 2.0, 3.0, 1.0));
/// ```
pub fn apply(m: &DMat4, v: DVec4) -> DVec4 {
    // Section 1: written out as the tutorial's sums rather than glam's `*`, so the
    // result is exactly the sum of the products `mv_products` shows.
    DVec4::from_array(std::array::from_fn(|i| mv_products(m, v, i).iter().sum()))
}

/// The four products `M_i0 v_0, M_i1 v_1, M_i2 v_2, M_i3 v_3` whose sum is entry
/// `i` of `M v` (tutorial section 1). Rows out of range give zeros.
///
/// ```
/// use mat4lab_core::{from_rows, multiply::mv_products};
/// let m = from_rows([[1.0, 2.0, 3.0, 4.0], [0.0; 4], [0.0; 4], [0.0; 4]]);
/// let v = glam::DVec4::new(1.0, 10.0, 100.0, 1000.0);
/// assert_eq!(mv_products(&m, v, 0), [1.0, 20.0, 300.0, 4000.0]);
/// ```
pub fn mv_products(m: &DMat4, v: DVec4, i: usize) -> [f64; 4] {
    std::array::from_fn(|k| entry(m, i, k).unwrap_or(0.0) * v[k])
}

/// `M N` (tutorial section 1): `(MN)_ij = Σ_k M_ik N_kj`; the transform "N, then M".
///
/// ```
/// use mat4lab_core::{multiply::product, DMat4, DVec3};
/// let t = DMat4::from_translation(DVec3::X);
/// let s = DMat4::from_scale(DVec3::splat(2.0));
/// // Scale, then translate: the origin goes to x = 1.
/// assert_eq!(product(&t, &s).transform_point3(DVec3::ZERO), DVec3::X);
/// ```
pub fn product(m: &DMat4, n: &DMat4) -> DMat4 {
    // Section 1: column j of MN is M times column j of N.
    DMat4::from_cols(
        product_column(m, n, 0),
        product_column(m, n, 1),
        product_column(m, n, 2),
        product_column(m, n, 3),
    )
}

/// The four products `M_i0 N_0j, …, M_i3 N_3j` whose sum is `(MN)_ij`
/// (tutorial section 1). Indices out of range give zeros.
///
/// ```
/// use mat4lab_core::{from_rows, multiply::mn_products};
/// let m = from_rows([[1.0, 2.0, 3.0, 4.0], [0.0; 4], [0.0; 4], [0.0; 4]]);
/// let n = from_rows([[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]]);
/// assert_eq!(mn_products(&m, &n, 0, 0), [1.0, 2.0, 3.0, 4.0]);
/// ```
pub fn mn_products(m: &DMat4, n: &DMat4, i: usize, j: usize) -> [f64; 4] {
    std::array::from_fn(|k| entry(m, i, k).unwrap_or(0.0) * entry(n, k, j).unwrap_or(0.0))
}

/// Column `j` of `M N`, computed as `M` times column `j` of `N` (tutorial
/// section 1). A column out of range gives zeros.
///
/// ```
/// use mat4lab_core::{multiply::{product, product_column}, DMat4, DVec3};
/// let m = DMat4::from_rotation_z(0.3);
/// let n = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0));
/// assert_eq!(product_column(&m, &n, 3), product(&m, &n).col(3));
/// ```
pub fn product_column(m: &DMat4, n: &DMat4, j: usize) -> DVec4 {
    if j > 3 {
        return DVec4::ZERO;
    }
    apply(m, n.col(j))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{assert_approx_eq, from_rows};

    fn sample_m() -> DMat4 {
        from_rows([
            [1.0, 2.0, 3.0, 4.0],
            [5.0, 6.0, 7.0, 8.0],
            [9.0, 10.0, 11.0, 12.0],
            [13.0, 14.0, 15.0, 16.0],
        ])
    }

    #[test]
    fn mv_matches_the_written_sum() {
        let m = sample_m();
        let v = DVec4::new(1.0, -1.0, 2.0, 0.5);
        let mv = apply(&m, v);
        // Row 1: 5·1 + 6·(−1) + 7·2 + 8·0.5 = 17.
        assert_approx_eq!(mv.y, 17.0);
        assert_approx_eq!(mv, m * v);
        assert_approx_eq!(mv_products(&m, v, 1), [5.0, -6.0, 14.0, 4.0]);
        assert_approx_eq!(mv_products(&m, v, 7), [0.0; 4]);
    }

    #[test]
    fn mn_entries_and_columns() {
        let m = sample_m();
        let n = m.transpose();
        let mn = product(&m, &n);
        assert_approx_eq!(mn, m * n);
        for i in 0..4 {
            for j in 0..4 {
                let sum: f64 = mn_products(&m, &n, i, j).iter().sum();
                assert_approx_eq!(sum, entry(&mn, i, j).unwrap_or(f64::NAN));
            }
        }
        for j in 0..4 {
            assert_approx_eq!(product_column(&m, &n, j), mn.col(j));
        }
        assert_eq!(product_column(&m, &n, 4), DVec4::ZERO);
    }

    #[test]
    fn identity_is_neutral() {
        let m = sample_m();
        assert_approx_eq!(product(&identity(), &m), m);
        assert_approx_eq!(product(&m, &identity()), m);
    }

    #[test]
    fn not_commutative() {
        // Section 1: a rotation then a translation is not a translation then a rotation.
        let r = DMat4::from_rotation_z(std::f64::consts::FRAC_PI_2);
        let t = DMat4::from_translation(glam::DVec3::X);
        let (tr, rt) = (product(&t, &r), product(&r, &t));
        assert!(!crate::approx::ApproxEq::approx_eq(&tr, &rt, 1e-6));
    }
}
