//! Exercises and tours (issue #33): every mode and every mistake id with a
//! right answer, an equivalent right answer and wrong ones; blanks; seeds;
//! tours; captions; the bad tasks.

use mat4lab_core::DMat4;
use mat4lab_core::approx::approx_eq;
use mat4lab_core::exercise::{MistakeKind, grid4};
use mat4lab_core::options::Options;
use mat4lab_core::task::{self, REVEAL_AFTER, TaskCheck};
use serde_json::{Value, json};
use strum::IntoEnumIterator as _;

fn options(pairs: Value) -> Options {
    let Value::Object(map) = pairs else {
        panic!("not an object")
    };
    let mut o = Options::default();
    o.set_all(map.iter().map(|(k, v)| (k.as_str(), v)))
        .unwrap_or_else(|e| panic!("{e}"));
    o
}

fn set(o: &mut Options, key: &str, value: Value) {
    o.set(key, &value).unwrap_or_else(|e| panic!("{key}: {e}"));
}

fn check(o: &mut Options) -> TaskCheck {
    o.check_task().unwrap_or_else(|e| panic!("{e}"))
}

/// An answer of 4 × 4 rows from a grid of any shape.
fn answer(grid: &[Vec<f64>]) -> Value {
    let mut rows = vec![vec![Value::Null; 4]; 4];
    for (i, row) in grid.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            rows[i][j] = json!(x);
        }
    }
    json!(rows)
}

fn part(o: &Options, name: &str) -> Vec<Vec<f64>> {
    o.lesson
        .spec()
        .parts(o)
        .into_iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no part {name}"))
        .grid
}

fn transpose(g: &[Vec<f64>]) -> Vec<Vec<f64>> {
    mat4lab_core::exercise::transposed(&g.to_vec())
}

#[test]
fn the_contract_names_exactly_five_mistakes() {
    let ids: Vec<&str> = MistakeKind::iter().map(MistakeKind::id).collect();
    assert_eq!(
        ids,
        [
            "transposed",
            "order",
            "opposite-angle",
            "translation-not-rotated",
            "degrees-as-radians"
        ]
    );
}

#[test]
fn an_inverse_last_column_task_names_the_unturned_translation() {
    let mut o = options(json!({
        "lesson": "inverse", "axis": "0 0 1", "angle": "90deg", "translation": "1 2 0",
        "task": {"prompt": "Fill in the last column of (TM)⁻¹.", "mode": "entries",
                 "of": "inverse", "blanks": [[0, 3], [1, 3], [2, 3]],
                 "hints": ["Undo the shift first.", "Then turn it back: −Mᵀ t."], "reveal": true}
    }));
    let inv = part(&o, "inverse");
    // Unfilled.
    let c = check(&mut o);
    assert!(
        !c.correct && c.message.contains("Fill in every blank"),
        "{c:?}"
    );
    assert_eq!(c.wrong.len(), 3);
    assert_eq!(c.attempts, 1);
    assert_eq!(c.hints, ["Undo the shift first."]);
    // −t: the translation not turned.
    set(
        &mut o,
        "answer",
        json!([
            [null, null, null, -1],
            [null, null, null, -2],
            [null, null, null, 0]
        ]),
    );
    let c = check(&mut o);
    assert_eq!(c.mistake, Some("translation-not-rotated"), "{c:?}");
    assert_eq!(c.wrong, [(0, 3), (1, 3)]);
    assert_eq!(c.attempts, 2);
    assert_eq!(c.hints.len(), 2);
    assert!(approx_eq(c.score, 1.0 / 3.0, 1e-12), "{}", c.score);
    // Something else wrong: no mistake named, the entries listed.
    set(
        &mut o,
        "answer",
        json!([
            [null, null, null, 5],
            [null, null, null, 1],
            [null, null, null, 0]
        ]),
    );
    let c = check(&mut o);
    assert_eq!(c.mistake, None);
    assert!(c.message.contains("row 0, column 3"), "{}", c.message);
    assert!(
        c.can_reveal,
        "three wrong checks with reveal offer the solution"
    );
    // Right (entries that are not blanks are ignored, so junk there is fine).
    let mut right = answer(&inv);
    right[0][0] = json!(99);
    set(&mut o, "answer", right);
    let c = check(&mut o);
    assert!(
        c.correct && approx_eq(c.score, 1.0, 1e-12) && c.mistake.is_none(),
        "{c:?}"
    );
    assert_eq!(c.attempts, 4);
    assert!(o.progress.solved);
    // Within the tolerance counts as right.
    let mut near = inv.clone();
    near[0][3] += 5e-4;
    set(&mut o, "answer", answer(&near));
    assert!(check(&mut o).correct);
    // The state keeps the answer and the progress.
    let back = Options::from_json(&o.to_json().to_string()).unwrap();
    assert_eq!(back.answer, o.answer);
    assert_eq!(back.progress, o.progress);
    assert_eq!(back.task, o.task);
}

#[test]
fn the_part_minus_mt_t_names_its_mistakes_too() {
    let mut o = options(json!({
        "lesson": "inverse", "axis": "0 0 1", "angle": "90deg", "translation": "1 2 0",
        "task": {"prompt": "−Mᵀ t?", "mode": "entries", "of": "-Mt t"}
    }));
    set(&mut o, "answer", json!([[-1], [-2], [0]]));
    assert_eq!(check(&mut o).mistake, Some("translation-not-rotated"));
    let right = part(&o, "-Mt t");
    set(&mut o, "answer", answer(&right));
    assert!(check(&mut o).correct);
}

#[test]
fn multiply_names_the_order_and_the_transpose() {
    let mut o = options(json!({
        "lesson": "multiply",
        "m": "1 2 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1",
        "n": "1 0 0 0; 3 1 0 0; 0 0 1 0; 0 0 0 1",
        "task": {"prompt": "Compute M N.", "mode": "entries", "of": "MN"}
    }));
    let mn = part(&o, "MN");
    let nm = part(&o, "NM");
    set(&mut o, "answer", answer(&nm));
    let c = check(&mut o);
    assert_eq!(c.mistake, Some("order"), "{c:?}");
    assert_eq!(c.cause, Some("order"));
    set(&mut o, "answer", answer(&transpose(&mn)));
    let c = check(&mut o);
    assert_eq!(c.mistake, Some("transposed"), "{c:?}");
    let mut off = mn.clone();
    off[2][2] = 4.0;
    set(&mut o, "answer", answer(&off));
    let c = check(&mut o);
    assert_eq!((c.mistake, c.wrong.clone()), (None, vec![(2, 2)]));
    assert!(approx_eq(c.score, 15.0 / 16.0, 1e-12));
    set(&mut o, "answer", answer(&mn));
    assert!(check(&mut o).correct);
}

#[test]
fn axis_angle_entries_name_the_angle_mistakes() {
    let mut o = options(json!({
        "lesson": "axis-angle", "axis": "0 0 1", "angle": "30deg",
        "task": {"prompt": "Write M.", "mode": "entries"}
    }));
    let at = |deg: f64| {
        grid4(&mat4lab_core::homogenize(&glam::DMat3::from_rotation_z(
            deg.to_radians(),
        )))
    };
    for (grid, id) in [
        (at(-30.0), "opposite-angle"),
        (at(30f64.to_degrees()), "degrees-as-radians"),
        (at(30f64.to_radians()), "degrees-as-radians"),
        (transpose(&at(60.0)), "none"),
    ] {
        set(&mut o, "answer", answer(&grid));
        let c = check(&mut o);
        let want = (id != "none").then_some(id);
        assert_eq!(c.mistake, want, "{id}: {c:?}");
    }
    // The 3 × 3 block transposed (the same as the opposite angle for a turn
    // about z, so take a general axis).
    let mut o = options(json!({
        "lesson": "axis-angle", "axis": "1 2 2", "angle": "50deg",
        "task": {"prompt": "Write M.", "mode": "entries"}
    }));
    let m = part(&o, "M");
    set(&mut o, "answer", answer(&transpose(&m)));
    let c = check(&mut o);
    // For a rotation the transpose is the opposite turn: the lesson's own
    // detector comes first and names it.
    assert_eq!(c.mistake, Some("opposite-angle"), "{c:?}");
    set(&mut o, "answer", answer(&m));
    assert!(check(&mut o).correct);
}

#[test]
fn a_pose_task_accepts_equivalent_answers_and_names_mistakes() {
    let task = json!({"prompt": "Turn the F a quarter turn about y.", "mode": "pose",
                      "target": [{"kind": "axis-angle", "axis": "0 1 0", "angle": "90deg"}]});
    let mut o = options(json!({"lesson": "axis-angle", "task": task}));
    // The default pose is wrong.
    let c = check(&mut o);
    assert!(!c.correct && c.message.starts_with("Not yet"), "{c:?}");
    // The left-hand rule.
    set(&mut o, "axis", json!("0 1 0"));
    set(&mut o, "angle", json!("-90deg"));
    assert_eq!(check(&mut o).mistake, Some("opposite-angle"));
    // 90 typed where radians are read.
    set(&mut o, "angle", json!(90.0));
    assert_eq!(check(&mut o).mistake, Some("degrees-as-radians"));
    // Right, and the equivalent forms: −u with −α, α + 360°.
    for (axis, angle) in [
        ("0 1 0", "90deg"),
        ("0 -1 0", "-90deg"),
        ("0 1 0", "450deg"),
        ("0 2 0", "pi/2"),
    ] {
        set(&mut o, "axis", json!(axis));
        set(&mut o, "angle", json!(angle));
        let c = check(&mut o);
        assert!(c.correct, "{axis} {angle}: {c:?}");
    }
    assert_eq!(
        task::target_pose(o.task.as_ref().unwrap()).map(|m| m.is_finite()),
        Some(true)
    );
}

#[test]
fn pose_tasks_name_the_order_and_the_unturned_shift() {
    let target = json!([
        {"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"},
        {"kind": "translate", "translation": "2 0 0"}
    ]);
    // Explore: the steps the other way round.
    let mut o = options(
        json!({"lesson": "explore", "task": {"prompt": "Turn, then shift.",
        "mode": "pose", "target": target}}),
    );
    set(
        &mut o,
        "steps",
        json!([
            {"kind": "translate", "translation": "2 0 0"},
            {"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"}
        ]),
    );
    assert_eq!(check(&mut o).mistake, Some("order"));
    set(&mut o, "steps", target.clone());
    assert!(check(&mut o).correct);
    // Homogeneous: shift first, then turn (target T R of a shift turned).
    let shifted_then_turned = json!([
        {"kind": "translate", "translation": "2 0 0"},
        {"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"}
    ]);
    let mut o = options(
        json!({"lesson": "homogeneous", "task": {"prompt": "Shift, then turn.",
        "mode": "pose", "target": shifted_then_turned}}),
    );
    // The right answer has t = R (2, 0, 0) = (0, 2, 0); the shift as given is the mistake.
    set(&mut o, "axis", json!("0 0 1"));
    set(&mut o, "angle", json!("90deg"));
    set(&mut o, "translation", json!("2 0 0"));
    let c = check(&mut o);
    assert!(
        matches!(c.mistake, Some("order" | "translation-not-rotated")),
        "{c:?}"
    );
    set(&mut o, "translation", json!("0 2 0"));
    assert!(check(&mut o).correct);
    // Inverse: the target is a pose of (TM)⁻¹.
    let mut o = options(
        json!({"lesson": "inverse", "task": {"prompt": "Make (TM)⁻¹ this.",
        "mode": "pose", "target": target}}),
    );
    o.progress.wrong = REVEAL_AFTER;
    let t = o.task.clone().unwrap();
    let want = task::target_matrix(&t.target).unwrap();
    task::solve_pose(&mut o, &want).unwrap();
    assert!(check(&mut o).correct);
}

#[test]
fn a_target_the_lesson_cannot_reach_is_refused() {
    let mut o = Options::default();
    let before = o.clone();
    let e = o
        .set(
            "task",
            &json!({"prompt": "p", "mode": "pose",
            "target": [{"kind": "translate", "translation": "1 0 0"}]}),
        )
        .unwrap_err();
    assert_eq!(e.key, "task");
    assert!(
        e.message.contains("cannot be reached") && e.message.contains("rotations only"),
        "{e}"
    );
    assert_eq!(o, before);
}

#[test]
fn the_solution_is_shown_only_when_allowed() {
    let mut o = options(json!({
        "lesson": "axis-angle",
        "task": {"prompt": "Turn a quarter about x.", "mode": "pose", "reveal": true,
                 "target": [{"kind": "axis-angle", "axis": "1 0 0", "angle": "90deg"}]}
    }));
    let e = o.reveal_solution().unwrap_err();
    assert!(e.message.contains("after 3 wrong checks"), "{e}");
    for _ in 0..REVEAL_AFTER {
        assert!(!check(&mut o).correct);
    }
    o.reveal_solution().unwrap();
    assert!(o.progress.revealed);
    assert!(check(&mut o).correct);
    // Without reveal, never.
    let mut o = options(json!({"lesson": "multiply",
        "task": {"prompt": "M N", "mode": "entries", "of": "MN"}}));
    for _ in 0..5 {
        check(&mut o);
    }
    assert!(o.reveal_solution().is_err());
    assert!(o.last_check.as_ref().is_some_and(|c| !c.can_reveal));
}

#[test]
fn a_new_task_or_a_reset_starts_the_attempts_again() {
    let t1 = json!({"prompt": "M N", "mode": "entries", "of": "MN"});
    let t2 = json!({"prompt": "N M", "mode": "entries", "of": "NM"});
    let mut o = options(json!({"lesson": "multiply", "task": t1}));
    check(&mut o);
    check(&mut o);
    assert_eq!(o.progress.attempts, 2);
    set(&mut o, "task", t2);
    assert_eq!(o.progress.attempts, 0);
    assert_eq!(check(&mut o).attempts, 1);
    o.reset_task();
    assert_eq!(check(&mut o).attempts, 1);
    set(&mut o, "task", Value::Null);
    assert!(o.task.is_none() && o.check_task().is_err());
    assert!(
        o.set("answer", &json!([[1]])).is_err(),
        "no task in entries mode"
    );
}

#[test]
fn a_seed_draws_the_same_problem_and_a_share_link_keeps_it() {
    let task = json!({"prompt": "Write M.", "mode": "entries",
        "random": {"angle": {"from": "10deg", "to": "80deg", "step": "10deg"},
                   "axis": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}});
    let draw = |seed: u64| {
        let o = options(json!({"lesson": "axis-angle", "seed": seed, "task": task}));
        (o.axis, o.angle_rad, o)
    };
    let (a1, t1, o1) = draw(7);
    let (a2, t2, _) = draw(7);
    assert_eq!((a1, t1.to_bits()), (a2, t2.to_bits()));
    let steps: Vec<f64> = (1..=8).map(|k| (10.0 * k as f64).to_radians()).collect();
    assert!(
        steps.iter().any(|s| approx_eq(*s, t1, 1e-12)),
        "{t1} is not 10°..80°"
    );
    // Seeds differ somewhere among a few.
    let angles: std::collections::BTreeSet<u64> = (0..12).map(|s| draw(s).1.to_bits()).collect();
    assert!(angles.len() > 3, "{angles:?}");
    // The state carries the seed and the drawn values: a share link is the same problem.
    let state = o1.to_json();
    assert_eq!(state["seed"], json!(7));
    let back = Options::from_json(&state.to_string()).unwrap();
    assert_eq!((back.axis, back.angle_rad.to_bits()), (a1, t1.to_bits()));
    // Without a seed, a shell must pick one.
    let o = options(json!({"lesson": "axis-angle", "task": task}));
    assert!(o.needs_seed());
    // The student's own change is kept across a state round trip (pose).
    let mut p = options(json!({"lesson": "axis-angle", "seed": 3, "task": {
        "prompt": "p", "mode": "pose", "random": {"angle": ["10deg", "20deg"]},
        "target": [{"kind": "axis-angle", "axis": "0 0 1", "angle": "45deg"}]}}));
    set(&mut p, "angle", json!("33deg"));
    let back = Options::from_json(&p.to_json().to_string()).unwrap();
    assert!(approx_eq(back.angle_rad, 33f64.to_radians(), 1e-12));
}

#[test]
fn a_tour_applies_each_step_on_the_authors_options() {
    let mut o = options(json!({
        "lesson": "axis-angle", "axis": "1 0 0",
        "tour": [
            {"caption": "A quarter turn.", "set": {"angle": "90deg"}},
            {"caption": "Now about y.", "set": {"axis": "0 1 0"}},
            {"caption": "The multiply lesson.", "set": {"lesson": "multiply"}}
        ]
    }));
    assert_eq!(o.caption_text(), Some("A quarter turn."));
    assert!(approx_eq(o.angle_rad, 90f64.to_radians(), 1e-12));
    set(&mut o, "tour_step", json!(1));
    assert_eq!(o.caption_text(), Some("Now about y."));
    // Step 1 is on the author's options: the angle is the author's again.
    assert!(approx_eq(o.angle_rad, Options::default().angle_rad, 1e-12));
    assert_eq!(o.axis, glam::DVec3::Y);
    set(&mut o, "tour_step", json!(2));
    assert_eq!(o.lesson.id(), "multiply");
    set(&mut o, "tour_step", json!(0));
    assert_eq!((o.lesson.id(), o.axis), ("axis-angle", glam::DVec3::X));
    assert_eq!(o.to_json()["tour_step"], json!(0));
    let before = o.clone();
    for bad in [json!(3), json!(-1), json!("two"), json!(1.5)] {
        let e = o.set("tour_step", &bad).unwrap_err();
        assert_eq!(e.key, "tour_step", "{e}");
        assert_eq!(o, before);
    }
    // The state returns to the same step.
    set(&mut o, "tour_step", json!(1));
    let back = Options::from_json(&o.to_json().to_string()).unwrap();
    assert_eq!((back.tour_step, back.axis), (1, glam::DVec3::Y));
    // An author's caption, and ending the tour.
    set(&mut o, "tour", Value::Null);
    assert_eq!(o.caption_text(), None);
    set(&mut o, "caption", json!("<b>Look at column 3</b>"));
    assert_eq!(o.caption_text(), Some("<b>Look at column 3</b>"));
}

#[test]
fn bad_tasks_tours_and_origins_name_their_key_and_change_nothing() {
    let o0 = options(json!({"lesson": "inverse"}));
    let long = "x".repeat(task::MAX_TEXT_CHARS + 1);
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "task",
            json!({"prompt": "p", "mode": "guess"}),
            "unknown mode",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "colour": 1}),
            "unknown field",
        ),
        ("task", json!({"mode": "entries"}), "needs a \"prompt\""),
        (
            "task",
            json!({"prompt": "p", "mode": "pose"}),
            "needs a \"target\"",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "pose", "target": [{"kind": "shear"}]}),
            "target:",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "pose", "target": []}),
            "at least one step",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "of": "MN"}),
            "no part \"MN\"",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "of": "-Mt t", "blanks": [[0, 1]]}),
            "outside",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "blanks": [[4, 0]]}),
            "out of range",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "blanks": [[0]]}),
            "[row, column]",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "tolerance": 0}),
            "positive",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "tolerance": "1e-3"}),
            "positive",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "hints": "think"}),
            "list of texts",
        ),
        (
            "task",
            json!({"prompt": long, "mode": "entries"}),
            "at most",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "random": {"angle": {"from": "80deg", "to": "10deg", "step": "1deg"}}}),
            "empty",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "random": {"angle": []}}),
            "empty",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "random": {"m": [1]}}),
            "does not apply",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "random": {"theme": ["dark"]}}),
            "cannot be drawn",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "random": {"angle": ["1 furlong"]}}),
            "choice 1",
        ),
        (
            "task",
            json!({"prompt": "p", "mode": "entries", "random": {"angle": {"from": 0, "to": 1}}}),
            "needs \"step\"",
        ),
        ("task", json!("{\"prompt\": "), "JSON"),
        ("task", json!(3), "an object such as"),
        ("answer", json!([[1, 2]]), "entries mode"),
        ("seed", json!(-1), "whole number"),
        ("seed", json!(1.5), "whole number"),
        ("report_to", json!("*"), "not an origin"),
        ("report_to", json!("https://lms.example.edu/course"), "path"),
        ("report_to", json!("javascript:alert(1)"), "https://"),
        ("report_to", json!("https://lms.example.edu:99999"), "port"),
        (
            "tour",
            json!([{"caption": "c", "set": {"angle": "1 furlong"}}]),
            "step 1 of 1",
        ),
        ("tour", json!([{"set": {}}]), "needs a \"caption\""),
        (
            "tour",
            json!([{"caption": "c", "set": {"tour_step": 1}}]),
            "cannot be set",
        ),
        ("tour", json!([]), "at least one step"),
        ("tour_step", json!(0), "no tour"),
        ("caption", json!(["text"]), "must be text"),
        ("progress", json!({"attempts": 1}), "none is set"),
    ];
    for (key, value, needle) in cases {
        let mut o = o0.clone();
        let e = o.set(key, &value).unwrap_err();
        assert_eq!(e.key, key, "{value}: {e}");
        assert!(
            e.message.contains(needle),
            "{key} {value}: «{needle}» not in {e}"
        );
        assert_eq!(o, o0, "{key} {value} changed the options");
        // The lenient path (data-*, query strings) starts without it and reports it.
        let (l, errors) = Options::lenient([("lesson", &json!("inverse")), (key, &value)]);
        assert_eq!(errors.len(), 1, "{key} {value}: {errors:?}");
        assert!(l.task.is_none() && l.tour.is_empty());
    }
    // Good origins.
    let mut o = o0.clone();
    set(&mut o, "report_to", json!("https://LMS.example.edu/"));
    assert_eq!(o.report_to.as_deref(), Some("https://lms.example.edu"));
    set(&mut o, "report_to", json!("http://127.0.0.1:8095"));
    assert_eq!(o.to_json()["report_to"], json!("http://127.0.0.1:8095"));
}

#[test]
fn changing_the_lesson_under_a_task_that_does_not_fit_is_refused() {
    let mut o = options(json!({"lesson": "inverse",
        "task": {"prompt": "p", "mode": "entries", "of": "-Mt t"}}));
    let before = o.clone();
    let e = o.set("lesson", &json!("multiply")).unwrap_err();
    assert!(e.message.contains("task: null"), "{e}");
    assert_eq!(o, before);
    // A task and its lesson set together fit.
    let o = options(json!({"lesson": "multiply",
        "task": {"prompt": "p", "mode": "entries", "of": "Mv"}}));
    assert!(o.inputs_locked());
}

#[test]
fn a_check_result_has_the_contracts_fields() {
    let mut o = options(json!({"lesson": "multiply",
        "task": {"prompt": "M N", "mode": "entries", "of": "MN"}}));
    let v = check(&mut o).to_json();
    for field in [
        "correct", "score", "attempts", "wrong", "mistake", "message",
    ] {
        assert!(v.get(field).is_some(), "{field} missing from {v}");
    }
    assert_eq!(v["attempts"], json!(1));
    assert!(v["wrong"].as_array().is_some_and(|w| w.len() == 16));
    let _ = DMat4::IDENTITY;
}
