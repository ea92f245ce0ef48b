//! Numerical edges (issue #8): angles near 0 and near π for the inverse
//! Rodrigues, nearly parallel `u` and `v`, axes of length 1e-12 and 1e12,
//! entries of 1e30 and beyond. Every result stays finite, or the input is
//! rejected with a reason that names what was wrong.

use mat4lab_core::basis::{BasisError, BasisRotation, check_pair, gram_schmidt};
use mat4lab_core::convert::{is_rotation, matrix_to_axis_angle, matrix_to_quat};
use mat4lab_core::inverse::{InverseError, general_inverse, residual, rigid_inverse};
use mat4lab_core::options::Options;
use mat4lab_core::pipeline::Step;
use mat4lab_core::rodrigues::{MIN_AXIS_LENGTH, RodriguesParts, UnitAxis, rotation};
use mat4lab_core::{DMat3, DMat4, DVec3, assert_approx_eq};
use serde_json::json;
use std::f64::consts::PI;

fn axes() -> Vec<DVec3> {
    vec![
        DVec3::X,
        DVec3::Y,
        DVec3::Z,
        DVec3::new(1.0, 1.0, 1.0).normalize(),
        DVec3::new(0.3, -0.5, 0.81).normalize(),
        DVec3::new(-1e-9, 1.0, 1e-9).normalize(),
    ]
}

#[test]
fn inverse_rodrigues_near_zero() {
    for axis in axes() {
        for angle in [0.0, 1e-300, 1e-16, 1e-12, 1e-8, 1e-4, 1e-2] {
            let m = DMat3::from_mat4(rotation(axis, angle).unwrap());
            let aa = matrix_to_axis_angle(&m).unwrap();
            assert!(aa.axis.is_finite() && aa.angle_rad.is_finite(), "{aa:?}");
            assert_approx_eq!(aa.axis.length(), 1.0);
            assert_approx_eq!(aa.angle_rad, angle, 1e-15);
            // The axis of a tiny turn is barely determined, but the axis and
            // angle read back always rebuild the same matrix.
            let back = DMat3::from_mat4(rotation(aa.axis, aa.angle_rad).unwrap());
            assert_approx_eq!(back, m, 1e-14);
            if angle >= 1e-8 {
                assert_approx_eq!(aa.axis, axis, 1e-7);
            }
        }
    }
}

#[test]
fn inverse_rodrigues_near_pi() {
    for axis in axes() {
        for delta in [0.0, 1e-15, 1e-12, 1e-8, 1e-4] {
            let angle = PI - delta;
            let m = DMat3::from_mat4(rotation(axis, angle).unwrap());
            let aa = matrix_to_axis_angle(&m).unwrap();
            assert!(aa.axis.is_finite() && aa.angle_rad.is_finite(), "{aa:?}");
            assert_approx_eq!(aa.angle_rad, angle, 1e-7);
            assert_approx_eq!(aa.axis.length(), 1.0);
            // At exactly π the axis has two signs; otherwise it must be the same.
            let sign = aa.axis.dot(axis).signum();
            assert_approx_eq!(aa.axis * sign, axis, 1e-7);
            if delta >= 1e-8 {
                assert_approx_eq!(aa.axis, axis, 1e-7);
            }
            let back = DMat3::from_mat4(rotation(aa.axis, aa.angle_rad).unwrap());
            assert_approx_eq!(back, m, 1e-12);
            let q = matrix_to_quat(&m).unwrap();
            assert!(q.is_finite() && (q.length() - 1.0).abs() < 1e-12, "{q:?}");
        }
        // Past π the angle comes back as 2π − α about −u.
        let m = DMat3::from_mat4(rotation(axis, PI + 1e-6).unwrap());
        let aa = matrix_to_axis_angle(&m).unwrap();
        assert_approx_eq!(aa.angle_rad, PI - 1e-6, 1e-9);
        assert_approx_eq!(aa.axis, -axis, 1e-6);
    }
}

#[test]
fn huge_angles_stay_rotations() {
    for angle in [1e6, 1e15, 1e300, -1e308, f64::MAX] {
        let p = RodriguesParts::new(UnitAxis::new(DVec3::ONE).unwrap(), angle).unwrap();
        assert!(p.m.is_finite());
        assert!(is_rotation(&p.m, 1e-12), "{angle}");
    }
    let mut o = Options::default();
    o.set("angle", &json!("1e308deg")).unwrap();
    assert!(o.result().unwrap().is_finite());
    let e = o.set("angle", &json!("1e308*1e308")).unwrap_err();
    assert_eq!(e.key, "angle");
    assert!(e.message.contains("finite"), "{e}");
}

#[test]
fn axis_lengths_from_tiny_to_huge() {
    let dir = DVec3::new(1.0, 2.0, -2.0) / 3.0;
    for length in [
        MIN_AXIS_LENGTH * 2.0,
        1e-6,
        1.0,
        1e12,
        1e150,
        1e300,
        f64::MAX / 2.0,
    ] {
        let a = UnitAxis::new(dir * length).unwrap_or_else(|e| panic!("{length}: {e}"));
        assert_approx_eq!(a.get(), dir, 1e-12);
        assert_approx_eq!(a.given_length() / length, 1.0, 1e-12);
        let m = rotation(dir * length, 1.0).unwrap();
        assert!(m.is_finite());
        assert!(is_rotation(&DMat3::from_mat4(m), 1e-12));
        // The options keep the axis as given and rotate about its direction.
        let mut o = Options::default();
        o.set("axis", &json!((dir * length).to_array())).unwrap();
        assert_approx_eq!(
            o.result().unwrap(),
            rotation(dir, o.angle_rad).unwrap(),
            1e-12
        );
    }
    // 1e-12 itself is right at the limit: accepted or rejected with the length.
    for length in [1e-12, 1e-13, 1e-200, 5e-324, 0.0] {
        match UnitAxis::new(dir * length) {
            Ok(a) => assert_approx_eq!(a.get(), dir, 1e-9),
            Err(e) => {
                assert!(e.to_string().contains("non-zero direction"), "{e}");
                let mut o = Options::default();
                let before = o.clone();
                let err = o
                    .set("axis", &json!((dir * length).to_array()))
                    .unwrap_err();
                assert_eq!(err.key, "axis");
                assert!(err.message.contains("length"), "{err}");
                assert_eq!(o, before);
            }
        }
    }
    assert!(UnitAxis::new(dir * 1e-13).is_err());
}

#[test]
fn nearly_parallel_u_and_v() {
    let u = DVec3::X;
    // Within the basis tolerance (1e-6) the pair is accepted and M is a rotation.
    for eps in [0.0, 1e-12, 1e-9, 5e-7] {
        let v = DVec3::new(eps, 1.0, 0.0);
        let v = v / v.length();
        let br = BasisRotation::new(u, v, DVec3::Y, DVec3::Z).unwrap();
        assert!(br.m.is_finite());
        assert!(is_rotation(&br.m, 1e-5), "{eps}");
        assert!(br.mu_error() < 1e-5 && br.mv_error() < 1e-5);
    }
    // Beyond it, and up to parallel, rejected with the measured dot product.
    for eps in [1e-5, 1e-3, 0.5] {
        let v = DVec3::new(1.0, eps, 0.0).normalize();
        match check_pair(("u", u), ("v", v), 1e-6) {
            Err(BasisError::NotPerpendicular { dot, .. }) => assert_approx_eq!(dot, v.x),
            other => panic!("{eps}: {other:?}"),
        }
        let mut o = Options::default();
        o.set("lesson", &json!("basis")).unwrap();
        let before = o.clone();
        let e = o.set("v", &json!(v.to_array())).unwrap_err();
        assert_eq!(e.key, "v");
        assert!(e.message.contains("not perpendicular"), "{e}");
        assert_eq!(o, before);
    }
    // Gram–Schmidt makes an exact pair from a nearly parallel one …
    for eps in [1e-3, 1e-6, 1e-8] {
        let (e0, e1) = gram_schmidt(("u", u), ("v", DVec3::new(1.0, eps, 0.0))).unwrap();
        assert!(check_pair(("u", e0), ("v", e1), 1e-12).is_ok(), "{eps}");
        assert_approx_eq!(e1, DVec3::Y, 1e-12);
    }
    // … and refuses one whose difference is rounding noise, naming v.
    for eps in [1e-12, 1e-15, 0.0] {
        let e = gram_schmidt(("u", u), ("v", DVec3::new(1.0, eps, 0.0))).unwrap_err();
        assert_eq!(e, BasisError::Degenerate { name: "v" });
        assert!(e.to_string().contains("parallel"), "{e}");
    }
    // Huge and tiny vectors: Gram–Schmidt scales first, so no overflow.
    for scale in [1e-300, 1e300] {
        let (e0, e1) = gram_schmidt(
            ("u", DVec3::X * scale),
            ("v", DVec3::new(1.0, 1.0, 0.0) * scale),
        )
        .unwrap();
        assert_approx_eq!(e0, DVec3::X);
        assert_approx_eq!(e1, DVec3::Y);
    }
}

#[test]
fn entries_of_1e30_and_beyond() {
    let big = 1e30;
    // The general inverse scales first: huge and tiny matrices invert exactly.
    for s in [1e30, 1e-30, 1e300, 1e-300] {
        let m = DMat4::from_scale(DVec3::new(s, 2.0 * s, 4.0 * s));
        let inv = general_inverse(&m).unwrap_or_else(|e| panic!("{s}: {e:?} {m:?}"));
        assert!(inv.is_finite());
        assert_approx_eq!(residual(&m, &inv), 0.0, 1e-15);
    }
    // A translation by 1e30 (or 1000) has determinant 1 and an exact inverse; it
    // used to be called singular.
    for t in [1e3, 1e6, 1e30, 1e300] {
        let m = DMat4::from_translation(DVec3::new(t, -t, 0.5));
        let inv = general_inverse(&m).unwrap_or_else(|e| panic!("{t}: {e}"));
        assert_eq!(inv, DMat4::from_translation(DVec3::new(-t, t, -0.5)));
        let rigid = rigid_inverse(&m, 1e-9).unwrap();
        assert_eq!(rigid.inverse, inv);
    }
    // A matrix that is singular up to rounding is refused with a reason.
    let nearly = mat4lab_core::from_rows([
        [1.0, 2.0, 3.0, 0.0],
        [4.0, 5.0, 6.0, 0.0],
        [7.0, 8.0, 9.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    match general_inverse(&nearly) {
        Err(e @ (InverseError::Singular { .. } | InverseError::NearlySingular { .. })) => {
            assert!(e.to_string().contains("singular"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let singular_big = mat4lab_core::from_rows([
        [big, big, 0.0, 0.0],
        [big, big, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(matches!(
        general_inverse(&singular_big),
        Err(InverseError::Singular { .. } | InverseError::NearlySingular { .. })
    ));

    // Multiply: 1e30 entries multiply to 1e60, finite.
    let mut o = Options::default();
    let m = json!([[big, 0, 0, 0], [0, big, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]);
    o.set_all([("lesson", &json!("multiply")), ("m", &m), ("n", &m)])
        .unwrap();
    let r = o.result_rows().unwrap();
    assert_approx_eq!(r[0][0] / 1e60, 1.0);
    // 1e200 · 1e200 overflows: rejected, naming the key, nothing changed.
    let huge = json!("1e200 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1");
    o.set("m", &huge).unwrap();
    assert_approx_eq!(o.result_rows().unwrap()[0][0] / 1e230, 1.0);
    let mut p = Options::default();
    p.set_all([("lesson", &json!("multiply")), ("m", &huge)])
        .unwrap();
    let before = p.clone();
    let e = p.set("n", &huge).unwrap_err();
    assert_eq!(e.key, "n");
    assert!(e.message.contains("overflows"), "{e}");
    assert_eq!(p, before);
    let e = p.set("vector", &json!([1e200, 0, 0, 1])).unwrap_err();
    assert_eq!(e.key, "vector");
    assert_eq!(p, before);

    // Inverse lesson: −Mᵀ t overflows for t near the largest f64.
    let mut o = Options::default();
    o.set_all([("lesson", &json!("inverse")), ("axis", &json!("1 1 1"))])
        .unwrap();
    o.set("translation", &json!([1e30, 1e30, 1e30])).unwrap();
    assert!(o.result().unwrap().is_finite());
    let before = o.clone();
    let e = o
        .set("translation", &json!([1.7e308, 1.7e308, 1.7e308]))
        .unwrap_err();
    assert_eq!(e.key, "translation");
    assert!(e.message.contains("overflows"), "{e}");
    assert_eq!(o, before);
    // The same translation is fine in the homogeneous lesson (T M is finite) …
    let mut h = Options::default();
    h.set_all([
        ("lesson", &json!("homogeneous")),
        ("axis", &json!("1 1 1")),
        ("translation", &json!([1.7e308, 1.7e308, 1.7e308])),
    ])
    .unwrap();
    // … but switching it to the inverse lesson is refused under `lesson`.
    let before = h.clone();
    let e = h.set("lesson", &json!("inverse")).unwrap_err();
    assert_eq!(e.key, "lesson");
    assert_eq!(h, before);

    // Explore: two translations by 1e308 add up past the largest f64.
    let mut o = Options::default();
    o.set("lesson", &json!("explore")).unwrap();
    let before = o.clone();
    let t = json!({"kind": "translate", "translation": [1e308, 0, 0]});
    let e = o.set("steps", &json!([t, t])).unwrap_err();
    assert_eq!(e.key, "steps");
    assert!(e.message.contains("composite"), "{e}");
    assert_eq!(o, before);
    // The inverse of a far translation is a step like any other.
    let far = json!({"kind": "inverse", "of": {"kind": "translate", "translation": [1e30, 0, 0]}});
    o.set("steps", &json!([far])).unwrap();
    assert_eq!(
        o.steps[0].matrix().unwrap(),
        Step::Translate {
            translation: DVec3::new(-1e30, 0.0, 0.0)
        }
        .matrix()
        .unwrap()
    );
}
