//! Tutorial section 2: homogeneous coordinates, translation `T(t)` and the
//! composite `T M` with its block form `[M t; 0 1]`.

use glam::{DMat3, DMat4, DVec3, DVec4};

use crate::homogenize;

/// A point: `v` with `w = 1` appended (tutorial section 2). Translations move it.
///
/// ```
/// use mat4lab_core::homogeneous::{point, translation};
/// use glam::DVec3;
/// let p = point(DVec3::new(1.0, 2.0, 3.0));
/// assert_eq!(translation(DVec3::X) * p, glam::DVec4::new(2.0, 2.0, 3.0, 1.0));
/// ```
pub fn point(v: DVec3) -> DVec4 {
    v.extend(1.0)
}

/// A direction: `v` with `w = 0` appended. Translations leave it unchanged,
/// because the last column of `T` meets the 0.
///
/// ```
/// use mat4lab_core::homogeneous::{direction, translation};
/// use glam::DVec3;
/// let d = direction(DVec3::Z);
/// assert_eq!(translation(DVec3::new(5.0, 6.0, 7.0)) * d, d);
/// ```
pub fn direction(v: DVec3) -> DVec4 {
    v.extend(0.0)
}

/// The translation matrix `T` of tutorial section 2: the identity with `t` in
/// the last column (`T_03 = t_0`, `T_13 = t_1`, `T_23 = t_2`).
///
/// ```
/// use mat4lab_core::{entry, homogeneous::translation};
/// let t = translation(glam::DVec3::new(1.0, 2.0, 3.0));
/// assert_eq!(entry(&t, 2, 3), Some(3.0));
/// ```
pub fn translation(t: DVec3) -> DMat4 {
    DMat4::from_cols(DVec4::X, DVec4::Y, DVec4::Z, point(t))
}

/// The composite "M, then translate by t": `T M` (tutorial section 2), which is
/// `[M t; 0 1]`: `M` in the upper-left block, `t` in the last column.
///
/// ```
/// use mat4lab_core::{homogeneous::{world_from_model, translation}, homogenize, DMat3, DVec3};
/// let m = DMat3::from_rotation_z(0.5);
/// let t = DVec3::new(1.0, 2.0, 3.0);
/// assert_eq!(world_from_model(&m, t), translation(t) * homogenize(&m));
/// ```
pub fn world_from_model(m: &DMat3, t: DVec3) -> DMat4 {
    // Section 2: T M = [M t; 0 1], filled in directly (no rounding from a product).
    DMat4::from_cols(
        direction(m.col(0)),
        direction(m.col(1)),
        direction(m.col(2)),
        point(t),
    )
}

/// Same as [`world_from_model`], named after the tutorial's `T M`.
pub fn t_times_m(t: DVec3, m: &DMat3) -> DMat4 {
    world_from_model(m, t)
}

/// The block form `[M t; r s]` of a 4 × 4 matrix (tutorial section 2): the
/// upper-left 3 × 3 block, the last column's top three entries and the last row.
///
/// For a `T M` the last row is `0 0 0 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockForm {
    /// The upper-left 3 × 3 block `M`.
    pub m: DMat3,
    /// The top three entries of the last column, `t`.
    pub t: DVec3,
    /// The last row `M_30 M_31 M_32 M_33`.
    pub last_row: [f64; 4],
}

impl BlockForm {
    /// Splits `m` into its blocks.
    ///
    /// ```
    /// use mat4lab_core::homogeneous::{BlockForm, world_from_model};
    /// use glam::{DMat3, DVec3};
    /// let b = BlockForm::of(&world_from_model(&DMat3::IDENTITY, DVec3::new(1.0, 2.0, 3.0)));
    /// assert_eq!(b.t, DVec3::new(1.0, 2.0, 3.0));
    /// assert_eq!(b.last_row, [0.0, 0.0, 0.0, 1.0]);
    /// assert!(b.is_homogeneous_affine());
    /// ```
    pub fn of(m: &DMat4) -> Self {
        let r = crate::rows(m);
        Self {
            m: DMat3::from_mat4(*m),
            t: m.col(3).truncate(),
            last_row: r[3],
        }
    }

    /// True when the last row is exactly `0 0 0 1`, as for every `T M`.
    #[allow(clippy::float_cmp)] // Exact on purpose: a T M has these exact entries.
    pub fn is_homogeneous_affine(&self) -> bool {
        self.last_row == [0.0, 0.0, 0.0, 1.0]
    }

    /// Reassembles the 4 × 4 matrix.
    pub fn to_mat4(&self) -> DMat4 {
        let mut out = homogenize(&self.m);
        out.w_axis = point(self.t);
        for (j, value) in self.last_row.iter().enumerate() {
            out.col_mut(j)[3] = *value;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{assert_approx_eq, entry};

    #[test]
    fn points_move_and_directions_do_not() {
        let t = translation(DVec3::new(1.0, -2.0, 3.0));
        assert_approx_eq!(t * point(DVec3::ZERO), DVec4::new(1.0, -2.0, 3.0, 1.0));
        assert_approx_eq!(t * direction(DVec3::ONE), direction(DVec3::ONE));
    }

    #[test]
    fn tm_is_the_block_form() {
        let m = DMat3::from_cols_array(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        let t = DVec3::new(-1.0, 0.5, 2.0);
        let tm = world_from_model(&m, t);
        assert_approx_eq!(tm, translation(t) * homogenize(&m));
        assert_approx_eq!(t_times_m(t, &m), tm);
        let b = BlockForm::of(&tm);
        assert_approx_eq!(b.m, m);
        assert_approx_eq!(b.t, t);
        assert!(b.is_homogeneous_affine());
        assert_approx_eq!(b.to_mat4(), tm);
        // The homogenized M has zeros in the last row and column, and a 1 in the corner.
        let h = homogenize(&m);
        for k in 0..3 {
            assert_eq!(entry(&h, 3, k), Some(0.0));
            assert_eq!(entry(&h, k, 3), Some(0.0));
        }
        assert_eq!(entry(&h, 3, 3), Some(1.0));
    }
}
