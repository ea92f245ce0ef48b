//! Rotation forms (#32): the 24 Euler conventions by their SciPy names,
//! gimbal lock, `rotation()`'s forms, and the `quaternion`, `euler_order` and
//! `euler` options.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers: a failed unwrap is a failed test, with its message"
)]

use glam::{DMat3, DMat4, DQuat, DVec3};
use mat4lab_core::approx::{ApproxEq as _, max_abs_diff3, max_abs_diff4};
use mat4lab_core::convert::{Axis, axis_rotation};
use mat4lab_core::lessons::euler::{gimbal, locked_pair};
use mat4lab_core::options::Options;
use mat4lab_core::options::table::EULER_ORDERS;
use mat4lab_core::rotation::{
    EulerConvention, GIMBAL_LOCK_TOL_DEG, NotRotation, rotation_forms, unit_quaternion,
};
use mat4lab_core::{assert_approx_eq, homogenize};
use proptest::prelude::*;
use serde_json::json;

fn convention() -> impl Strategy<Value = EulerConvention> {
    prop::sample::select(EulerConvention::all().to_vec())
}

fn rotation_of(axis: Axis, angle: f64) -> DMat3 {
    axis_rotation(axis, angle)
}

#[test]
fn the_24_names_are_scipys_and_round_trip() {
    let names: Vec<String> = EulerConvention::all().iter().map(|c| c.name()).collect();
    assert_eq!(
        names, EULER_ORDERS,
        "the option's choices are the 24 conventions"
    );
    for name in EULER_ORDERS {
        assert_eq!(EulerConvention::parse(name).unwrap().name(), *name);
    }
    // Upper case: about the moving axes, XYZ = Rx Ry Rz.
    let (a, b, c) = (0.3, -0.7, 1.1);
    let xyz = EulerConvention::parse("XYZ").unwrap();
    let m = xyz.to_matrix([a, b, c]).unwrap();
    let want = rotation_of(Axis::X, a) * rotation_of(Axis::Y, b) * rotation_of(Axis::Z, c);
    assert!(m.approx_eq(&want, 1e-12));
    // Lower case: about the fixed axes, xyz = Rz Ry Rx.
    let m = EulerConvention::parse("xyz")
        .unwrap()
        .to_matrix([a, b, c])
        .unwrap();
    let want = rotation_of(Axis::Z, c) * rotation_of(Axis::Y, b) * rotation_of(Axis::X, a);
    assert!(m.approx_eq(&want, 1e-12));
    // The default is aerospace's yaw, pitch, roll.
    assert_eq!(EulerConvention::default().name(), "ZYX");
    assert_eq!(Options::default().euler_order.name(), "ZYX");
}

#[test]
fn bad_orders_are_named() {
    for (bad, needle) in [
        ("XYZZ", "is not an Euler order"),
        ("XXY", "twice in a row"),
        ("xxy", "twice in a row"),
        ("XyZ", "mixes cases"),
        ("", "is not an Euler order"),
        ("ABC", "is not an Euler order"),
    ] {
        let e = EulerConvention::parse(bad).unwrap_err();
        assert!(e.contains(needle), "{bad:?}: {e}");
    }
}

proptest! {
    #[test]
    fn every_convention_round_trips_away_from_the_lock(
        conv in convention(), a in -3.1..3.1f64, b in -3.1..3.1f64, c in -3.1..3.1f64,
    ) {
        prop_assume!(!conv.is_locked(b));
        let m = conv.to_matrix([a, b, c]).unwrap();
        let angles = conv.angles(&m).unwrap();
        let back = conv.to_matrix(angles).unwrap();
        prop_assert!(max_abs_diff3(&back, &m) <= 1e-9, "{}", conv.name());
        let forms = rotation_forms(&homogenize(&m), conv).unwrap();
        prop_assert!(forms.round_trip_residual <= 1e-9);
        prop_assert_eq!(forms.gimbal_lock, conv.is_locked(forms.euler_rad[1]));
    }

    #[test]
    fn at_the_lock_the_matrix_is_still_rebuilt(
        conv in convention(), a in -3.1..3.1f64, c in -3.1..3.1f64, which in 0usize..2,
        off_deg in -0.4..0.4f64,
    ) {
        // Tait–Bryan locks at ±90°, proper Euler at 0° and 180°.
        let base = match (conv.is_proper(), which) {
            (false, 0) => 90.0,
            (false, _) => -90.0,
            (true, 0) => 0.0,
            (true, _) => 180.0,
        };
        let b = (base + off_deg).to_radians();
        prop_assert!(conv.is_locked(b), "{} at {}°", conv.name(), base + off_deg);
        let m = conv.to_matrix([a, b, c]).unwrap();
        let forms = rotation_forms(&homogenize(&m), conv).unwrap();
        prop_assert!(forms.gimbal_lock, "{}", conv.name());
        let back = conv.to_matrix(forms.euler_rad).unwrap();
        prop_assert!(max_abs_diff3(&back, &m) <= 1e-9, "{}: {}", conv.name(), max_abs_diff3(&back, &m));
    }

    #[test]
    fn the_forms_agree_with_each_other_and_with_glam(
        axis in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), angle in -6.0..6.0f64,
        t in (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64),
    ) {
        let axis = DVec3::new(axis.0, axis.1, axis.2);
        prop_assume!(axis.length() > 0.1);
        let m4 = DMat4::from_rotation_translation(DQuat::from_axis_angle(axis.normalize(), angle), DVec3::new(t.0, t.1, t.2));
        let forms = rotation_forms(&m4, EulerConvention::default()).unwrap();
        prop_assert!((forms.axis.length() - 1.0).abs() <= 1e-12);
        prop_assert!((0.0..=std::f64::consts::PI).contains(&forms.angle_rad));
        prop_assert!(forms.quaternion.w >= 0.0);
        prop_assert!((forms.quaternion.length() - 1.0).abs() <= 1e-12);
        // glam's quaternion of the block is ours or its negative.
        let g = DQuat::from_mat3(&DMat3::from_mat4(m4));
        let g = if g.w < 0.0 { -g } else { g };
        prop_assert!(g.abs_diff_eq(forms.quaternion, 1e-9), "{g:?} vs {:?}", forms.quaternion);
        // The quaternion's axis and angle are the axis-angle form's.
        let (g_axis, g_angle) = forms.quaternion.to_axis_angle();
        if forms.angle_rad > 1e-6 {
            prop_assert!((g_angle - forms.angle_rad).abs() <= 1e-9);
            prop_assert!(g_axis.abs_diff_eq(forms.axis, 1e-6));
        }
        // ZYX intrinsic is glam's EulerRot::ZYX.
        let (ga, gb, gc) = DMat3::from_mat4(m4).to_euler(glam::EulerRot::ZYX);
        let ours = DMat3::from_euler(glam::EulerRot::ZYX, forms.euler_rad[0], forms.euler_rad[1], forms.euler_rad[2]);
        prop_assert!(max_abs_diff3(&ours, &DMat3::from_euler(glam::EulerRot::ZYX, ga, gb, gc)) <= 1e-6);
        prop_assert!(forms.round_trip_residual <= 1e-9);
    }
}

#[test]
fn the_lock_tolerance_is_half_a_degree() {
    const { assert!(GIMBAL_LOCK_TOL_DEG <= 0.5) };
    let zyx = EulerConvention::default();
    assert!(zyx.is_locked(90f64.to_radians()));
    assert!(zyx.is_locked(89.6f64.to_radians()));
    assert!(zyx.is_locked((-90.4f64).to_radians()));
    assert!(
        zyx.is_locked(450f64.to_radians()),
        "a full turn more is the same angle"
    );
    assert!(!zyx.is_locked(89.4f64.to_radians()));
    assert!(!zyx.is_locked(0.0));
    let zxz = EulerConvention::parse("ZXZ").unwrap();
    assert!(zxz.is_locked(0.0) && zxz.is_locked(std::f64::consts::PI));
    assert!(zxz.is_locked(0.3f64.to_radians()) && !zxz.is_locked(0.6f64.to_radians()));
    assert!(!zxz.is_locked(std::f64::consts::FRAC_PI_2));
}

#[test]
fn a_block_that_is_no_rotation_says_what_it_does() {
    let conv = EulerConvention::default();
    let cases: [(DMat4, &str); 5] = [
        (DMat4::from_scale(DVec3::new(2.0, 2.0, 2.0)), "scales"),
        (
            DMat4::from_cols_array(&[
                1.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
            ]),
            "shears",
        ),
        (DMat4::from_scale(DVec3::new(1.0, 1.0, -1.0)), "mirrors"),
        (DMat4::from_scale(DVec3::new(1.0, 1.0, 0.0)), "flattens"),
        (
            DMat4::from_scale(DVec3::new(f64::NAN, 1.0, 1.0)),
            "not a finite number",
        ),
    ];
    for (m, needle) in cases {
        let e = rotation_forms(&m, conv).unwrap_err();
        assert!(e.to_string().contains(needle), "{e}");
    }
    // A shear whose columns keep length 1 is still a shear, not a scale.
    let (c, s) = (0.8f64, 0.6f64);
    let shear = DMat4::from_cols_array(&[
        1.0, 0.0, 0.0, 0.0, c, s, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    assert!(matches!(
        rotation_forms(&shear, conv),
        Err(NotRotation::Shear { pair: (0, 1), .. })
    ));
    // The multiply lesson at M = N = I is a rotation (the identity); with a scale it is not.
    let mut o = Options::default();
    o.set("lesson", &json!("multiply")).unwrap();
    assert!(o.rotation_forms().unwrap().is_ok());
    o.set("m", &json!("2 0 0 0; 0 2 0 0; 0 0 2 0; 0 0 0 1"))
        .unwrap();
    assert!(matches!(
        o.rotation_forms(),
        Some(Err(NotRotation::Scale { .. }))
    ));
}

#[test]
fn a_quaternion_sets_the_lessons_own_inputs() {
    // 60° about z, w first.
    let half = 30f64.to_radians();
    let wxyz = [half.cos(), 0.0, 0.0, half.sin()];
    let mut o = Options::default();
    o.set("quaternion", &json!(wxyz)).unwrap();
    assert_approx_eq!(o.angle_rad, 60f64.to_radians());
    assert_approx_eq!(o.axis, DVec3::Z);
    let state = o.to_json();
    assert!(
        state.get("quaternion").is_none(),
        "state() reports the axis and angle: {state}"
    );
    // Not normalized: the same rotation.
    let mut scaled = Options::default();
    scaled
        .set("quaternion", &json!(wxyz.map(|v| v * 3.0)))
        .unwrap();
    assert_approx_eq!(scaled.angle_rad, o.angle_rad);
    // The Euler lesson: the same rotation's angles in its order, whichever comes first.
    let mut e = Options::default();
    e.set_all([
        ("quaternion", &json!("0.9 0.1 0.3 -0.2")),
        ("euler_order", &json!("zxz")),
        ("lesson", &json!("euler")),
    ])
    .unwrap();
    let (q, normalized) = unit_quaternion([0.9, 0.1, 0.3, -0.2]).unwrap();
    assert!(normalized);
    let want = homogenize(&DMat3::from_quat(q));
    assert!(max_abs_diff4(&e.result().unwrap(), &want) <= 1e-9);
    assert_eq!(e.euler_order.name(), "zxz");
    // Zero and non-finite quaternions change nothing.
    let was = o.clone();
    assert!(o.set("quaternion", &json!([0, 0, 0, 0])).is_err());
    assert!(unit_quaternion([1.0, f64::INFINITY, 0.0, 0.0]).is_err());
    assert_eq!(o, was);
}

#[test]
fn the_euler_lesson_keeps_its_angles_when_the_order_changes() {
    let mut o = Options::default();
    o.set_all([
        ("lesson", &json!("euler")),
        ("euler", &json!("30deg 45deg 60deg")),
    ])
    .unwrap();
    let angles = o.euler_rad;
    assert_approx_eq!(angles, [30f64, 45.0, 60.0].map(f64::to_radians));
    o.set("euler_order", &json!("XYZ")).unwrap();
    assert_approx_eq!(o.euler_rad, angles, 0.0);
    let want = rotation_of(Axis::X, angles[0])
        * rotation_of(Axis::Y, angles[1])
        * rotation_of(Axis::Z, angles[2]);
    assert!(max_abs_diff4(&o.result().unwrap(), &homogenize(&want)) <= 1e-12);
    // A list of angle texts works too; state() writes radians back exactly.
    o.set("euler", &json!(["pi/6", 0.5, "10°"])).unwrap();
    let state = o.to_json();
    let again = Options::from_json(&state.to_string()).unwrap();
    assert_eq!(again, o);
}

#[test]
fn in_gimbal_lock_the_outer_and_inner_rings_share_an_axis() {
    for conv in EulerConvention::all() {
        let middle = if conv.is_proper() {
            0.0
        } else {
            90f64.to_radians()
        };
        let angles = [0.4, middle, -0.9];
        let g = gimbal(conv, angles);
        assert!(g.locked, "{}", conv.name());
        let axis = |k: usize| {
            g.rings[k]
                .world_from_ring
                .transform_vector3(g.rings[k].axis.unit())
        };
        assert!(
            axis(0).cross(axis(2)).length() <= 1e-12,
            "{}: the outer and inner axes are parallel",
            conv.name()
        );
        // The inner ring carries the model: its frame is the lesson's matrix.
        let m = conv.to_matrix(angles).unwrap();
        assert!(max_abs_diff4(&g.rings[2].world_from_ring, &homogenize(&m)) <= 1e-12);
        // What the lock leaves: moving the outer angle by δ and the inner by
        // ∓δ (as the note's sign says) leaves the matrix as it is.
        let (outer, inner, sign) = locked_pair(conv, angles).unwrap();
        let mut moved = angles;
        moved[outer] += 0.25;
        moved[inner] -= 0.25 * sign;
        let m2 = conv.to_matrix(moved).unwrap();
        assert!(max_abs_diff3(&m, &m2) <= 1e-12, "{}", conv.name());
        // Away from it, nothing is shared.
        let free = gimbal(conv, [0.4, 0.7, -0.9]);
        assert!(!free.locked && locked_pair(conv, [0.4, 0.7, -0.9]).is_none());
    }
}

#[test]
fn huge_quaternions_are_normalized_without_overflow() {
    let (q, normalized) = unit_quaternion([1e308, 1e308, 0.0, 0.0]).unwrap();
    assert!(normalized);
    assert!(q.is_finite() && (q.length() - 1.0).abs() <= 1e-12, "{q:?}");
    assert!(
        unit_quaternion([1e-13, 0.0, 0.0, 0.0])
            .unwrap_err()
            .contains("zero")
    );
}

#[test]
fn every_form_copies_in_every_format_with_its_storage_order() {
    use mat4lab_core::rotation::{Form, exports, three_euler};
    let m = EulerConvention::parse("xzy")
        .unwrap()
        .to_matrix([0.3, -0.5, 1.2])
        .unwrap();
    for conv in EulerConvention::all() {
        let forms = rotation_forms(&homogenize(&m), conv).unwrap();
        for form in [Form::AxisAngle, Form::Quaternion, Form::Euler] {
            let out = exports(&forms, form);
            assert!(out.len() >= 3, "{} {form:?}: {out:?}", conv.name());
            assert!(out.iter().all(|(_, text)| !text.contains("NaN")));
        }
        // The quaternion's text is w first; glam's and three.js's are w last.
        let q = exports(&forms, Form::Quaternion);
        let w = format!("{:?}", forms.quaternion.w);
        assert!(q[0].1.starts_with(&w), "{}", q[0].1);
        assert!(q[2].1.ends_with(&format!("{w})")), "{}", q[2].1);
        // The text form parses back to the same quaternion.
        let back = mat4lab_core::parse::parse_vector::<4>(&q[0].1).unwrap();
        assert_approx_eq!(
            back,
            [
                forms.quaternion.w,
                forms.quaternion.x,
                forms.quaternion.y,
                forms.quaternion.z
            ],
            0.0
        );
        // SciPy's name is ours; glam's is ours, with Ex for extrinsic.
        let e = exports(&forms, Form::Euler);
        assert!(e[1].1.contains(&format!("\"{}\"", conv.name())));
        // three.js: the same matrix from its order and per-axis angles.
        match three_euler(conv, forms.euler_rad) {
            None => assert!(conv.is_proper()),
            Some((order, about)) => {
                let intrinsic = EulerConvention::parse(&order).unwrap();
                let letters: Vec<char> = order.chars().collect();
                let angles: [f64; 3] = std::array::from_fn(|k| {
                    about[match letters[k] {
                        'X' => 0,
                        'Y' => 1,
                        _ => 2,
                    }]
                });
                let rebuilt = intrinsic.to_matrix(angles).unwrap();
                assert!(
                    max_abs_diff3(&rebuilt, &m) <= 1e-9,
                    "{} → three.js {order}",
                    conv.name()
                );
            }
        }
    }
}

#[test]
fn typed_forms_become_quaternions_or_say_what_is_wrong() {
    use mat4lab_core::rotation::{
        euler_quaternion, parse_axis_angle_quaternion, parse_euler_angles,
    };
    let q = parse_axis_angle_quaternion("0 0 2; 60deg").unwrap();
    assert_approx_eq!(
        q,
        [30f64.to_radians().cos(), 0.0, 0.0, 30f64.to_radians().sin()]
    );
    assert!(
        parse_axis_angle_quaternion("0 0 1")
            .unwrap_err()
            .contains("';'")
    );
    assert!(
        parse_axis_angle_quaternion("0 0 0; 1")
            .unwrap_err()
            .starts_with("the axis")
    );
    assert!(
        parse_axis_angle_quaternion("0 0 1; 30 furlongs")
            .unwrap_err()
            .starts_with("the angle")
    );
    let angles = parse_euler_angles("0, 0, 90deg").unwrap();
    let q = euler_quaternion(EulerConvention::default(), angles).unwrap();
    let half = 45f64.to_radians();
    assert_approx_eq!(q, [half.cos(), half.sin(), 0.0, 0.0]);
    assert!(
        parse_euler_angles("1 2")
            .unwrap_err()
            .contains("found 2 parts")
    );
}
