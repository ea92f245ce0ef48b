//! The task panel (issue #33): the prompt, the answer blanks, Check, the
//! feedback with the mistake named, the hints, Show solution, a tour's Back
//! and Next, and a snapshot of the panel per lesson on lavapipe.

mod common;

use common::{harness, lesson};
use egui_kittest::kittest::Queryable as _;
use mat4lab_core::options::Lesson;
use serde_json::{Value, json};

/// A task for each lesson, as course.html poses them.
fn task_of(lesson: Lesson) -> Value {
    match lesson {
        Lesson::Multiply => json!({"prompt": "Compute M N.", "mode": "entries", "of": "MN",
            "blanks": [[0, 0], [0, 1], [1, 0], [1, 1]]}),
        Lesson::Homogeneous => json!({"prompt": "Turn a quarter about z, then shift by (1, 0, 0).",
            "mode": "pose", "target": [
                {"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"},
                {"kind": "translate", "translation": "1 0 0"}]}),
        Lesson::Inverse => json!({"prompt": "Fill in the last column of (TM)⁻¹.",
            "mode": "entries", "of": "inverse", "blanks": [[0, 3], [1, 3], [2, 3]],
            "hints": ["Undo the shift first, then the turn."], "reveal": true}),
        Lesson::Basis => json!({"prompt": "Write R = [u v w].", "mode": "entries", "of": "R"}),
        Lesson::AxisAngle => json!({"prompt": "Turn the F a quarter turn about y.",
            "mode": "pose", "target": [{"kind": "axis-angle", "axis": "0 1 0", "angle": "90deg"}]}),
        Lesson::Euler => {
            json!({"prompt": "Write the first factor R1.", "mode": "entries", "of": "R1"})
        }
        Lesson::Explore => json!({"prompt": "Shift by (2, 0, 0), then turn a quarter about z.",
            "mode": "pose", "target": [
                {"kind": "translate", "translation": "2 0 0"},
                {"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"}]}),
    }
}

#[test]
fn every_lesson_shows_its_task_panel() {
    let mut results = egui_kittest::SnapshotResults::new();
    for l in Lesson::ALL {
        let mut h = harness(
            lesson(l.id(), json!({ "task": task_of(l) })),
            [1100.0, 760.0],
        );
        h.run();
        let prompt = task_of(l)["prompt"].as_str().unwrap_or_default().to_owned();
        h.get_by_label(&prompt);
        h.get_by_label("Check");
        h.get_by_label_contains("3D view");
        h.snapshot(format!("task_{}", l.id()));
        results.extend_harness(&mut h);
    }
}

/// Types the inverse's last column into the answer blanks, presses Check and
/// returns the check.
fn type_column_and_check(
    h: &mut egui_kittest::Harness<'_, mat4lab_ui::Mat4LabApp>,
    column: [&str; 3],
) -> mat4lab_core::task::TaskCheck {
    for (i, v) in column.iter().enumerate() {
        h.get_by_label(&format!("Answer inverse, row {i}, column 3"))
            .set_text_value_accesskit(v);
        h.run();
    }
    h.get_by_label("Check").click();
    h.run();
    h.state()
        .options()
        .last_check
        .clone()
        .unwrap_or_else(|| panic!("not checked"))
}

#[test]
fn typing_the_inverse_column_and_checking_names_the_mistake_then_accepts() {
    let mut h = harness(
        lesson(
            "inverse",
            json!({"axis": "0 0 1", "angle": "90deg", "translation": "1 2 0", "task": task_of(Lesson::Inverse)}),
        ),
        [1100.0, 760.0],
    );
    h.run();
    // The lesson's inputs are the problem: read-only while the task is open.
    assert!(h.state().options().inputs_locked());
    let check = type_column_and_check(&mut h, ["-1", "-2", "0"]);
    assert_eq!(check.mistake, Some("translation-not-rotated"), "{check:?}");
    h.get_by_label_contains("Hint 1: Undo the shift first");
    h.get_by_label_contains("1 attempt");
    // (TM)⁻¹ for a quarter turn about z and t = (1, 2, 0): −Mᵀ t = (−2, 1, 0).
    let check = type_column_and_check(&mut h, ["-2", "1", "0"]);
    assert!(check.correct, "{check:?}");
    h.get_by_label_contains("✔ Right");
    let state = h.state().options().to_json();
    assert_eq!(state["progress"]["attempts"], json!(2));
    assert_eq!(state["answer"][1][3], json!(1.0));
}

#[test]
fn a_bad_entry_is_named_and_kept_out_of_the_answer() {
    let mut h = harness(
        lesson("inverse", json!({"task": task_of(Lesson::Inverse)})),
        [1100.0, 760.0],
    );
    h.run();
    h.get_by_label("Answer inverse, row 0, column 3")
        .set_text_value_accesskit("1 furlong");
    h.run();
    assert_eq!(h.state().options().answer[0][3], None);
    h.get_by_label_contains("⚠ row 0, column 3:");
}

#[test]
fn show_solution_comes_after_three_wrong_checks() {
    let mut h = harness(
        lesson("inverse", json!({"task": task_of(Lesson::Inverse)})),
        [1100.0, 760.0],
    );
    h.run();
    for _ in 0..3 {
        assert!(h.query_by_label("Show solution").is_none());
        h.get_by_label("Check").click();
        h.run();
    }
    h.get_by_label("Show solution").click();
    h.run();
    assert!(h.state().options().progress.revealed);
    h.get_by_label("Check").click();
    h.run();
    assert!(
        h.state()
            .options()
            .last_check
            .as_ref()
            .is_some_and(|c| c.correct)
    );
}

#[test]
fn a_tour_steps_back_and_forth_with_its_captions() {
    let tour = json!([
        {"caption": "First, a quarter turn about z.", "set": {"angle": "90deg"}},
        {"caption": "Now the same about x.", "set": {"axis": "1 0 0", "angle": "90deg"}}
    ]);
    let mut h = harness(lesson("axis-angle", json!({"tour": tour})), [1100.0, 760.0]);
    h.run();
    h.get_by_label("Tour: step 1 of 2");
    h.get_by_label("First, a quarter turn about z.");
    h.get_by_label("Next ▶").click();
    h.run();
    h.get_by_label("Now the same about x.");
    assert_eq!(h.state().options().tour_step, 1);
    assert_eq!(h.state().options().axis, glam::DVec3::X);
    h.get_by_label("◀ Back").click();
    h.run();
    assert_eq!(h.state().options().tour_step, 0);
    assert_eq!(h.state().options().axis, glam::DVec3::Z);
}

#[test]
fn a_pose_task_draws_its_target_and_the_picker_waits() {
    let mut h = harness(
        lesson("axis-angle", json!({"task": task_of(Lesson::AxisAngle)})),
        [1100.0, 760.0],
    );
    h.run();
    // The target's corners are framed with the model's.
    let with_target = h.state().scene_points().len();
    let mut plain = harness(lesson("axis-angle", json!({})), [1100.0, 760.0]);
    plain.run();
    assert!(with_target > plain.state().scene_points().len());
    h.get_by_label("Angle").set_text_value_accesskit("90deg");
    h.run();
    h.get_by_label("Axis x").set_text_value_accesskit("0");
    h.run();
    h.get_by_label("Axis y").set_text_value_accesskit("1");
    h.run();
    h.get_by_label("Axis z").set_text_value_accesskit("0");
    h.run();
    h.get_by_label("Check").click();
    h.run();
    let check = h
        .state()
        .options()
        .last_check
        .clone()
        .unwrap_or_else(|| panic!("not checked"));
    assert!(check.correct, "{check:?}");
}
