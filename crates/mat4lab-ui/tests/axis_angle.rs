//! The axis-angle lesson through the accessibility tree, rendered on lavapipe.

mod common;

use common::{harness, shown_entry, still};
use egui_kittest::kittest::Queryable as _;
use mat4lab_core::assert_approx_eq;

/// Entries are shown with 3 decimals, so they match the core to half a unit in
/// the last place.
const SHOWN_TOL: f64 = 5e-4;

#[test]
fn typed_angle_updates_every_entry_of_m() {
    let mut h = harness(still([0.0, 0.0, 1.0], "30deg"), [1100.0, 720.0]);
    h.run();
    assert_approx_eq!(
        shown_entry(&h, "M", 0, 0),
        (30f64).to_radians().cos(),
        SHOWN_TOL
    );

    h.get_by_label("Angle").set_text_value_accesskit("45deg");
    h.run();

    let expected = h
        .state()
        .matrix_rows()
        .unwrap_or_else(|| panic!("axis-angle has a matrix"));
    assert_approx_eq!(h.state().options().angle_rad, std::f64::consts::FRAC_PI_4);
    for (i, row) in expected.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert_approx_eq!(shown_entry(&h, "M", i, j), *v, SHOWN_TOL);
        }
    }
    let s = std::f64::consts::FRAC_1_SQRT_2;
    assert_approx_eq!(shown_entry(&h, "M", 0, 1), -s, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "M", 1, 0), s, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "sin α U", 1, 0), s, SHOWN_TOL);
    assert_approx_eq!(
        shown_entry(&h, "(1 − cos α) U²", 0, 0),
        -(1.0 - s),
        SHOWN_TOL
    );
}

#[test]
fn bad_angle_is_marked_and_the_last_good_value_stays() {
    let mut h = harness(still([0.0, 0.0, 1.0], "30deg"), [1100.0, 720.0]);
    h.run();
    h.get_by_label("Angle")
        .set_text_value_accesskit("30 furlongs");
    h.run();
    assert_approx_eq!(h.state().options().angle_rad, std::f64::consts::FRAC_PI_6);
    h.get_by_label_contains("Angle: unknown name 'furlongs'");
    assert_approx_eq!(
        shown_entry(&h, "M", 0, 0),
        (30f64).to_radians().cos(),
        SHOWN_TOL
    );
}

#[test]
fn zero_axis_is_rejected_and_non_unit_axis_is_normalized_with_a_note() {
    let mut h = harness(still([0.0, 0.0, 1.0], "90deg"), [1100.0, 720.0]);
    h.run();
    h.get_by_label("Axis z").set_text_value_accesskit("0");
    h.run();
    assert_eq!(h.state().options().axis, glam::DVec3::Z);
    assert!(
        !h.get_all_by_label_contains("needs a non-zero direction")
            .collect::<Vec<_>>()
            .is_empty()
    );

    h.get_by_label("Axis z").set_text_value_accesskit("2");
    h.run();
    assert_eq!(h.state().options().axis, glam::DVec3::new(0.0, 0.0, 2.0));
    h.get_by_label_contains("normalized to u = (0.000, 0.000, 1.000)");
    assert_approx_eq!(shown_entry(&h, "M", 1, 0), 1.0, SHOWN_TOL);
}

#[test]
fn play_and_pause_follow_the_animated_angle() {
    let mut options = still([0.0, 0.0, 1.0], "90deg");
    options.animate = true;
    let mut h = harness(options, [1100.0, 720.0]);
    for _ in 0..30 {
        h.step();
    }
    assert!(h.state().is_animating());
    let shown = h.state().shown_angle_rad();
    assert!(
        shown > 0.0 && shown < std::f64::consts::FRAC_PI_2,
        "animated angle {shown}"
    );
    assert_approx_eq!(shown_entry(&h, "M", 0, 0), shown.cos(), SHOWN_TOL);
    // matrix() reports the set angle, not the animated one.
    assert_approx_eq!(
        h.state().matrix_rows().unwrap_or_else(|| panic!("matrix"))[1][0],
        1.0
    );

    h.get_by_label("❚❚ Pause").click();
    h.run();
    assert!(!h.state().is_animating());
    assert_approx_eq!(shown_entry(&h, "M", 1, 0), 1.0, SHOWN_TOL);
}

#[test]
#[allow(clippy::approx_constant)] // 0.5236 is what a student types for π/6, on purpose.
fn typed_radians_are_kept_exactly() {
    let mut h = harness(still([0.0, 0.0, 1.0], "30deg"), [1100.0, 720.0]);
    h.run();
    h.get_by_label("Angle").set_text_value_accesskit("0.5236");
    h.run();
    h.run();
    assert_eq!(h.state().options().angle_rad.to_bits(), 0.5236f64.to_bits());
}

#[test]
fn snapshot_axis_angle() {
    let mut h = harness(still([1.0, 1.0, 1.0], "120deg"), [1100.0, 720.0]);
    h.run();
    h.snapshot("axis_angle_1100x720");
}

#[test]
fn small_layout_still_shows_view_and_matrix() {
    let mut h = harness(still([0.0, 0.0, 1.0], "30deg"), [600.0, 400.0]);
    h.run();
    h.get_by_label("Angle");
    h.get_by_label_contains("3D view");
    h.snapshot("axis_angle_600x400");
}

/// Meshes (each costs five GPU calls in egui-wgpu) and paint callbacks in the harness's last frame.
fn meshes_per_frame(h: &egui_kittest::Harness<'_, mat4lab_ui::Mat4LabApp>) -> (usize, usize) {
    let primitives = last_frame_primitives(h);
    let meshes = primitives
        .iter()
        .filter(|p| matches!(p.primitive, egui::epaint::Primitive::Mesh(_)))
        .count();
    (meshes, primitives.len() - meshes)
}

/// The harness's last frame, tessellated as eframe would before painting it.
fn last_frame_primitives(
    h: &egui_kittest::Harness<'_, mat4lab_ui::Mat4LabApp>,
) -> Vec<egui::ClippedPrimitive> {
    let output = h.output();
    h.ctx
        .tessellate(output.shapes.clone(), output.pixels_per_point)
}

/// The animating lesson at the bench's widget size, a few frames in.
fn animating_at_bench_size() -> egui_kittest::Harness<'static, mat4lab_ui::Mat4LabApp> {
    let mut options = still([1.0, 1.0, 1.0], "120deg");
    options
        .set_all([("animate", &serde_json::json!(true))])
        .unwrap_or_else(|e| panic!("bad test options: {e}"));
    let mut h = harness(options, [960.0, 540.0]);
    h.run_steps(5);
    h
}

#[test]
fn the_animating_lesson_paints_in_few_meshes() {
    // The lesson the bench animates, at the bench's widget size: the text
    // fields' clip rects no longer split the panel into a mesh per field
    // (15 meshes without the clip merging of src/batch.rs, 6 with it: the top
    // bar, the panels' backgrounds and separators, the controls, the view).
    let h = animating_at_bench_size();
    let (meshes, callbacks) = meshes_per_frame(&h);
    assert_eq!(callbacks, 1, "the 3D view is one paint callback");
    assert!(meshes <= 7, "{meshes} meshes in one frame (6 expected)");
}

#[test]
fn the_animating_frame_uploads_few_mesh_bytes() {
    // Every frame of an animation tessellates and uploads all of egui's meshes
    // (20 bytes a vertex, 4 an index). With egui's 6-point widget corners this
    // frame was 127,088 bytes; with 4-point ones (9 points a corner down to 5),
    // 107,768; with brackets instead of a rounded frame around each grid,
    // 98,408. The bound fails if the frames, the corners, or text that stopped
    // being culled off screen, come back.
    let h = animating_at_bench_size();
    let bytes: usize = last_frame_primitives(&h)
        .iter()
        .map(|p| match &p.primitive {
            egui::epaint::Primitive::Mesh(m) => m.vertices.len() * 20 + m.indices.len() * 4,
            egui::epaint::Primitive::Callback(_) => 0,
        })
        .sum();
    assert!(
        bytes <= 102_000,
        "{bytes} bytes of vertices and indices in one animating frame (98,408 expected)"
    );
}
