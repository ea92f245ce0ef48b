//! The controls added for issue #4, through the accessibility tree on
//! lavapipe: the settings menu (theme, degrees or radians, saving the view as
//! PNG), the copy menu of every 4 × 4 grid, and the explore lesson's matrix and
//! basis steps and its smooth replay.

mod common;

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use common::{harness, lesson, shown_entry};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use mat4lab_core::assert_approx_eq;
use mat4lab_core::export::{ExportFormat, export};
use mat4lab_core::options::{AngleUnit, Theme};
use mat4lab_test_support::copied_texts;
use mat4lab_ui::Mat4LabApp;
use serde_json::json;

const BIG: [f32; 2] = [1100.0, 720.0];
const SMALL: [f32; 2] = [600.0, 400.0];

/// Entries are shown with 3 decimals.
const SHOWN_TOL: f64 = 5e-4;

/// Counts the calls of the app's change listener.
fn count_changes(h: &mut Harness<'static, Mat4LabApp>) -> Rc<Cell<usize>> {
    let count = Rc::new(Cell::new(0));
    let c = Rc::clone(&count);
    h.state_mut()
        .set_on_change(Box::new(move |_| c.set(c.get() + 1)));
    count
}

/// Opens the settings menu in the top bar (unless it is open) and clicks `item`.
fn settings(h: &mut Harness<'static, Mat4LabApp>, item: &str) {
    if h.query_by_label(item).is_none() {
        h.get_by_label("Settings ▾").click();
        h.run();
    }
    h.get_by_label(item).click();
    h.run();
}

/// The text of the field labelled `label`.
fn field_text(h: &Harness<'_, Mat4LabApp>, label: &str) -> String {
    h.get_by_label(label)
        .accesskit_node()
        .value()
        .unwrap_or_default()
}

#[test]
fn angle_unit_switch_rewrites_the_shown_angles_and_the_option() {
    let mut h = harness(common::still([0.0, 0.0, 1.0], "30deg"), BIG);
    h.run();
    let changes = count_changes(&mut h);
    assert_eq!(field_text(&h, "Angle"), "30°");
    h.get_by_label_contains("α = 30.0° (0.5236 rad)");

    settings(&mut h, "Radians");
    assert_eq!(h.state().options().angle_unit, AngleUnit::Rad);
    assert_eq!(h.state().options().to_json()["angle_unit"], json!("rad"));
    assert_eq!(changes.get(), 1);
    assert_eq!(field_text(&h, "Angle"), "0.5236");
    h.get_by_label_contains("α = 0.5236 rad (30.0°)");
    // The angle itself did not move.
    assert_approx_eq!(h.state().options().angle_rad, std::f64::consts::FRAC_PI_6);

    // Typed input still takes degrees with a unit, and radians.
    h.get_by_label("Angle").set_text_value_accesskit("45deg");
    h.run();
    assert_approx_eq!(h.state().options().angle_rad, std::f64::consts::FRAC_PI_4);
    h.get_by_label("Angle").set_text_value_accesskit("pi/2");
    h.run();
    assert_approx_eq!(h.state().options().angle_rad, std::f64::consts::FRAC_PI_2);
    assert_approx_eq!(shown_entry(&h, "M", 0, 1), -1.0, SHOWN_TOL);

    settings(&mut h, "Degrees");
    assert_eq!(h.state().options().angle_unit, AngleUnit::Deg);
    assert_eq!(field_text(&h, "Angle"), "90°");
    assert_eq!(changes.get(), 4);
}

#[test]
fn angle_unit_applies_to_explore_steps() {
    let steps = json!({ "steps": [{ "kind": "axis-angle", "axis": "0 0 1", "angle": "90deg" }] });
    let mut h = harness(lesson("explore", steps), BIG);
    h.run();
    assert_eq!(field_text(&h, "Step 1 angle"), "90°");
    settings(&mut h, "Radians");
    assert_eq!(field_text(&h, "Step 1 angle"), "1.5708");
}

#[test]
fn theme_switch_sets_the_option_and_the_visuals() {
    let mut h = harness(lesson("axis-angle", json!({ "theme": "light" })), BIG);
    h.run();
    assert!(!h.ctx.global_style().visuals.dark_mode);
    let changes = count_changes(&mut h);

    settings(&mut h, "Dark");
    assert_eq!(h.state().options().theme, Theme::Dark);
    assert_eq!(h.state().options().to_json()["theme"], json!("dark"));
    assert!(h.ctx.global_style().visuals.dark_mode);
    assert_eq!(changes.get(), 1);
    h.snapshot("settings_dark");

    settings(&mut h, "Light");
    assert_eq!(h.state().options().theme, Theme::Light);
    assert!(!h.ctx.global_style().visuals.dark_mode);
    assert_eq!(changes.get(), 2);
}

#[test]
fn copy_menu_puts_the_matrix_on_the_clipboard_in_each_format() {
    let mut h = harness(common::still([0.0, 0.0, 1.0], "90deg"), BIG);
    h.run();
    let Some(m) = h.state().options().result() else {
        panic!("the axis-angle lesson has a matrix");
    };
    for (format, name) in [
        (ExportFormat::Latex, "LaTeX"),
        (ExportFormat::NumPy, "NumPy"),
        (ExportFormat::Wgsl, "WGSL"),
    ] {
        h.get_by_label("Copy M").click();
        h.run();
        h.get_by_label(format.label()).click();
        h.step();
        let Ok(expected) = export(&m, format) else {
            panic!("M exports");
        };
        assert_eq!(copied_texts(h.output()), [expected], "{name}");
        h.run();
        h.get_by_label(&format!("Copied M as {name}"));
    }
    h.snapshot("copied_flash");
    // The LaTeX is the rotation's: row 0 is cos, −sin, 0, 0.
    h.get_by_label("Copy M").click();
    h.run();
    h.get_by_label(ExportFormat::Latex.label()).click();
    h.step();
    let latex = copied_texts(h.output()).concat();
    assert!(latex.contains("\\begin{bmatrix}"), "{latex}");
    assert!(latex.contains("& -1.0 &"), "{latex}");
}

#[test]
fn copy_menu_can_round_to_the_shown_decimals() {
    let mut h = harness(common::still([0.0, 0.0, 1.0], "30deg"), BIG);
    h.run();
    h.get_by_label("Copy M").click();
    h.run();
    h.get_by_label(ExportFormat::Rows.label()).click();
    h.step();
    // Every bit by default: cos 30° in full.
    let full = copied_texts(h.output()).concat();
    assert!(
        full.starts_with("0.8660254037844387 -0.49999999999999994 "),
        "{full}"
    );
    h.run();
    h.get_by_label("Copy M").click();
    h.run();
    h.get_by_label("Rounded to 3 decimals, as shown").click();
    h.run();
    if h.query_by_label(ExportFormat::Rows.label()).is_none() {
        h.get_by_label("Copy M").click();
        h.run();
    }
    h.get_by_label(ExportFormat::Rows.label()).click();
    h.step();
    assert_eq!(
        copied_texts(h.output()),
        ["0.866 -0.5 0.0 0.0; 0.5 0.866 0.0 0.0; 0.0 0.0 1.0 0.0; 0.0 0.0 0.0 1.0"]
    );
    // The choice holds for every grid: U, 3 × 3, rounded too.
    h.run();
    h.get_by_label("Copy sin α U").click();
    h.run();
    h.get_by_label(ExportFormat::Csv.label()).click();
    h.step();
    assert_eq!(
        copied_texts(h.output()),
        ["0.0,-0.5,0.0\n0.5,0.0,0.0\n0.0,0.0,0.0"]
    );
}

#[test]
fn copy_menu_of_a_3x3_grid_offers_the_formats_of_any_shape() {
    let mut h = harness(common::still([0.0, 0.0, 1.0], "90deg"), BIG);
    h.run();
    h.get_by_label("Copy U").click();
    h.run();
    // mat4 constructors do not fit a 3 × 3 matrix.
    assert!(h.query_by_label(ExportFormat::Glsl.label()).is_none());
    h.get_by_label(ExportFormat::NumPy.label()).click();
    h.step();
    // U of the axis z: the cross product z × ·, three rows of three (every
    // bit kept, so a zero may be written −0.0).
    let numpy = copied_texts(h.output()).concat();
    assert!(numpy.starts_with("# row-major"), "{numpy}");
    assert!(
        numpy.contains("    [0.0, -1.0, 0.0],\n    [1.0, 0.0, "),
        "{numpy}"
    );
    assert_eq!(numpy.matches("    [").count(), 3, "{numpy}");
    assert_eq!(numpy.matches(", ").count(), 6, "{numpy}");
    h.run();
    h.get_by_label("Copied U as NumPy");
}

#[test]
fn copy_menu_of_an_editable_grid_copies_the_values_in_use() {
    let m = [
        [1.0, 2.0, 3.0, 4.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut h = harness(lesson("multiply", json!({ "m": m })), BIG);
    h.run();
    h.get_by_label("Copy M").click();
    h.run();
    h.get_by_label(ExportFormat::NumPy.label()).click();
    h.step();
    let numpy = copied_texts(h.output()).concat();
    assert!(numpy.contains("[1.0, 2.0, 3.0, 4.0],"), "{numpy}");
    // Every 4 × 4 grid has one: MN too.
    h.get_by_label("Copy MN");
}

/// What the PNG sink received: width, height, RGBA bytes.
type Saved = (u32, u32, Vec<u8>);

#[test]
fn save_view_as_png_hands_the_view_to_the_sink() {
    let mut h = harness(common::still([1.0, 1.0, 0.0], "40deg"), BIG);
    h.run();
    // No sink, no button.
    h.get_by_label("Settings ▾").click();
    h.run();
    assert!(h.query_by_label("Save view as PNG").is_none());
    h.get_by_label("Settings ▾").click();
    h.run();

    let saved: Rc<RefCell<Vec<Saved>>> = Rc::default();
    let sink = Rc::clone(&saved);
    h.state_mut().set_png_sink(Box::new(move |w, h, rgba| {
        sink.borrow_mut().push((w, h, rgba))
    }));
    let view = h.get_by_label_contains("3D view").rect();
    assert!(
        !h.state().saving_view(),
        "nothing under way before the press"
    );
    if h.query_by_label("Save view as PNG").is_none() {
        h.get_by_label("Settings ▾").click();
        h.run();
    }
    h.get_by_label("Save view as PNG").click();
    h.step();
    assert!(h.state().saving_view(), "under way once pressed");
    for _ in 0..4 {
        if !saved.borrow().is_empty() {
            break;
        }
        h.run();
    }
    let saved = saved.borrow();
    assert_eq!(saved.len(), 1, "the sink is called once");
    let (w, ht, rgba) = &saved[0];
    assert_eq!(rgba.len(), (*w as usize) * (*ht as usize) * 4);
    // The view's size (kittest draws at 1 pixel per point).
    let ppp = h.ctx.pixels_per_point();
    assert_approx_eq!(f64::from(*w), f64::from(view.width() * ppp), 1.0);
    assert_approx_eq!(f64::from(*ht), f64::from(view.height() * ppp), 1.0);
    // Not a blank image: many pixels differ from the corner (the background),
    // and the model's face colors make many distinct colors.
    let corner = &rgba[0..4];
    let differ = rgba.chunks_exact(4).filter(|p| *p != corner).count();
    assert!(
        differ * 20 > (*w as usize) * (*ht as usize),
        "only {differ} pixels differ from the background"
    );
    let mut colors: Vec<&[u8]> = rgba.chunks_exact(4).collect();
    colors.sort_unstable();
    colors.dedup();
    assert!(colors.len() > 50, "only {} colors", colors.len());
    assert!(rgba.chunks_exact(4).all(|p| p[3] == 255), "opaque");
    h.get_by_label_contains("Saved the view as PNG");
    assert!(!h.state().saving_view(), "done once the sink has it");
}

#[test]
fn settings_fit_the_small_embed() {
    let mut h = harness(common::still([0.0, 0.0, 1.0], "30deg"), SMALL);
    h.state_mut().set_png_sink(Box::new(|_, _, _| {}));
    h.run();
    let bar = h.get_by_label("Settings ▾").rect();
    assert!(bar.max.x <= SMALL[0], "{bar:?}");
    h.get_by_label("Settings ▾").click();
    h.run();
    for item in [
        "Auto",
        "Light",
        "Dark",
        "Degrees",
        "Radians",
        "Save view as PNG",
        "About Mat4 Lab",
        "Third-party notices",
    ] {
        let r = h.get_by_label(item).rect();
        assert!(
            r.max.x <= SMALL[0] && r.max.y <= SMALL[1],
            "{item} at {r:?}"
        );
    }
    h.snapshot("settings_menu_600x400");
}

#[test]
fn about_names_the_version_and_license_and_links_the_notices() {
    let mut h = harness(common::still([0.0, 0.0, 1.0], "30deg"), SMALL);
    let url = "https://school.example/mat4lab/THIRD-PARTY-NOTICES.html";
    h.state_mut()
        .set_notices(mat4lab_ui::Notices::Url(url.to_owned()));
    h.run();
    h.get_by_label("Settings ▾").click();
    h.run();
    h.get_by_label("About Mat4 Lab");
    h.get_by_label(&format!("Version {}", env!("CARGO_PKG_VERSION")));
    h.get_by_label("License: MIT OR Apache-2.0");
    h.get_by_label("Third-party notices").click();
    h.step();
    let opened: Vec<(String, bool)> = h
        .output()
        .platform_output
        .commands
        .iter()
        .filter_map(|c| match c {
            egui::OutputCommand::OpenUrl(o) => Some((o.url.clone(), o.new_tab)),
            _ => None,
        })
        .collect();
    assert_eq!(opened, [(url.to_owned(), true)], "in a new tab");
}

#[test]
fn about_shows_the_notices_path_where_no_browser_opens() {
    let mut h = harness(common::still([0.0, 0.0, 1.0], "30deg"), SMALL);
    let path = "/opt/mat4lab/THIRD-PARTY-NOTICES.html";
    h.state_mut()
        .set_notices(mat4lab_ui::Notices::File(path.to_owned()));
    h.run();
    h.get_by_label("Settings ▾").click();
    h.run();
    h.get_by_label("Third-party notices:");
    h.get_by_label(path);
}

fn one_turn() -> serde_json::Value {
    json!({ "steps": [{ "kind": "axis-angle", "axis": "0 0 1", "angle": "90deg" }] })
}

#[test]
fn explore_matrix_step_is_typed_as_rows_and_changes_the_composite() {
    let mut h = harness(lesson("explore", one_turn()), BIG);
    h.run();
    let changes = count_changes(&mut h);
    h.get_by_label("+ Matrix").click();
    h.run();
    let kinds: Vec<&str> = h.state().options().steps.iter().map(|s| s.kind()).collect();
    assert_eq!(kinds, ["axis-angle", "matrix"]);
    assert_eq!(
        field_text(&h, "Step 2 matrix"),
        "1 0.5 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1"
    );
    // Stretch x by 2 after the quarter turn: y (the turned x) is untouched,
    // the turned y (−x) doubles.
    h.get_by_label("Step 2 matrix")
        .set_text_value_accesskit("2 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1");
    h.run();
    assert_eq!(changes.get(), 2);
    assert_approx_eq!(shown_entry(&h, "Composite", 0, 1), -2.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "Composite", 1, 0), 1.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "S2", 0, 0), 2.0, SHOWN_TOL);

    // Bad text: marked, and the last good matrix stays.
    let before = h.state().options().clone();
    h.get_by_label("Step 2 matrix")
        .set_text_value_accesskit("1 2 3");
    h.run();
    h.get_by_label_contains("⚠ Step 2 matrix:");
    assert_eq!(h.state().options(), &before);
    assert_eq!(changes.get(), 2);
    // A singular matrix is a fine step (only its undo would fail).
    h.get_by_label("Step 2 matrix")
        .set_text_value_accesskit("0 0 0 0; 0 0 0 0; 0 0 0 0; 0 0 0 1");
    h.run();
    assert_eq!(changes.get(), 3);
    assert!(h.query_by_label_contains("⚠ Step 2 matrix:").is_none());
}

#[test]
fn explore_basis_step_is_edited_pair_by_pair() {
    let mut h = harness(lesson("explore", json!({ "steps": [] })), BIG);
    h.run();
    h.get_by_label("+ Basis").click();
    h.run();
    assert_eq!(field_text(&h, "Step 1 a"), "0 1 0");
    let before = h.state().options().clone();
    // a = z clashes with b = z: marked, nothing changes.
    h.get_by_label("Step 1 a").set_text_value_accesskit("0 0 1");
    h.run();
    h.get_by_label_contains("⚠ Step 1 a:");
    assert_eq!(h.state().options(), &before);
    // b = x completes the pair: both go in, and the mark clears.
    h.get_by_label("Step 1 b").set_text_value_accesskit("1 0 0");
    h.run();
    assert!(h.query_by_label_contains("⚠ Step 1").is_none());
    assert_eq!(
        h.state().options().steps[0],
        mat4lab_core::pipeline::Step::Basis {
            u: glam::DVec3::X,
            v: glam::DVec3::Y,
            a: glam::DVec3::Z,
            b: glam::DVec3::X,
        }
    );
    // Column 0 of the composite is a, column 1 is b.
    assert_approx_eq!(shown_entry(&h, "Composite", 2, 0), 1.0, SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "Composite", 0, 1), 1.0, SHOWN_TOL);
}

#[test]
fn explore_replay_moves_the_model_smoothly_through_each_step() {
    // No lesson text, so the replay and its matrix are in view.
    let steps = json!({ "panels": "matrix view", "steps": [
        { "kind": "axis-angle", "axis": "0 0 1", "angle": "90deg" },
        { "kind": "translate", "translation": "1 0 0" },
    ]});
    let mut h = harness(lesson("explore", steps), BIG);
    h.run();
    assert!(h.query_by_label_contains("Model now row").is_none());
    h.get_by_label("▶ Replay step by step").click();
    // Each step() is a quarter second; watch the model's matrix frame by frame.
    let mut turning = Vec::new();
    let mut moving = Vec::new();
    for _ in 0..10 {
        h.step();
        // A new grid's first frame only measures it: no entries in the tree yet.
        if h.query_by_label_contains("Model now row 0 column 0: ")
            .is_none()
        {
            continue;
        }
        let (c, s) = (
            shown_entry(&h, "Model now", 0, 0),
            shown_entry(&h, "Model now", 1, 0),
        );
        let x = shown_entry(&h, "Model now", 0, 3);
        // A rotation all along the way: cos² + sin² = 1 (not a blend of matrices).
        assert_approx_eq!(c * c + s * s, 1.0, 1e-2);
        if 0.05 < s && s < 0.95 {
            // During the turn nothing has moved yet (S₁ happens first).
            assert_approx_eq!(x, 0.0, SHOWN_TOL);
            turning.push(s);
        }
        if 0.05 < x && x < 0.95 {
            // During the move the turn is complete.
            assert_approx_eq!(s, 1.0, SHOWN_TOL);
            moving.push(x);
        }
    }
    assert!(!turning.is_empty(), "no frame in the middle of the turn");
    assert!(!moving.is_empty(), "no frame in the middle of the move");
    assert!(turning.windows(2).all(|w| w[0] < w[1]), "{turning:?}");
    assert!(moving.windows(2).all(|w| w[0] < w[1]), "{moving:?}");
    // It ends at the composite and stops.
    for _ in 0..8 {
        h.step();
    }
    assert!(h.query_by_label_contains("Model now row").is_none());
    h.get_by_label("▶ Replay step by step");
}

#[test]
fn explore_undo_step_edits_the_step_it_undoes() {
    let steps = json!({ "steps": [
        { "kind": "axis-angle", "axis": "0 0 1", "angle": "90deg" },
        { "kind": "inverse", "of": { "kind": "axis-angle", "axis": "0 0 1", "angle": "90deg" } },
    ]});
    let mut h = harness(lesson("explore", steps), BIG);
    h.run();
    h.get_by_label_contains("S₂: undo (turn by 90° about an axis)");
    assert_approx_eq!(shown_entry(&h, "Composite", 0, 0), 1.0, SHOWN_TOL);
    // Undo only half of the turn: 45° are left.
    assert_eq!(field_text(&h, "Step 2 angle"), "90°");
    h.get_by_label("Step 2 angle")
        .set_text_value_accesskit("45deg");
    h.run();
    let step = &h.state().options().steps[1];
    assert_eq!(step.kind(), "inverse");
    let half = std::f64::consts::FRAC_PI_4;
    assert_approx_eq!(shown_entry(&h, "Composite", 0, 0), half.cos(), SHOWN_TOL);
    assert_approx_eq!(shown_entry(&h, "Composite", 1, 0), half.sin(), SHOWN_TOL);
    h.get_by_label_contains("S₂: undo (turn by 45° about an axis)");
    // A zero axis is rejected by the core, marked, and nothing changes.
    let before = h.state().options().clone();
    h.get_by_label("Step 2 axis")
        .set_text_value_accesskit("0 0 0");
    h.run();
    h.get_by_label_contains("⚠ Step 2 axis:");
    assert_eq!(h.state().options(), &before);
}

#[test]
fn text_view_is_offered_where_the_shell_shows_it_and_sets_the_option() {
    // The desktop shows no text view: no entry.
    let mut h = harness(common::still([0.0, 0.0, 1.0], "30deg"), BIG);
    h.run();
    h.get_by_label("Settings ▾").click();
    h.run();
    assert!(
        h.query_by_label("Text view").is_none(),
        "no Text view without a shell that shows it"
    );

    let mut h = harness(common::still([0.0, 0.0, 1.0], "30deg"), BIG);
    h.state_mut().set_text_view_available();
    h.run();
    let changes = count_changes(&mut h);
    settings(&mut h, "Text view");
    assert!(h.state().options().text_view);
    assert_eq!(h.state().options().to_json()["text_view"], json!(true));
    assert_eq!(changes.get(), 1);
    settings(&mut h, "Text view");
    assert!(!h.state().options().text_view);
    assert_eq!(changes.get(), 2);
}
