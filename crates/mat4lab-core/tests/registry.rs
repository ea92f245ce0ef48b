//! Every lesson of the registry is whole: an id that parses back, a title, a
//! text and a formula, an example whose options are valid, a result, checks
//! that pass at the example, and a scene that shows the result. A lesson
//! added without one of them fails here (or does not compile).

use std::collections::{BTreeSet, HashSet};

use mat4lab_core::exercise::{Verdict, answer_of, check, distinct, grid4};
use mat4lab_core::lessons::{Check, LESSON_COUNT, Lesson, Moment};
use mat4lab_core::options::Options;
use mat4lab_core::options::table::OPTION_KEYS;
use strum::IntoEnumIterator as _;

fn example(lesson: Lesson) -> Options {
    Options::from_json(lesson.spec().info().example)
        .unwrap_or_else(|e| panic!("{lesson:?}'s example options are invalid: {e}"))
}

#[test]
fn the_list_has_every_lesson_once_with_a_unique_id() {
    let listed: Vec<Lesson> = Lesson::ALL.to_vec();
    let variants: Vec<Lesson> = Lesson::iter().collect();
    assert_eq!(
        listed.iter().collect::<HashSet<_>>().len(),
        variants.len(),
        "Lesson::ALL repeats a lesson"
    );
    let ids: BTreeSet<&str> = Lesson::ALL.iter().map(|l| l.id()).collect();
    assert_eq!(ids.len(), LESSON_COUNT, "two lessons share an id");
    for lesson in variants {
        assert_eq!(Lesson::from_id(lesson.id()), Some(lesson));
    }
}

#[test]
fn every_lesson_has_a_title_a_text_and_a_formula() {
    for lesson in Lesson::ALL {
        let info = lesson.spec().info();
        assert!(!info.title.trim().is_empty(), "{lesson:?} has no title");
        assert!(
            info.text.split_whitespace().count() > 20,
            "{lesson:?}'s text is too short"
        );
        assert!(!info.formula.trim().is_empty(), "{lesson:?} has no formula");
        assert_ne!(info.title, info.id, "{lesson:?}'s title is its id");
    }
}

#[test]
fn every_example_is_the_lesson_and_has_a_finite_result() {
    for lesson in Lesson::ALL {
        let o = example(lesson);
        assert_eq!(
            o.lesson, lesson,
            "{lesson:?}'s example shows another lesson"
        );
        let m = o
            .result()
            .unwrap_or_else(|| panic!("{lesson:?} has no result"));
        assert!(m.is_finite(), "{lesson:?}: {m}");
    }
}

#[test]
fn every_lesson_has_checks_and_they_pass_at_its_example() {
    for lesson in Lesson::ALL {
        let o = example(lesson);
        let checks = lesson.spec().checks(&o, &Moment::at_rest(&o));
        let residuals = checks.iter().filter(|c| c.passed().is_some()).count();
        assert!(
            residuals >= 2,
            "{lesson:?} has {residuals} residual checks: {checks:?}"
        );
        for c in &checks {
            assert!(
                !matches!(c, Check::Unavailable { .. }),
                "{lesson:?}: a check is unavailable at the example: {c:?}"
            );
            assert_ne!(c.passed(), Some(false), "{lesson:?}: {}", c.text());
        }
    }
}

#[test]
fn every_scene_shows_the_result_at_rest() {
    for lesson in Lesson::ALL {
        let o = example(lesson);
        let scene = lesson.spec().scene(&o, &Moment::at_rest(&o));
        let result = o
            .result()
            .unwrap_or_else(|| panic!("{lesson:?} has no result"));
        mat4lab_core::assert_approx_eq!(scene.world_from_model, result);
        assert_eq!(
            scene.rotation_axis.is_some(),
            scene.arc_angle_rad.is_some(),
            "{lesson:?}: an axis without its arc, or an arc without its axis"
        );
    }
}

#[test]
fn an_animating_lesson_checks_and_draws_the_shown_angle() {
    for lesson in Lesson::ALL.into_iter().filter(|l| l.spec().animates()) {
        let o = example(lesson);
        let moment = Moment {
            angle_rad: 0.0,
            ..Moment::at_rest(&o)
        };
        let scene = lesson.spec().scene(&o, &moment);
        mat4lab_core::assert_approx_eq!(scene.world_from_model, mat4lab_core::DMat4::IDENTITY);
        assert!(
            lesson
                .spec()
                .checks(&o, &moment)
                .iter()
                .all(|c| c.passed() != Some(false))
        );
    }
}

#[test]
fn every_lesson_has_keys_of_its_own_and_every_key_a_label_and_help() {
    for lesson in Lesson::ALL {
        let own = OPTION_KEYS
            .iter()
            .filter(|k| k.lessons.is_some_and(|ls| ls.contains(&lesson)))
            .count();
        assert!(own > 0, "{lesson:?} has no option key of its own");
    }
    for key in OPTION_KEYS {
        assert!(
            !key.label.is_empty() && !key.help.is_empty() && !key.default_text.is_empty(),
            "{}",
            key.name
        );
        assert!(
            !key.help.ends_with('.'),
            "{}: help is one line without a full stop",
            key.name
        );
    }
}

#[test]
fn every_lesson_has_parts_and_the_first_is_its_result() {
    for lesson in Lesson::ALL {
        let o = example(lesson);
        let parts = lesson.spec().parts(&o);
        assert!(!parts.is_empty(), "{lesson:?} lists no parts");
        let result = o
            .result()
            .unwrap_or_else(|| panic!("{lesson:?} has no result"));
        assert_eq!(
            parts[0].grid,
            grid4(&result),
            "{lesson:?}: the first part is not the result"
        );
        let names: HashSet<&str> = parts.iter().map(|p| p.name).collect();
        assert_eq!(
            names.len(),
            parts.len(),
            "{lesson:?}: two parts share a name"
        );
    }
}

#[test]
fn each_mistake_of_each_part_is_named_when_a_student_makes_it() {
    for lesson in Lesson::ALL {
        let o = example(lesson);
        let spec = lesson.spec();
        for part in spec.parts(&o) {
            let mistakes = distinct(&part.grid, spec.mistakes(&o, part.name), 1e-6);
            assert!(
                !mistakes.is_empty(),
                "{lesson:?}: part {} has no mistake that differs from it at the example",
                part.name
            );
            assert_eq!(
                check(&part, &mistakes, &answer_of(&part.grid), &[], 1e-3),
                Verdict::Correct
            );
            for m in &mistakes {
                let verdict = check(&part, &mistakes, &answer_of(&m.grid), &[], 1e-3);
                assert!(
                    matches!(verdict, Verdict::Mistake { id, .. } if id == m.id),
                    "{lesson:?} {}: the answer of mistake {} gave {verdict:?}",
                    part.name,
                    m.id
                );
            }
        }
    }
}
