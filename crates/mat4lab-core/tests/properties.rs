//! Property tests of the tutorial's identities, and cross-checks against glam.

mod common;

use glam::{DMat3, DMat4, DQuat, DVec3, DVec4, EulerRot};
use mat4lab_core::approx::{ApproxEq as _, max_abs_diff3};
use mat4lab_core::basis::{BasisRotation, gram_schmidt};
use mat4lab_core::convert::{
    EulerFrame, EulerOrder, axis_angle_to_matrix, euler_to_matrix, is_rigid, is_rotation,
    matrix_to_axis_angle, matrix_to_euler, matrix_to_quat, quat_to_matrix,
};
use mat4lab_core::export::{ExportFormat, export, import};
use mat4lab_core::homogeneous::world_from_model;
use mat4lab_core::inverse::{general_inverse, residual, rigid_inverse};
use mat4lab_core::multiply::{apply, product};
use mat4lab_core::parse::parse_matrix4;
use mat4lab_core::rodrigues::{RodriguesParts, UnitAxis, rotation};
use mat4lab_core::{assert_approx_eq, from_rows, rows};
use proptest::prelude::*;

fn num() -> impl Strategy<Value = f64> {
    -10.0..10.0f64
}

fn vec3() -> impl Strategy<Value = DVec3> {
    (num(), num(), num()).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn vec4() -> impl Strategy<Value = DVec4> {
    (num(), num(), num(), num()).prop_map(|(x, y, z, w)| DVec4::new(x, y, z, w))
}

fn mat4() -> impl Strategy<Value = DMat4> {
    prop::array::uniform16(num()).prop_map(|a| DMat4::from_cols_array(&a))
}

/// A unit axis from a random direction (not too short to normalize well).
fn axis() -> impl Strategy<Value = DVec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_map(|(x, y, z)| DVec3::new(x, y, z))
        .prop_filter("long enough", |v| v.length() > 0.1)
        .prop_map(|v| v.normalize())
}

fn angle() -> impl Strategy<Value = f64> {
    -7.0..7.0f64
}

fn rot3() -> impl Strategy<Value = DMat3> {
    (axis(), angle()).prop_map(|(u, a)| DMat3::from_mat4(rotation(u, a).unwrap_or(DMat4::NAN)))
}

/// Rotations with angles near 0 and near π, where inverse Rodrigues is hardest.
fn rot3_edge() -> impl Strategy<Value = (DVec3, f64)> {
    let near = prop_oneof![
        (-1e-6..1e-6f64),
        (std::f64::consts::PI - 1e-6..std::f64::consts::PI),
        Just(0.0),
        Just(std::f64::consts::PI),
        (0.0..std::f64::consts::PI),
    ];
    (axis(), near)
}

/// An orthonormal pair from Gram–Schmidt on two random vectors.
fn pair() -> impl Strategy<Value = (DVec3, DVec3)> {
    (axis(), axis()).prop_filter_map("not parallel", |(x, y)| {
        (x.cross(y).length() > 0.1)
            .then(|| gram_schmidt(("x", x), ("y", y)).ok())
            .flatten()
    })
}

fn glam_rot(order: EulerOrder, frame: EulerFrame) -> EulerRot {
    use EulerRot::*;
    let intrinsic = frame == EulerFrame::Intrinsic;
    match (order.name().as_str(), intrinsic) {
        ("XYZ", true) => XYZ,
        ("XZY", true) => XZY,
        ("YXZ", true) => YXZ,
        ("YZX", true) => YZX,
        ("ZXY", true) => ZXY,
        ("ZYX", true) => ZYX,
        ("XYX", true) => XYX,
        ("XZX", true) => XZX,
        ("YXY", true) => YXY,
        ("YZY", true) => YZY,
        ("ZXZ", true) => ZXZ,
        ("ZYZ", true) => ZYZ,
        ("XYZ", false) => XYZEx,
        ("XZY", false) => XZYEx,
        ("YXZ", false) => YXZEx,
        ("YZX", false) => YZXEx,
        ("ZXY", false) => ZXYEx,
        ("ZYX", false) => ZYXEx,
        ("XYX", false) => XYXEx,
        ("XZX", false) => XZXEx,
        ("YXY", false) => YXYEx,
        ("YZY", false) => YZYEx,
        ("ZXZ", false) => ZXZEx,
        _ => ZYZEx,
    }
}

fn order_and_frame() -> impl Strategy<Value = (EulerOrder, EulerFrame)> {
    (
        prop::sample::select(EulerOrder::ALL.to_vec()),
        prop::bool::ANY.prop_map(|b| {
            if b {
                EulerFrame::Intrinsic
            } else {
                EulerFrame::Extrinsic
            }
        }),
    )
}

proptest! {
    #![proptest_config(common::config(256))]

    // Section 1.
    #[test]
    fn associativity(a in mat4(), b in mat4(), c in mat4()) {
        let left = product(&product(&a, &b), &c);
        let right = product(&a, &product(&b, &c));
        // Entries reach 10³·4²; compare relative to that size.
        prop_assert!(left.approx_eq(&right, 1e-12), "{left:?} vs {right:?}");
    }

    #[test]
    fn product_applied_is_applying_twice(m in mat4(), n in mat4(), v in vec4()) {
        prop_assert!(apply(&product(&m, &n), v).approx_eq(&apply(&m, apply(&n, v)), 1e-12));
        prop_assert!(product(&m, &n).approx_eq(&(m * n), 1e-12));
    }

    // Sections 2 and 3.
    #[test]
    fn rigid_inverse_inverts_and_matches_the_general_one(r in rot3(), t in vec3()) {
        let tm = world_from_model(&r, t);
        let rigid = rigid_inverse(&tm, 1e-9).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(residual(&tm, &rigid.inverse) < 1e-12);
        let general = general_inverse(&tm).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(rigid.inverse.approx_eq(&general, 1e-9));
        // Cross-check: glam's inverse.
        prop_assert!(rigid.inverse.approx_eq(&tm.inverse(), 1e-9));
        prop_assert!(is_rigid(&tm, 1e-9));
    }

    #[test]
    fn general_inverse_matches_glam(m in mat4()) {
        if let Ok(inv) = general_inverse(&m) {
            prop_assert!(inv.approx_eq(&m.inverse(), 1e-9));
            // The residual grows with the condition number; these are random 4 × 4s.
            prop_assert!(residual(&m, &inv) < 1e-6 * m.to_cols_array().iter().fold(1.0_f64, |s, x| s.max(x.abs())));
        }
    }

    // Section 4.
    #[test]
    fn basis_rotation_takes_u_to_a_and_v_to_b((u, v) in pair(), (a, b) in pair()) {
        let br = BasisRotation::new(u, v, a, b).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!((br.m * u).approx_eq(&a, 1e-12));
        prop_assert!((br.m * v).approx_eq(&b, 1e-12));
        prop_assert!(is_rotation(&br.m, 1e-9));
    }

    // Section 5 against glam.
    #[test]
    fn rodrigues_matches_glam(u in axis(), a in angle()) {
        let p = RodriguesParts::new(UnitAxis::new(u).map_err(|e| TestCaseError::fail(e.to_string()))?, a)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let reference = DMat3::from_axis_angle(u, a);
        prop_assert!(max_abs_diff3(&p.m, &reference) < 1e-12, "{:?} vs {reference:?}", p.m);
        prop_assert!((p.m * u).approx_eq(&u, 1e-12));
        prop_assert!((p.m.transpose() * p.m).approx_eq(&DMat3::IDENTITY, 1e-12));
        prop_assert!(p.m.determinant().approx_eq(&1.0, 1e-12));
    }

    // Beyond the tutorial: round trips.
    #[test]
    fn axis_angle_round_trip((u, a) in rot3_edge()) {
        let m = axis_angle_to_matrix(u, a).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let aa = matrix_to_axis_angle(&m).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let back = axis_angle_to_matrix(aa.axis, aa.angle_rad).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(max_abs_diff3(&m, &back) < 1e-9, "{m:?} -> {aa:?} -> {back:?}");
        prop_assert!((0.0..=std::f64::consts::PI).contains(&aa.angle_rad));
        // Away from 0 the axis itself comes back (up to sign at exactly π).
        if a > 1e-3 {
            prop_assert!(aa.axis.dot(u).abs() > 1.0 - 1e-9, "{u:?} vs {:?}", aa.axis);
            prop_assert!(aa.angle_rad.approx_eq(&a, 1e-6));
        }
        // Cross-check with glam: same rotation.
        let (gu, ga) = DQuat::from_mat3(&m).to_axis_angle();
        prop_assert!(max_abs_diff3(&DMat3::from_axis_angle(gu, ga), &back) < 1e-6);
    }

    #[test]
    fn quaternion_round_trip_and_glam(r in rot3()) {
        let q = matrix_to_quat(&r).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(q.length().approx_eq(&1.0, 1e-12));
        prop_assert!(max_abs_diff3(&quat_to_matrix(q).map_err(|e| TestCaseError::fail(e.to_string()))?, &r) < 1e-12);
        let g = DQuat::from_mat3(&r);
        prop_assert!((q.dot(g).abs()).approx_eq(&1.0, 1e-9), "{q:?} vs glam {g:?}");
        prop_assert!(max_abs_diff3(&quat_to_matrix(g).map_err(|e| TestCaseError::fail(e.to_string()))?, &DMat3::from_quat(g)) < 1e-12);
    }

    #[test]
    fn euler_round_trip_and_glam((order, frame) in order_and_frame(), a in -3.1..3.1f64, b in -3.1..3.1f64, c in -3.1..3.1f64) {
        let m = euler_to_matrix(order, frame, [a, b, c]).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let g = glam_rot(order, frame);
        prop_assert!(max_abs_diff3(&m, &DMat3::from_euler(g, a, b, c)) < 1e-12, "{} {frame:?}", order.name());
        let angles = matrix_to_euler(&m, order, frame).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let back = euler_to_matrix(order, frame, angles).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(max_abs_diff3(&m, &back) < 1e-9, "{} {frame:?}: {angles:?}", order.name());
        // glam's to_euler gives the same rotation.
        let (ga, gb, gc) = m.to_euler(g);
        prop_assert!(max_abs_diff3(&DMat3::from_euler(g, ga, gb, gc), &m) < 1e-6, "{} {frame:?}", order.name());
    }

    #[test]
    fn euler_in_gimbal_lock((order, frame) in order_and_frame(), a in -3.1..3.1f64, c in -3.1..3.1f64, lock in prop::sample::select(vec![0usize, 1, 2, 3])) {
        let b = if order.0 == order.2 {
            [0.0, std::f64::consts::PI, 1e-9, std::f64::consts::PI - 1e-9][lock]
        } else {
            [std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2 - 1e-9, 1e-9 - std::f64::consts::FRAC_PI_2][lock]
        };
        let m = euler_to_matrix(order, frame, [a, b, c]).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let angles = matrix_to_euler(&m, order, frame).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let back = euler_to_matrix(order, frame, angles).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(max_abs_diff3(&m, &back) < 1e-9, "{} {frame:?}: {angles:?}", order.name());
    }

    // Export and back.
    #[test]
    fn export_then_import_is_exact(entries in prop::array::uniform16(prop_oneof![num(), any::<f64>().prop_filter("finite", |x| x.is_finite())])) {
        let m = DMat4::from_cols_array(&entries);
        for f in ExportFormat::ALL.into_iter().filter(|f| f.importable()) {
            let text = export(&m, f).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let back = import(&text, f).map_err(|e| TestCaseError::fail(format!("{f:?}: {e}\n{text}")))?;
            prop_assert_eq!(back.to_cols_array().map(f64::to_bits), m.to_cols_array().map(f64::to_bits), "{:?}", f);
        }
        for f in [ExportFormat::Rows, ExportFormat::Csv] {
            let text = export(&m, f).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let back = parse_matrix4(&text).map_err(|e| TestCaseError::fail(format!("{f:?}: {e}\n{text}")))?;
            prop_assert_eq!(from_rows(back).to_cols_array().map(f64::to_bits), m.to_cols_array().map(f64::to_bits));
        }
    }
}

#[test]
fn commutativity_fails_for_a_rotation_and_a_translation() {
    // Section 1: MN is N then M; turning then moving is not moving then turning.
    let r = rotation(DVec3::Z, std::f64::consts::FRAC_PI_2).unwrap_or(DMat4::NAN);
    let t = DMat4::from_translation(DVec3::X);
    let (tr, rt) = (product(&t, &r), product(&r, &t));
    assert_approx_eq!(tr.transform_point3(DVec3::ZERO), DVec3::X);
    assert_approx_eq!(rt.transform_point3(DVec3::ZERO), DVec3::Y);
    assert!(!tr.approx_eq(&rt, 1e-3));
}

#[test]
fn rodrigues_special_cases() {
    // Section 5: α = 0 gives I; u = z gives the standard rotation about z.
    for u in [DVec3::X, DVec3::new(1.0, 2.0, 3.0), DVec3::NEG_Y] {
        assert_approx_eq!(rotation(u, 0.0).unwrap_or(DMat4::NAN), DMat4::IDENTITY);
    }
    let a = 0.8_f64;
    let (s, c) = a.sin_cos();
    let rz = rows(&rotation(DVec3::Z, a).unwrap_or(DMat4::NAN));
    assert_approx_eq!(
        rz,
        [
            [c, -s, 0.0, 0.0],
            [s, c, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0]
        ]
    );
    assert!(rotation(DVec3::ZERO, 1.0).is_err());
    assert!(rotation(DVec3::new(f64::NAN, 0.0, 1.0), 1.0).is_err());
    assert!(rotation(DVec3::Z, f64::INFINITY).is_err());
    assert!(rotation(DVec3::splat(1e-13), 1.0).is_err());
}

#[test]
fn inverse_rodrigues_at_exactly_pi_and_zero() {
    for u in [
        DVec3::X,
        DVec3::Y,
        DVec3::Z,
        DVec3::new(1.0, -1.0, 0.5).normalize(),
    ] {
        let m = axis_angle_to_matrix(u, std::f64::consts::PI).unwrap_or(DMat3::NAN);
        let aa = matrix_to_axis_angle(&m).unwrap_or(mat4lab_core::convert::AxisAngle {
            axis: DVec3::NAN,
            angle_rad: f64::NAN,
        });
        assert_approx_eq!(aa.angle_rad, std::f64::consts::PI);
        assert_approx_eq!(aa.axis.dot(u).abs(), 1.0);
    }
    let aa = matrix_to_axis_angle(&DMat3::IDENTITY).unwrap_or(mat4lab_core::convert::AxisAngle {
        axis: DVec3::NAN,
        angle_rad: f64::NAN,
    });
    assert_approx_eq!(aa.angle_rad, 0.0);
    assert!(matrix_to_axis_angle(&DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0))).is_err());
    assert!(matrix_to_quat(&DMat3::from_diagonal(DVec3::splat(2.0))).is_err());
    assert!(matrix_to_euler(&DMat3::ZERO, EulerOrder::ALL[0], EulerFrame::Intrinsic).is_err());
}
