//! The catalog of bad inputs typed into the UI's fields (issue #8), through the
//! accessibility tree on lavapipe: each case types into one field with
//! `set_text_value_accesskit`, then asserts that the error line appears on that
//! field (`⚠ <field>: <reason>`, naming what was expected) and that the
//! options did not change. The option and state paths have their own table in
//! `mat4lab-core/tests/bad_inputs.rs`.

mod common;

use common::{harness, lesson};
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use serde_json::json;

/// A field's accessible name, the text typed into it, and the acceptable
/// pieces of the error it must show (any one of them).
type Case = (&'static str, String, &'static [&'static str]);

fn case(field: &'static str, text: &str, needles: &'static [&'static str]) -> Case {
    (field, text.to_owned(), needles)
}

const SCRIPT: &str = "<script>alert(1)</script>";

/// Runs `cases` in order on one widget of `options` and returns how many ran.
fn run_cases(options: mat4lab_core::options::Options, cases: &[Case]) -> usize {
    let before = options.clone();
    let mut h = harness(options, [1280.0, 900.0]);
    h.run();
    for (field, text, needles) in cases {
        h.get_by_label(field).set_text_value_accesskit(text);
        h.run();
        h.run();
        let prefix = format!("⚠ {field}: ");
        if needles.is_empty() {
            // Retyping the current value: no error, nothing changes.
            assert!(
                h.query_all_by_label_contains(&prefix).next().is_none(),
                "{field} ← {text:?} is the current value, yet marked"
            );
            assert_eq!(h.state().options(), &before);
            continue;
        }
        let shown: Vec<String> = h
            .get_all_by_label_contains(&prefix)
            .flat_map(|node| {
                let n = node.accesskit_node();
                [n.label(), n.value()]
            })
            .flatten()
            .filter(|t| t.contains(&prefix))
            .collect();
        assert!(
            shown.iter().any(|t| needles.iter().any(|n| t.contains(n))),
            "{field} ← {:?}: expected one of {needles:?} in {shown:?}",
            mat4lab_core::options::short(text, 60)
        );
        // Markup stays plain text, shortened if long; never more than a screenful.
        for t in &shown {
            assert!(
                t.chars().count() <= 800,
                "{field}: {} characters",
                t.chars().count()
            );
        }
        assert_eq!(
            h.state().options(),
            &before,
            "{field} ← {text:?}: the options changed"
        );
    }
    cases.iter().filter(|c| !c.2.is_empty()).count()
}

/// Retypes the current value of a field (between cases whose fields interact,
/// such as the two vectors of a basis pair).
fn restore(field: &'static str, text: &str) -> Case {
    (field, text.to_owned(), &[])
}

#[test]
fn bad_text_in_every_field_is_marked_and_changes_nothing() {
    let long = "1".repeat(500);
    let mut total = 0;

    // Axis-angle: the angle and the three axis fields.
    total += run_cases(
        lesson("axis-angle", json!({})),
        &[
            case("Angle", "NaN", &["unknown name 'NaN'"]),
            case("Angle", "inf", &["unknown name 'inf'"]),
            case("Angle", "", &["the field is empty; expected a number"]),
            case("Angle", "1e309", &["numbers must be finite"]),
            case("Angle", "1e308*10", &["expected a finite number"]),
            case("Angle", "30 furlongs", &["unknown name 'furlongs'"]),
            case("Angle", "deg", &["needs a number before it"]),
            case("Angle", SCRIPT, &["unexpected '<'"]),
            // 500 characters: cut at the field's 400, or refused as too long.
            case("Angle", &long, &["at most 400", "numbers must be finite"]),
            case("Axis z", "0", &["needs a non-zero direction"]),
            case("Axis z", "-0", &["needs a non-zero direction"]),
            case("Axis x", "1e309", &["numbers must be finite"]),
            case("Axis y", "abc", &["unknown name 'abc'"]),
            case("Axis x", "1 2", &["unexpected '2' after the number"]),
        ],
    );

    // Homogeneous: the translation and the point p.
    total += run_cases(
        lesson("homogeneous", json!({})),
        &[
            case("Translation x", "1 2", &["unexpected '2' after the number"]),
            case("Translation y", "inf", &["unknown name 'inf'"]),
            case("Translation z", "", &["the field is empty"]),
            case("Vector p", "1 2", &["expected 3 numbers"]),
            case("Vector p", "<b>1</b> 2 3", &["unexpected '<'"]),
        ],
    );

    // Inverse: a zero axis cannot be inverted either.
    total += run_cases(
        lesson("inverse", json!({})),
        &[
            case("Axis z", "0", &["needs a non-zero direction"]),
            case("Translation x", "1/0", &["division by zero"]),
        ],
    );

    // Basis: non-unit, non-orthogonal, parallel, zero, wrong lengths.
    total += run_cases(
        lesson("basis", json!({})),
        &[
            case("Vector u", "2 0 0", &["u has length 2, not 1"]),
            case("Vector u", "0 0 0", &["u has length 0, not 1"]),
            case("Vector u", "0.7071 0.7071 0", &["not 1 (off by"]),
            restore("Vector u", "1 0 0"),
            case("Vector v", "1 0 0", &["not perpendicular"]),
            case("Vector b", "1 2", &["expected 3 numbers"]),
            case("Vector a", "NaN 0 0", &["unknown name 'NaN'"]),
        ],
    );

    // Multiply: matrix and vector cells, including an overflowing product.
    let big = json!([[1e308, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]);
    total += run_cases(
        lesson("multiply", json!({ "m": big })),
        &[
            case("M row 0 column 0", "NaN", &["unknown name 'NaN'"]),
            case("N row 1 column 2", "1/0", &["division by zero"]),
            case("v row 0 column 0", "<b>1</b>", &["unexpected '<'"]),
            case("M row 0 column 3", "1e308", &["overflows"]),
            case("N row 3 column 3", "", &["the field is empty"]),
        ],
    );

    // Explore: a step's fields.
    let steps = json!([{"kind": "axis-angle", "axis": [0, 0, 1], "angle": 0.5}]);
    total += run_cases(
        lesson("explore", json!({ "steps": steps })),
        &[
            case("Step 1 axis", "0 0 0", &["needs a non-zero direction"]),
            case("Step 1 axis", "1 2", &["expected 3 numbers"]),
            case("Step 1 angle", "inf", &["unknown name 'inf'"]),
        ],
    );
    println!("bad input in UI fields: {total} cases");
    assert!(total >= 30);
}
