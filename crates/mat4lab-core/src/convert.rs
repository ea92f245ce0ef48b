//! Beyond the tutorial: reading a rotation matrix back as an axis and angle
//! (inverse Rodrigues), as a unit quaternion, and as Euler angles in any of the
//! 12 orders, intrinsic or extrinsic; and the predicates `is_rotation`,
//! `is_rigid` and the determinant.
//!
//! Every conversion *to* a matrix builds it from the tutorial's pieces (Rodrigues
//! for each axis, section 5), and every conversion *from* a matrix first checks
//! that it is a rotation.

use glam::{DMat3, DMat4, DQuat, DVec3};

use crate::inverse::orthonormality_error;
use crate::rodrigues::{AxisAngleError, RodriguesParts, UnitAxis};

/// How far from a rotation a matrix may be for the conversions here: `MᵀM = I`
/// and `det M = 1` within this. Products of a few dozen rotations stay far
/// below it; a typed four-digit matrix does not, and should be re-orthonormalized.
pub const ROTATION_TOL: f64 = 1e-6;

/// Why a conversion refused its input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConvertError {
    /// The matrix is not a rotation: `MᵀM ≠ I` or `det M ≠ 1`.
    #[error(
        "the matrix is not a rotation: Mᵀ M differs from I by {orthonormality_error:e} and det M = {det} (both must be within {tol:e} of I and 1)"
    )]
    NotRotation {
        /// `max |(MᵀM − I)_ij|`.
        orthonormality_error: f64,
        /// `det M`.
        det: f64,
        /// The tolerance.
        tol: f64,
    },
    /// The quaternion is not of length 1.
    #[error("the quaternion has length {length}, not 1 (tolerance {tol:e})")]
    NotUnitQuaternion {
        /// Its length.
        length: f64,
        /// The tolerance.
        tol: f64,
    },
    /// An angle or axis was rejected.
    #[error(transparent)]
    AxisAngle(#[from] AxisAngleError),
}

/// `det M` of a 4 × 4 matrix.
///
/// ```
/// use mat4lab_core::{convert::determinant, DMat4, DVec3};
/// assert_eq!(determinant(&DMat4::from_scale(DVec3::new(2.0, 3.0, 4.0))), 24.0);
/// ```
pub fn determinant(m: &DMat4) -> f64 {
    m.determinant()
}

/// `det M` of a 3 × 3 matrix.
pub fn determinant3(m: &DMat3) -> f64 {
    m.determinant()
}

/// True when `m` is a rotation: `MᵀM = I` and `det M = 1`, within `tol`.
///
/// ```
/// use mat4lab_core::{convert::is_rotation, DMat3, DVec3};
/// assert!(is_rotation(&DMat3::from_rotation_y(2.0), 1e-9));
/// assert!(!is_rotation(&DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0)), 1e-9)); // a mirror
/// ```
pub fn is_rotation(m: &DMat3, tol: f64) -> bool {
    check_rotation(m, tol).is_ok()
}

/// True when `m` is a rotation followed by a translation, `[M t; 0 0 0 1]`
/// with `M` a rotation, within `tol`.
///
/// ```
/// use mat4lab_core::{convert::is_rigid, DMat4, DVec3, DQuat};
/// let m = DMat4::from_rotation_translation(DQuat::from_rotation_x(1.0), DVec3::ONE);
/// assert!(is_rigid(&m, 1e-9));
/// assert!(!is_rigid(&DMat4::from_scale(DVec3::splat(2.0)), 1e-9));
/// ```
pub fn is_rigid(m: &DMat4, tol: f64) -> bool {
    let r = crate::rows(m);
    let last_ok = r[3]
        .iter()
        .zip([0.0, 0.0, 0.0, 1.0])
        .all(|(a, b)| (a - b).abs() <= tol);
    last_ok && m.col(3).is_finite() && is_rotation(&DMat3::from_mat4(*m), tol)
}

/// Checks that `m` is a rotation within `tol`, with the measured errors on failure.
pub fn check_rotation(m: &DMat3, tol: f64) -> Result<(), ConvertError> {
    let orthonormality_error = orthonormality_error(m);
    let det = m.determinant();
    if !(orthonormality_error <= tol) || !((det - 1.0).abs() <= tol) {
        return Err(ConvertError::NotRotation {
            orthonormality_error,
            det,
            tol,
        });
    }
    Ok(())
}

/// A rotation as a unit axis and an angle in `[0, π]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisAngle {
    /// The unit axis `u`. For the identity (angle 0) it is `z`, by convention.
    pub axis: DVec3,
    /// The angle `α` in radians, in `[0, π]`.
    pub angle_rad: f64,
}

/// Inverse Rodrigues: the axis and angle of a rotation matrix, accurate near
/// angle 0 and near π.
///
/// From section 5, `M − Mᵀ = 2 (sin α) U` and `tr M = 1 + 2 cos α`; so
/// `α = atan2(|w|, (tr M − 1)/2)` with `w` the vector of `(M − Mᵀ)/2`. For
/// `α ≤ π/2` the axis is `w/|w|`; past π/2, where `w` shrinks to nothing, the
/// axis comes from the symmetric part `(M + Mᵀ)/2 = cos α I + (1 − cos α) u uᵀ`
/// and its sign from `w`.
///
/// ```
/// use mat4lab_core::convert::matrix_to_axis_angle;
/// use mat4lab_core::rodrigues::rotation;
/// use mat4lab_core::{assert_approx_eq, DMat3, DVec3};
/// let m = DMat3::from_mat4(rotation(DVec3::new(0.0, 3.0, 4.0), 2.0).unwrap());
/// let aa = matrix_to_axis_angle(&m).unwrap();
/// assert_approx_eq!(aa.axis, DVec3::new(0.0, 0.6, 0.8));
/// assert_approx_eq!(aa.angle_rad, 2.0);
/// ```
pub fn matrix_to_axis_angle(m: &DMat3) -> Result<AxisAngle, ConvertError> {
    check_rotation(m, ROTATION_TOL)?;
    let r = crate::rows3(m);
    // Section 5: the antisymmetric part of M is (sin α) U.
    let w = DVec3::new(r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]) * 0.5;
    let cos = ((r[0][0] + r[1][1] + r[2][2]) - 1.0) * 0.5;
    let sin = w.length();
    let angle_rad = sin.atan2(cos);
    if cos >= 0.0 {
        if sin == 0.0 {
            return Ok(AxisAngle {
                axis: DVec3::Z,
                angle_rad: 0.0,
            });
        }
        return Ok(AxisAngle {
            axis: w / sin,
            angle_rad,
        });
    }
    // Section 5: (M + Mᵀ)/2 − cos α I = (1 − cos α) u uᵀ; take its largest column.
    let one_minus_cos = 1.0 - cos;
    let b: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let s = 0.5 * (r[i][j] + r[j][i]) - if i == j { cos } else { 0.0 };
            s / one_minus_cos
        })
    });
    let k = (0..3)
        .max_by(|&i, &j| b[i][i].total_cmp(&b[j][j]))
        .unwrap_or(0);
    let mut axis = DVec3::new(b[0][k], b[1][k], b[2][k]).normalize_or_zero();
    if axis == DVec3::ZERO {
        axis = DVec3::Z;
    }
    if axis.dot(w) < 0.0 {
        axis = -axis;
    }
    Ok(AxisAngle { axis, angle_rad })
}

/// The rotation of an axis and angle (Rodrigues, section 5), as 3 × 3.
pub fn axis_angle_to_matrix(axis: DVec3, angle_rad: f64) -> Result<DMat3, ConvertError> {
    Ok(RodriguesParts::new(UnitAxis::new(axis)?, angle_rad)?.m)
}

/// The unit quaternion of a rotation matrix, with `w ≥ 0` (of the two
/// quaternions `q` and `−q` of every rotation).
///
/// Shepperd's method: start from the largest of `w², x², y², z²` (all read off
/// the diagonal), so nothing is divided by a small number.
///
/// ```
/// use mat4lab_core::convert::{matrix_to_quat, quat_to_matrix};
/// use mat4lab_core::{assert_approx_eq, DMat3};
/// let m = DMat3::from_rotation_z(1.0);
/// let q = matrix_to_quat(&m).unwrap();
/// assert_approx_eq!(q.z, 0.5f64.sin());
/// assert_approx_eq!(quat_to_matrix(q).unwrap(), m);
/// ```
pub fn matrix_to_quat(m: &DMat3) -> Result<DQuat, ConvertError> {
    check_rotation(m, ROTATION_TOL)?;
    let r = crate::rows3(m);
    let tr = r[0][0] + r[1][1] + r[2][2];
    let (w, x, y, z);
    if tr >= r[0][0] && tr >= r[1][1] && tr >= r[2][2] {
        let s = 2.0 * (1.0 + tr).sqrt(); // s = 4w
        w = s / 4.0;
        x = (r[2][1] - r[1][2]) / s;
        y = (r[0][2] - r[2][0]) / s;
        z = (r[1][0] - r[0][1]) / s;
    } else if r[0][0] >= r[1][1] && r[0][0] >= r[2][2] {
        let s = 2.0 * (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt(); // s = 4x
        w = (r[2][1] - r[1][2]) / s;
        x = s / 4.0;
        y = (r[0][1] + r[1][0]) / s;
        z = (r[0][2] + r[2][0]) / s;
    } else if r[1][1] >= r[2][2] {
        let s = 2.0 * (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt(); // s = 4y
        w = (r[0][2] - r[2][0]) / s;
        x = (r[0][1] + r[1][0]) / s;
        y = s / 4.0;
        z = (r[1][2] + r[2][1]) / s;
    } else {
        let s = 2.0 * (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt(); // s = 4z
        w = (r[1][0] - r[0][1]) / s;
        x = (r[0][2] + r[2][0]) / s;
        y = (r[1][2] + r[2][1]) / s;
        z = s / 4.0;
    }
    let q = DQuat::from_xyzw(x, y, z, w).normalize();
    Ok(if q.w < 0.0 { -q } else { q })
}

/// The rotation matrix of a unit quaternion `q = (cos(α/2), sin(α/2) u)`:
/// Rodrigues (section 5) with `sin α = 2 w |v|`, `1 − cos α = 2 |v|²`.
///
/// ```
/// use mat4lab_core::convert::quat_to_matrix;
/// use mat4lab_core::DQuat;
/// assert!(quat_to_matrix(DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0)).is_err());
/// ```
pub fn quat_to_matrix(q: DQuat) -> Result<DMat3, ConvertError> {
    let length = q.length();
    if !(((length - 1.0).abs()) <= ROTATION_TOL) {
        return Err(ConvertError::NotUnitQuaternion {
            length,
            tol: ROTATION_TOL,
        });
    }
    let q = q / length;
    let v = DVec3::new(q.x, q.y, q.z);
    // Section 5 with U built from v (not unit): M = I + 2w V + 2 V², where V = [v]×.
    let big_v = crate::rodrigues::cross_matrix(v);
    Ok(DMat3::IDENTITY + big_v * (2.0 * q.w) + big_v * big_v * 2.0)
}

/// A coordinate axis, for Euler angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// x, index 0.
    X,
    /// y, index 1.
    Y,
    /// z, index 2.
    Z,
}

impl Axis {
    /// Its place in a vector: 0, 1, 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// Its lower-case letter: `'x'`, `'y'`, `'z'`.
    pub fn letter(self) -> char {
        match self {
            Axis::X => 'x',
            Axis::Y => 'y',
            Axis::Z => 'z',
        }
    }

    /// The unit vector of the axis.
    pub fn unit(self) -> DVec3 {
        match self {
            Axis::X => DVec3::X,
            Axis::Y => DVec3::Y,
            Axis::Z => DVec3::Z,
        }
    }
}

/// Whether Euler angles turn about the moving (body) axes or the fixed (world) axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EulerFrame {
    /// About the moving axes: order `XYZ` with angles `(a, b, c)` is
    /// `M = Rx(a) Ry(b) Rz(c)` (glam's `EulerRot::XYZ`).
    Intrinsic,
    /// About the fixed axes, in time order: `XYZ` is first x by `a`, then y by
    /// `b`, then z by `c`: `M = Rz(c) Ry(b) Rx(a)` (glam's `EulerRot::XYZEx`).
    Extrinsic,
}

/// An order of three axes: six Tait–Bryan (`XYZ`, all different) and six
/// proper Euler (`ZXZ`, first = last) orders.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct EulerOrder(pub Axis, pub Axis, pub Axis);

impl EulerOrder {
    /// All 12 orders: the six Tait–Bryan, then the six proper Euler.
    pub const ALL: [EulerOrder; 12] = {
        use Axis::*;
        [
            EulerOrder(X, Y, Z),
            EulerOrder(X, Z, Y),
            EulerOrder(Y, X, Z),
            EulerOrder(Y, Z, X),
            EulerOrder(Z, X, Y),
            EulerOrder(Z, Y, X),
            EulerOrder(X, Y, X),
            EulerOrder(X, Z, X),
            EulerOrder(Y, X, Y),
            EulerOrder(Y, Z, Y),
            EulerOrder(Z, X, Z),
            EulerOrder(Z, Y, Z),
        ]
    };

    /// The name, such as `"ZYX"`.
    pub fn name(self) -> String {
        [self.0, self.1, self.2]
            .iter()
            .map(|a| a.letter().to_ascii_uppercase())
            .collect()
    }

    /// Parses a name such as `"zyx"` or `"ZXZ"`; `None` for anything that is
    /// not one of the 12 orders.
    ///
    /// ```
    /// use mat4lab_core::convert::{EulerOrder, Axis};
    /// assert_eq!(EulerOrder::from_name("zyx"), Some(EulerOrder(Axis::Z, Axis::Y, Axis::X)));
    /// assert_eq!(EulerOrder::from_name("XXY"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        let upper = name.trim().to_uppercase();
        Self::ALL.into_iter().find(|o| o.name() == upper)
    }

    fn is_proper(self) -> bool {
        self.0 == self.2
    }
}

/// Rotation about a coordinate axis by Rodrigues' formula (section 5).
pub fn axis_rotation(axis: Axis, angle_rad: f64) -> DMat3 {
    let u = crate::rodrigues::cross_matrix(axis.unit());
    let (s, c) = angle_rad.sin_cos();
    DMat3::IDENTITY + u * s + u * u * (1.0 - c)
}

/// The rotation of Euler angles `(a, b, c)` in `order` and `frame`.
///
/// ```
/// use mat4lab_core::convert::{euler_to_matrix, EulerOrder, EulerFrame};
/// use mat4lab_core::{assert_approx_eq, DMat3};
/// let zyx = EulerOrder::from_name("ZYX").unwrap();
/// let m = euler_to_matrix(zyx, EulerFrame::Intrinsic, [0.1, 0.2, 0.3]).unwrap();
/// assert_approx_eq!(m, DMat3::from_rotation_z(0.1) * DMat3::from_rotation_y(0.2) * DMat3::from_rotation_x(0.3));
/// ```
pub fn euler_to_matrix(
    order: EulerOrder,
    frame: EulerFrame,
    angles_rad: [f64; 3],
) -> Result<DMat3, ConvertError> {
    if let Some(bad) = angles_rad.iter().find(|a| !a.is_finite()) {
        return Err(AxisAngleError::NonFiniteAngle(*bad).into());
    }
    let [a, b, c] = angles_rad;
    let (r0, r1, r2) = (
        axis_rotation(order.0, a),
        axis_rotation(order.1, b),
        axis_rotation(order.2, c),
    );
    Ok(match frame {
        // Moving axes: the first turn is outermost.
        EulerFrame::Intrinsic => r0 * r1 * r2,
        // Fixed axes in time order: the last turn is outermost (MN is N, then M).
        EulerFrame::Extrinsic => r2 * r1 * r0,
    })
}

/// Euler angles `(a, b, c)` of a rotation in `order` and `frame`, such that
/// [`euler_to_matrix`] gives the matrix back.
///
/// The middle angle is in `[−π/2, π/2]` (Tait–Bryan) or `[0, π]` (proper;
/// `[−π, 0]` for the odd orders XZX, YXY, ZYZ). In gimbal lock only the sum or
/// difference of the outer angles is defined; the first is chosen so that the
/// matrix still round-trips.
///
/// ```
/// use mat4lab_core::convert::{matrix_to_euler, euler_to_matrix, EulerOrder, EulerFrame};
/// use mat4lab_core::{assert_approx_eq, DMat3};
/// let m = DMat3::from_rotation_x(0.5) * DMat3::from_rotation_y(-0.25);
/// let xyz = EulerOrder::from_name("XYZ").unwrap();
/// let angles = matrix_to_euler(&m, xyz, EulerFrame::Intrinsic).unwrap();
/// assert_approx_eq!(angles[0], 0.5);
/// assert_approx_eq!(angles[1], -0.25);
/// assert_approx_eq!(angles[2], 0.0);
/// ```
pub fn matrix_to_euler(
    m: &DMat3,
    order: EulerOrder,
    frame: EulerFrame,
) -> Result<[f64; 3], ConvertError> {
    check_rotation(m, ROTATION_TOL)?;
    // Extrinsic (i, j, k) by (a, b, c) is intrinsic (k, j, i) by (c, b, a).
    if frame == EulerFrame::Extrinsic {
        let reversed = EulerOrder(order.2, order.1, order.0);
        let [c, b, a] = intrinsic_angles(m, reversed);
        return Ok([a, b, c]);
    }
    Ok(intrinsic_angles(m, order))
}

/// Intrinsic angles for any order, by relabeling the axes to `XYZ` or `XYX`.
///
/// With `Q = [e_i e_j e_k]` (the order's axes, `k` the remaining one for a proper
/// order) and `s = det Q = ±1`, `Qᵀ R_i(θ) Q = R_x(sθ)` and likewise for `j`, `k`;
/// so `Qᵀ M Q` is an `XYZ` (or `XYX`) rotation by `s·(a, b, c)`.
fn intrinsic_angles(m: &DMat3, order: EulerOrder) -> [f64; 3] {
    let (i, j) = (order.0.index(), order.1.index());
    let k = 3 - i - j;
    let cols = [i, j, k].map(|n| [Axis::X, Axis::Y, Axis::Z][n].unit());
    let q = DMat3::from_cols(cols[0], cols[1], cols[2]);
    let s = q.determinant().signum();
    let relabeled = crate::rows3(&(q.transpose() * *m * q));
    let [a, b, c] = if order.is_proper() {
        xyx_angles(&relabeled)
    } else {
        xyz_angles(&relabeled)
    };
    [s * a, s * b, s * c]
}

/// `M = Rx(a) Ry(b) Rz(c)`: `a` from `M_12, M_22`, then `b, c` from `Rx(a)ᵀ M`,
/// which stays accurate in gimbal lock (after M. Day, "Extracting Euler angles
/// from a rotation matrix").
fn xyz_angles(r: &[[f64; 3]; 3]) -> [f64; 3] {
    // Row 1 and 2, column 2 of Rx(a) Ry(b) Rz(c) are −sin a cos b and cos a cos b.
    let a = if r[1][2].hypot(r[2][2]) > 1e-12 {
        (-r[1][2]).atan2(r[2][2])
    } else {
        0.0
    };
    // N = Rx(a)ᵀ M = Ry(b) Rz(c): N_02 = sin b, N_22 = cos b, N_10 = sin c, N_11 = cos c.
    let n = crate::rows3(&(axis_rotation(Axis::X, a).transpose() * from_rows3(r)));
    let b = n[0][2].atan2(n[2][2]);
    let c = n[1][0].atan2(n[1][1]);
    [a, b, c]
}

/// `M = Rx(a) Ry(b) Rx(c)`: `a` from `M_10, M_20`, then `b, c` from `Rx(a)ᵀ M`.
fn xyx_angles(r: &[[f64; 3]; 3]) -> [f64; 3] {
    // Column 0 of Rx(a) Ry(b) Rx(c) is (cos b, sin a sin b, −cos a sin b).
    let a = if r[1][0].hypot(r[2][0]) > 1e-12 {
        r[1][0].atan2(-r[2][0])
    } else {
        0.0
    };
    // N = Ry(b) Rx(c): N_00 = cos b, N_20 = −sin b, N_11 = cos c, N_12 = −sin c.
    let n = crate::rows3(&(axis_rotation(Axis::X, a).transpose() * from_rows3(r)));
    let b = (-n[2][0]).atan2(n[0][0]);
    let c = (-n[1][2]).atan2(n[1][1]);
    [a, b, c]
}

fn from_rows3(r: &[[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array_2d(&std::array::from_fn(|j| std::array::from_fn(|i| r[i][j])))
}
