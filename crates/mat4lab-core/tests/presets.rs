//! The lessons' examples to start from (`mat4lab_core::presets`): each applies
//! cleanly on its lesson, sets only that lesson's keys, and gives the matrix
//! its label promises.

use glam::{DMat4, DQuat, DVec3};
use mat4lab_core::approx::max_abs_diff4;
use mat4lab_core::lessons::Lesson;
use mat4lab_core::options::{Options, table};
use mat4lab_core::presets::{PRESETS, presets};

/// The lesson's result after applying `label`'s preset on its defaults.
fn result_of(label: &str) -> DMat4 {
    let preset = PRESETS
        .iter()
        .find(|p| p.label == label)
        .unwrap_or_else(|| panic!("no preset {label}"));
    let mut options = Options {
        lesson: preset.lesson,
        ..Options::default()
    };
    let values = preset.values();
    options
        .set_all(values.iter().map(|(k, v)| (*k, v)))
        .unwrap_or_else(|e| panic!("{label} does not apply: {e}"));
    options
        .result()
        .unwrap_or_else(|| panic!("{label}: no result"))
}

#[test]
fn every_preset_applies_on_its_lesson_and_sets_its_keys_only() {
    assert_eq!(presets(Lesson::Multiply).count(), 3);
    assert_eq!(presets(Lesson::Basis).count(), 3);
    for preset in &PRESETS {
        for (name, _) in preset.set {
            let key = table::key(name).unwrap_or_else(|| panic!("{}: no key {name}", preset.label));
            assert!(
                key.lessons.is_none_or(|ls| ls.contains(&preset.lesson)),
                "{}: {name} is not a key of {}",
                preset.label,
                preset.lesson.id()
            );
        }
        let mut options = Options {
            lesson: preset.lesson,
            ..Options::default()
        };
        let values = preset.values();
        assert!(
            options.set_all(values.iter().map(|(k, v)| (*k, v))).is_ok(),
            "{} applies",
            preset.label
        );
    }
}

#[test]
fn presets_give_the_matrices_their_labels_name() {
    let turn = DMat4::from_rotation_z(std::f64::consts::FRAC_PI_2);
    let shift = DMat4::from_translation(DVec3::new(1.5, 0.0, 0.0));
    let stretch = DMat4::from_scale(DVec3::new(2.0, 1.0, 1.0));
    // Multiply's result is M N.
    assert!(max_abs_diff4(&result_of("Turn, then shift"), &(shift * turn)) < 1e-12);
    assert!(max_abs_diff4(&result_of("Stretch, then turn"), &(turn * stretch)) < 1e-12);
    assert!(max_abs_diff4(&result_of("Identity"), &DMat4::IDENTITY) < 1e-12);
    // Basis: x, y go to the named pair.
    let quarter = DMat4::from_quat(DQuat::from_rotation_z(std::f64::consts::FRAC_PI_4));
    assert!(max_abs_diff4(&result_of("x, y → a 45° turn about z"), &quarter) < 1e-12);
    let m = result_of("x, y → y, z");
    assert!(
        max_abs_diff4(
            &m,
            &DMat4::from_cols(
                DVec3::Y.extend(0.0),
                DVec3::Z.extend(0.0),
                DVec3::X.extend(0.0),
                glam::DVec4::W
            )
        ) < 1e-12
    );
}
