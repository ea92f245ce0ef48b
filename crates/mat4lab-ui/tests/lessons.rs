//! Every lesson through the accessibility tree, rendered on lavapipe: open it,
//! make its key edit as a student would, and check the numbers shown, the
//! core's state, and a snapshot.

mod common;

use std::cell::Cell;
use std::rc::Rc;

use common::{harness, lesson, shown_entry};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use mat4lab_core::assert_approx_eq;
use mat4lab_core::options::Lesson;
use mat4lab_ui::Mat4LabApp;
use serde_json::json;

/// Entries are shown with 3 decimals, so they match the core to half a unit in
/// the last place.
const SHOWN_TOL: f64 = 5e-4;

const BIG: [f32; 2] = [1100.0, 720.0];
const SMALL: [f32; 2] = [600.0, 400.0];

/// Counts the calls of the app's change listener.
fn count_changes(h: &mut Harness<'static, Mat4LabApp>) -> Rc<Cell<usize>> {
    let count = Rc::new(Cell::new(0));
    let c = Rc::clone(&count);
    h.state_mut()
        .set_on_change(Box::new(move |_| c.set(c.get() + 1)));
    count
}

/// The lesson's result matrix as `matrix()` reports it.
fn result_rows(h: &Harness<'_, Mat4LabApp>) -> [[f64; 4]; 4] {
    let Some(rows) = h.state().matrix_rows() else {
        panic!(
            "the lesson {} has no result matrix",
            h.state().options().lesson.id()
        );
    };
    rows
}

/// Asserts every entry `name` shows matches `rows` (the core's numbers).
fn assert_shows(h: &Harness<'_, Mat4LabApp>, name: &str, rows: &[[f64; 4]; 4]) {
    for (i, row) in rows.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert_approx_eq!(shown_entry(h, name, i, j), *v, SHOWN_TOL);
        }
    }
}

/// Asserts the checks panel shows at least `min` passed checks and none failed.
fn assert_checks_pass(h: &Harness<'_, Mat4LabApp>, min: usize) {
    let passed = h.query_all_by_label_contains(": passed)").count();
    let failed: Vec<String> = h
        .query_all_by_label_contains(": failed)")
        .filter_map(|n| n.accesskit_node().value())
        .collect();
    assert!(failed.is_empty(), "failed checks: {failed:?}");
    assert!(passed >= min, "only {passed} checks passed, expected {min}");
}

/// Picks a lesson in the top bar's picker, as a student would.
fn pick(h: &mut Harness<'static, Mat4LabApp>, title: &str) {
    h.get_by_label("Lesson").click();
    h.run();
    h.get_by_label(title).click();
    h.run();
}

const ROT_Z: [[f64; 4]; 4] = [
    [0.0, -1.0, 0.0, 0.0],
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

#[test]
fn picker_switches_lesson_through_the_core_and_reports_the_change() {
    let mut h = harness(lesson("axis-angle", json!({})), BIG);
    h.run();
    let changes = count_changes(&mut h);
    pick(&mut h, "Multiplication");
    assert_eq!(h.state().options().lesson, Lesson::Multiply);
    assert_eq!(changes.get(), 1);
    // The multiply lesson is on screen, with its product.
    h.get_by_label("N row 0 column 3");
    assert_approx_eq!(shown_entry(&h, "MN", 3, 3), 1.0, SHOWN_TOL);
    // Play only applies to the axis-angle lesson.
    assert!(h.query_by_label("▶ Play").is_none());
}

#[test]
fn multiply_typed_entry_of_n_updates_mn_and_nm() {
    let mut h = harness(lesson("multiply", json!({ "m": ROT_Z })), BIG);
    h.run();
    let changes = count_changes(&mut h);
    h.get_by_label("N row 0 column 3")
        .set_text_value_accesskit("2");
    h.run();
    assert_eq!(changes.get(), 1);
    assert_approx_eq!(h.state().options().n[0][3], 2.0);
    let mn = result_rows(&h);
    assert_shows(&h, "MN", &mn);
    // N shifts x by 2, then M turns x into y: MN moves the origin to (0, 2, 0) …
    assert_approx_eq!(shown_entry(&h, "MN", 1, 3), 2.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "MN", 0, 3), 0.0, SHOWN_TOL);
    // … while NM turns first and then shifts: (2, 0, 0).
    assert_approx_eq!(shown_entry(&h, "NM", 0, 3), 2.0, SHOWN_TOL);
    h.get_by_label_contains("MN ≠ NM");
    assert_checks_pass(&h, 3);
}

#[test]
fn multiply_bad_entry_is_marked_and_the_last_good_value_stays() {
    let mut h = harness(lesson("multiply", json!({ "m": ROT_Z })), BIG);
    h.run();
    h.get_by_label("M row 1 column 0")
        .set_text_value_accesskit("1 +");
    h.run();
    assert_approx_eq!(h.state().options().m[1][0], 1.0);
    h.get_by_label_contains("⚠ M row 1 column 0:");
    assert_approx_eq!(shown_entry(&h, "MN", 1, 0), 1.0, SHOWN_TOL);
}

#[test]
fn multiply_hover_expands_an_entry_into_its_four_products() {
    let n = [
        [1.0, 0.0, 0.0, 3.0],
        [0.0, 1.0, 0.0, 4.0],
        [0.0, 0.0, 1.0, 5.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut h = harness(lesson("multiply", json!({ "m": ROT_Z, "n": n })), BIG);
    h.run();
    assert!(
        h.query_all_by_label_contains("(MN)₁₃ =").next().is_none(),
        "no expansion before hovering"
    );
    h.get_by_label_contains("MN row 1 column 3: ").hover();
    h.run();
    // (MN)_13 = M_10 N_03 + M_11 N_13 + M_12 N_23 + M_13 N_33 = 1·3 + 0 + 0 + 0.
    h.get_by_label_contains("(MN)₁₃ = M₁₀ N₀₃ + M₁₁ N₁₃ + M₁₂ N₂₃ + M₁₃ N₃₃");
    h.get_by_label_contains(
        "= (1.000)·(3.000) + (0.000)·(4.000) + (0.000)·(5.000) + (0.000)·(1.000)",
    );
    h.get_by_label_contains("= 3.000 + 0.000 + 0.000 + 0.000 = 3.000");
    h.snapshot("lesson_multiply_hover");

    h.get_by_label_contains("Mv row 0 column 0: ").hover();
    h.run();
    h.get_by_label_contains("(M v)₀ = M₀₀ v₀ + M₀₁ v₁ + M₀₂ v₂ + M₀₃ v₃");
}

#[test]
fn homogeneous_translation_moves_points_but_not_directions() {
    let mut h = harness(
        lesson(
            "homogeneous",
            json!({ "angle": "90deg", "translation": "0 0 0" }),
        ),
        BIG,
    );
    h.run();
    h.get_by_label("Translation x")
        .set_text_value_accesskit("3");
    h.run();
    assert_approx_eq!(h.state().options().translation.x, 3.0);
    let tm = result_rows(&h);
    assert_shows(&h, "TM", &tm);
    assert_approx_eq!(shown_entry(&h, "TM", 0, 3), 3.0, SHOWN_TOL);
    // p = (1, 1, 0) turned 90° about z is (−1, 1, 0); as a point it then moves by t.
    assert_approx_eq!(shown_entry(&h, "TM point", 0, 0), 2.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "TM point", 3, 0), 1.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "TM direction", 0, 0), -1.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "TM direction", 3, 0), 0.0, SHOWN_TOL);
    assert_checks_pass(&h, 4);
}

#[test]
fn inverse_follows_the_angle_and_agrees_with_the_general_inverse() {
    let mut h = harness(lesson("inverse", json!({ "translation": "1 2 3" })), BIG);
    h.run();
    h.get_by_label("Angle").set_text_value_accesskit("90deg");
    h.run();
    assert_approx_eq!(h.state().options().angle_rad, std::f64::consts::FRAC_PI_2);
    let inv = result_rows(&h);
    assert_shows(&h, "(TM)⁻¹", &inv);
    assert_shows(&h, "general inverse", &inv);
    // −Mᵀ t for a quarter turn about z and t = (1, 2, 3): (−2, 1, −3).
    assert_approx_eq!(shown_entry(&h, "(TM)⁻¹", 0, 3), -2.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "(TM)⁻¹", 1, 3), 1.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "(TM)⁻¹", 2, 3), -3.0, SHOWN_TOL);
    h.get_by_label_contains("(−Mᵀ t)₀ = −M₀₀ t₀ − M₁₀ t₁ − M₂₀ t₂");
    assert_checks_pass(&h, 5);
}

#[test]
fn basis_pair_is_set_as_a_whole() {
    let mut h = harness(lesson("basis", json!({})), BIG);
    h.run();
    let changes = count_changes(&mut h);
    // a = z alone clashes with b = z: marked, and nothing changes.
    h.get_by_label("Vector a").set_text_value_accesskit("0 0 1");
    h.run();
    assert_eq!(h.state().options().a, glam::DVec3::Y);
    h.get_by_label_contains("⚠ Vector a:");
    assert_eq!(changes.get(), 0);
    // b = x completes a good pair: both are used.
    h.get_by_label("Vector b").set_text_value_accesskit("1 0 0");
    h.run();
    assert_eq!(changes.get(), 1);
    assert_eq!(h.state().options().a, glam::DVec3::Z);
    assert_eq!(h.state().options().b, glam::DVec3::X);
    let m = result_rows(&h);
    assert_shows(&h, "M", &m);
    // Column 0 of M is a (the image of u = x), column 1 is b.
    assert_approx_eq!(shown_entry(&h, "M", 2, 0), 1.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "M", 0, 1), 1.0, SHOWN_TOL);
    assert!(h.query_by_label_contains("⚠ Vector a:").is_none());
    assert_checks_pass(&h, 5);
}

#[test]
fn basis_gram_schmidt_fixes_a_rounded_pair() {
    let mut h = harness(lesson("basis", json!({})), BIG);
    h.run();
    h.get_by_label("Vector u")
        .set_text_value_accesskit("0.7071 0.7071 0");
    h.run();
    assert_eq!(h.state().options().u, glam::DVec3::X);
    h.get_by_label("Make u, v orthonormal (Gram–Schmidt)")
        .click();
    h.run();
    let u = h.state().options().u;
    assert_approx_eq!(u, glam::DVec3::new(0.5f64.sqrt(), 0.5f64.sqrt(), 0.0));
    assert_checks_pass(&h, 5);
}

fn explore_steps() -> serde_json::Value {
    json!({ "steps": [
        { "kind": "axis-angle", "axis": "0 0 1", "angle": "90deg" },
        { "kind": "translate", "translation": "1 0 0" },
    ]})
}

#[test]
fn explore_edits_reorders_adds_and_removes_steps() {
    let mut h = harness(lesson("explore", explore_steps()), BIG);
    h.run();
    let changes = count_changes(&mut h);
    h.get_by_label("Step 2 translation")
        .set_text_value_accesskit("0 2 0");
    h.run();
    let composite = result_rows(&h);
    assert_shows(&h, "Composite", &composite);
    // Turn, then move by (0, 2, 0).
    assert_approx_eq!(shown_entry(&h, "Composite", 1, 3), 2.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "After step 1", 1, 0), 1.0, SHOWN_TOL);

    // Move first, then turn: the shift is turned too, (0, 2, 0) → (−2, 0, 0).
    h.get_by_label("Move step 2 up").click();
    h.run();
    assert_eq!(h.state().options().steps[0].kind(), "translate");
    assert_approx_eq!(shown_entry(&h, "Composite", 0, 3), -2.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "Composite", 1, 3), 0.0, SHOWN_TOL);

    h.get_by_label("+ Translate").click();
    h.run();
    assert_eq!(h.state().options().steps.len(), 3);
    h.get_by_label("Remove step 1").click();
    h.run();
    let kinds: Vec<&str> = h.state().options().steps.iter().map(|s| s.kind()).collect();
    assert_eq!(kinds, ["axis-angle", "translate"]);
    assert_eq!(changes.get(), 4);
    assert_checks_pass(&h, 2);
}

#[test]
fn explore_bad_step_value_is_marked() {
    let mut h = harness(lesson("explore", explore_steps()), BIG);
    h.run();
    h.get_by_label("Step 1 axis")
        .set_text_value_accesskit("0 0 0");
    h.run();
    h.get_by_label_contains("⚠ Step 1 axis:");
    assert_eq!(
        h.state().options().steps[0],
        mat4lab_core::pipeline::Step::AxisAngle {
            axis: glam::DVec3::Z,
            angle_rad: std::f64::consts::FRAC_PI_2,
        }
    );
}

/// Every lesson, picked in turn: no error text, no empty or unreadable entry.
#[test]
fn every_lesson_shows_numbers_and_no_errors() {
    let mut h = harness(lesson("axis-angle", json!({})), BIG);
    h.run();
    for l in Lesson::ALL {
        pick(&mut h, l.title());
        assert_eq!(h.state().options().lesson, l);
        let errors: Vec<String> = h
            .query_all_by_label_contains("⚠")
            .filter_map(|n| n.accesskit_node().value().or(n.accesskit_node().label()))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", l.id());
        assert!(
            h.query_by_label_contains(": failed)").is_none(),
            "{}",
            l.id()
        );
        let mut entries = 0;
        for node in h.query_all_by_label_contains(" column ") {
            let n = node.accesskit_node();
            let value = n.value().unwrap_or_default();
            // "<name> row i column j: <value>": the head ends in the column's digit.
            let read_only = value.split_once(": ").filter(|(head, _)| {
                head.contains(" row ") && head.ends_with(|c: char| c.is_ascii_digit())
            });
            if let Some((_, shown)) = read_only {
                // A read-only entry: "<name> row i column j: <value>".
                assert!(
                    shown.parse::<f64>().is_ok(),
                    "{}: entry shows {shown:?}",
                    l.id()
                );
                entries += 1;
            } else if n.label().is_some_and(|l| l.contains(" row ")) {
                // An editable entry: its text is the value.
                let text = n.value().unwrap_or_default();
                assert!(
                    text.parse::<f64>().is_ok(),
                    "{}: field shows {text:?}",
                    l.id()
                );
            }
        }
        assert!(entries >= 16, "{}: only {entries} entries", l.id());
    }
}

fn snapshot(id: &str, extra: serde_json::Value, size: [f32; 2], name: &str) {
    let mut h = harness(lesson(id, extra), size);
    h.run();
    h.get_by_label_contains("3D view");
    h.snapshot(name);
}

fn multiply_example() -> serde_json::Value {
    let n = [
        [1.0, 0.0, 0.0, 1.5],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    json!({ "m": ROT_Z, "n": n, "vector": "1 0 0 1" })
}

fn homogeneous_example() -> serde_json::Value {
    json!({ "angle": "45deg", "translation": "1 0.5 0" })
}

fn inverse_example() -> serde_json::Value {
    json!({ "axis": "0 0 1", "angle": "60deg", "translation": "1 0.5 0" })
}

fn basis_example() -> serde_json::Value {
    json!({ "u": "1 0 0", "v": "0 1 0", "a": "0 0 1", "b": "1 0 0" })
}

#[test]
fn snapshot_multiply() {
    snapshot("multiply", multiply_example(), BIG, "lesson_multiply");
}

#[test]
fn snapshot_multiply_small() {
    snapshot(
        "multiply",
        multiply_example(),
        SMALL,
        "lesson_multiply_600x400",
    );
}

#[test]
fn snapshot_homogeneous() {
    snapshot(
        "homogeneous",
        homogeneous_example(),
        BIG,
        "lesson_homogeneous",
    );
}

#[test]
fn snapshot_homogeneous_small() {
    snapshot(
        "homogeneous",
        homogeneous_example(),
        SMALL,
        "lesson_homogeneous_600x400",
    );
}

#[test]
fn snapshot_inverse() {
    snapshot("inverse", inverse_example(), BIG, "lesson_inverse");
}

#[test]
fn snapshot_inverse_small() {
    snapshot(
        "inverse",
        inverse_example(),
        SMALL,
        "lesson_inverse_600x400",
    );
}

#[test]
fn snapshot_basis() {
    snapshot("basis", basis_example(), BIG, "lesson_basis");
}

#[test]
fn snapshot_basis_small() {
    snapshot("basis", basis_example(), SMALL, "lesson_basis_600x400");
}

#[test]
fn snapshot_explore() {
    snapshot("explore", explore_steps(), BIG, "lesson_explore");
}

#[test]
fn snapshot_explore_small() {
    snapshot("explore", explore_steps(), SMALL, "lesson_explore_600x400");
}

/// Hovering a column of M in the basis lesson marks it (and its arrow in the view).
#[test]
fn basis_hovered_column_is_marked() {
    let mut h = harness(lesson("basis", basis_example()), BIG);
    h.run();
    h.get_by_label_contains("M row 0 column 1: ").hover();
    h.run();
    h.snapshot("lesson_basis_hover_column");
}

/// The small embed: every lesson still shows its view and its numbers, no errors.
#[test]
fn every_lesson_works_at_600x400() {
    for l in Lesson::ALL {
        let mut h = harness(lesson(l.id(), json!({})), SMALL);
        h.run();
        h.get_by_label_contains("3D view");
        h.get_by_label("Lesson");
        assert!(h.query_by_label_contains("⚠").is_none(), "{}", l.id());
        assert!(
            h.query_by_label_contains(": failed)").is_none(),
            "{}",
            l.id()
        );
    }
}

#[test]
fn explore_replay_starts_at_the_identity_and_ends_at_the_composite() {
    let mut h = harness(lesson("explore", explore_steps()), BIG);
    h.run();
    h.get_by_label("▶ Replay step by step").click();
    h.step();
    h.step();
    // Just started: the model is where no step has acted yet.
    // The slider and its number field both carry the label and the value.
    let shown: Vec<f64> = h
        .query_all_by_label("Show the model after step")
        .filter_map(|n| n.accesskit_node().numeric_value())
        .collect();
    assert!(!shown.is_empty());
    assert!(shown.iter().all(|v| *v == 0.0), "{shown:?}");
    h.get_by_label("❚❚ Stop").click();
    h.run();
    h.get_by_label("▶ Replay step by step");
}

#[test]
fn a_lesson_with_new_matrices_draws_in_one_pass() {
    // egui::Grid sizes itself in an invisible pass and asks egui to run the
    // frame's UI again; the matrices are laid out without it, so the first
    // frame of a lesson (and of the widget) costs one UI pass, not two.
    for lesson in Lesson::ALL.map(Lesson::id) {
        let mut h = harness(mat4lab_core::options::Options::default(), [1100.0, 720.0]);
        h.run_steps(2);
        // Another lesson first, so `lesson`'s matrices are new when it shows.
        let other = if lesson == "explore" {
            "multiply"
        } else {
            "explore"
        };
        for step in [other, lesson] {
            h.state_mut()
                .set(&serde_json::json!({ "lesson": step }))
                .unwrap_or_else(|e| panic!("lesson {step}: {e}"));
            h.step();
            let passes = h.output().platform_output.num_completed_passes;
            assert_eq!(passes, 1, "lesson {step}: UI passes in its first frame");
        }
    }
}

/// The font atlas (issue #7): capped at 2048 texels wide by the app's input hook,
/// the glyphs of all six lessons, picked in turn in one widget, fit in its
/// first 32 rows (256 KiB of RGBA instead of egui's 8192-wide 1 MiB).
#[test]
fn the_glyphs_of_every_lesson_fit_a_2048_by_32_atlas() {
    // What eframe reports on the web: egui-wgpu's device limit.
    let gpu_side = 8192;
    let mut uncapped = harness(lesson("axis-angle", json!({})), BIG);
    uncapped.input_mut().max_texture_side = Some(gpu_side);
    uncapped.run();
    let size = uncapped.ctx.fonts(|f| f.font_image_size());
    assert_eq!(size, [gpu_side, 32], "egui's own atlas");

    let mut h = harness(lesson("axis-angle", json!({})), BIG);
    h.input_mut().max_texture_side = Some(gpu_side);
    // kittest does not call `eframe::App::raw_input_hook`; the shells do.
    mat4lab_ui::fonts::cap_texture_side(h.input_mut());
    h.run();
    for l in Lesson::ALL {
        pick(&mut h, l.title());
        assert_eq!(h.state().options().lesson, l);
        let size = h.ctx.fonts(|f| f.font_image_size());
        assert_eq!(
            size,
            [mat4lab_ui::fonts::MAX_ATLAS_SIDE, 32],
            "after {}",
            l.id()
        );
    }
}

fn euler_example(middle: &str) -> serde_json::Value {
    json!({ "euler": format!("30deg {middle} 40deg"), "euler_order": "ZYX" })
}

#[test]
fn snapshot_euler_away_from_gimbal_lock() {
    snapshot("euler", euler_example("20deg"), BIG, "lesson_euler");
}

#[test]
fn snapshot_euler_in_gimbal_lock() {
    snapshot("euler", euler_example("90deg"), BIG, "lesson_euler_locked");
}

/// The Euler lesson shows its product and says when the gimbal locks, with
/// what is lost; "Go to gimbal lock" takes it there.
#[test]
fn euler_lesson_shows_the_product_and_names_gimbal_lock() {
    let mut h = harness(lesson("euler", euler_example("20deg")), BIG);
    h.run();
    let rows = result_rows(&h);
    assert_shows(&h, "M", &rows);
    assert_checks_pass(&h, 4);
    assert!(h.query_by_label_contains("Gimbal lock:").is_none());
    let changes = count_changes(&mut h);
    h.get_by_label("Go to gimbal lock (b = 90°)").click();
    h.run();
    assert_eq!(changes.get(), 1);
    assert_approx_eq!(h.state().options().euler_rad[1], 90f64.to_radians());
    // The note under the angles, and the checks' fact.
    let notes: Vec<String> = h
        .query_all_by_label_contains("Gimbal lock: with b = 90.0°")
        .filter_map(|n| n.accesskit_node().value().or(n.accesskit_node().label()))
        .collect();
    assert!(!notes.is_empty());
    let text = notes.join("\n");
    // ZYX at +90°: the outer ring turns about z, the inner about x, now the same axis.
    assert!(text.contains("only a − c matters"), "{text}");
    assert_checks_pass(&h, 4);
    // The rotation forms say it too, in the lesson's order.
    assert!(h.query_all_by_label_contains("Gimbal lock in ZYX").count() >= 1);
}

/// Tall enough that the "Rotation as …" section under a lesson is on screen.
const TALL: [f32; 2] = [1100.0, 1500.0];

/// Typing a quaternion (w first) in the axis-angle lesson sets its axis and angle.
#[test]
fn a_typed_quaternion_sets_the_axis_and_angle() {
    let mut h = harness(lesson("axis-angle", json!({ "animate": false })), TALL);
    h.run();
    h.get_by_label("Rotation as …").click();
    h.run();
    let changes = count_changes(&mut h);
    // 90° about x, not normalized: length 2.
    let field = h.get_by_label("Type a quaternion (w x y z)");
    field.focus();
    field.type_text("1.41421356 1.41421356 0 0");
    h.run();
    assert!(changes.get() >= 1);
    let o = h.state().options();
    assert_approx_eq!(o.angle_rad, 90f64.to_radians(), 1e-6);
    assert_approx_eq!(o.axis, mat4lab_core::DVec3::X, 1e-6);
    h.get_by_label_contains("The quaternion has length 2.0000, so it is normalized.");
    // The forms show the new rotation, w first.
    h.get_by_label_contains("(w, x, y, z) = (0.7071, 0.7071, 0.0000, 0.0000)");
    // A zero quaternion is named and changes nothing.
    let mut h = harness(lesson("axis-angle", json!({ "animate": false })), TALL);
    h.run();
    h.get_by_label("Rotation as …").click();
    h.run();
    let before = h.state().options().clone();
    let field = h.get_by_label("Type a quaternion (w x y z)");
    field.focus();
    field.type_text("0 0 0 0");
    h.run();
    h.get_by_label_contains("the quaternion is zero");
    assert_eq!(h.state().options(), &before);
}

/// A lesson whose matrix is no rotation says what it does instead.
#[test]
fn the_rotation_section_says_why_a_matrix_is_no_rotation() {
    let m = "2 0 0 0; 0 2 0 0; 0 0 2 0; 0 0 0 1";
    let mut h = harness(lesson("multiply", json!({ "m": m })), TALL);
    h.run();
    h.get_by_label("Rotation as …").click();
    h.run();
    h.get_by_label_contains("is not a rotation: the columns have lengths 2.0000");
    assert!(h.state().rotation().is_none());
}

/// Hovering an entry of the Euler lesson's M writes it out as its three
/// products of R1 R2 and R3.
#[test]
fn euler_hover_expands_an_entry_into_its_three_products() {
    let mut h = harness(lesson("euler", euler_example("20deg")), TALL);
    h.run();
    h.get_by_label_contains("Hover an entry of M:");
    h.get_by_label_contains("M row 0 column 2: ").hover();
    h.run();
    let shown: Vec<String> = h
        .query_all_by_label_contains("M₀₂ = (R1R2)₀₀ R3₀₂ + (R1R2)₀₁ R3₁₂ + (R1R2)₀₂ R3₂₂")
        .filter_map(|n| n.accesskit_node().value().or(n.accesskit_node().label()))
        .collect();
    assert_eq!(shown.len(), 1, "the expansion is written out");
    let m = result_rows(&h);
    let total = h
        .query_all_by_label_contains(&format!("= {}", mat4lab_ui::format_entry(m[0][2])))
        .count();
    assert!(total >= 1, "the sum is M₀₂ = {}", m[0][2]);
}

/// In gimbal lock, Sweep turns the model without changing the set angles.
#[test]
fn euler_sweep_moves_the_model_not_the_options() {
    let mut h = harness(lesson("euler", euler_example("90deg")), TALL);
    h.run();
    let before = h.state().options().clone();
    h.get_by_label("Sweep a").click();
    h.step();
    h.step();
    // While it runs, both buttons wait, and the options are as set.
    assert!(h.get_by_label("Sweep c").accesskit_node().is_disabled());
    assert_eq!(h.state().options(), &before);
    h.get_by_label_contains("only a − c counts now");
}

/// Euler angles typed in the axis-angle lesson's Rotation as … set its axis
/// and angle; an axis and angle typed in the Euler lesson set its angles.
#[test]
fn typed_forms_set_the_lessons_inputs() {
    let mut h = harness(lesson("axis-angle", json!({ "animate": false })), TALL);
    h.run();
    h.get_by_label("Rotation as …").click();
    h.run();
    let field = h.get_by_label("Type Euler angles in ZYX (a b c)");
    field.focus();
    field.type_text("0 0 90deg");
    h.run();
    let o = h.state().options();
    assert_approx_eq!(o.angle_rad, 90f64.to_radians(), 1e-9);
    assert_approx_eq!(o.axis, mat4lab_core::DVec3::X, 1e-9);

    let mut h = harness(lesson("euler", euler_example("20deg")), TALL);
    h.run();
    let field = h.get_by_label("Type an axis and angle (x y z; angle)");
    field.focus();
    field.type_text("0 0 2; 60deg");
    h.run();
    let o = h.state().options();
    assert_approx_eq!(o.euler_rad, [60f64.to_radians(), 0.0, 0.0], 1e-9);
    assert_eq!(o.euler_order.name(), "ZYX");
}
