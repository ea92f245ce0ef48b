//! The command line without a window: `--screenshot` on lavapipe, bad arguments,
//! state files, `--help`.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use common::{assert_failed_saying, run, scratch_dir, text};
use mat4lab_core::options::{KEYS, Options};
use mat4lab_core::{DVec3, assert_approx_eq};
use mat4lab_render::{MODEL_MARKERS, OrbitCamera, background_color, project_to_screen};
use mat4lab_test_support::{Hue, hue_around};
use serde_json::json;
use std::path::Path;

/// Runs a `--screenshot` into `dir` and returns the image, asserting success.
fn screenshot(dir: &Path, name: &str, args: &[&str]) -> image::RgbaImage {
    let out = dir.join(name);
    let out_arg = out.to_str().expect("a UTF-8 path");
    let mut all = args.to_vec();
    all.extend(["--screenshot", out_arg]);
    let output = run(&all);
    assert!(
        output.status.success(),
        "{all:?}: {:?}\nstderr: {}",
        output.status,
        text(&output.stderr)
    );
    let stdout = text(&output.stdout);
    assert!(
        stdout.contains("wrote") && stdout.contains("llvmpipe"),
        "{stdout}"
    );
    image::open(&out).expect("a PNG").to_rgba8()
}

#[test]
fn screenshot_axis_angle_90deg_about_z_puts_the_red_x_marker_where_it_projects() {
    let dir = scratch_dir("semantic");
    // A wide size, not the reference's, so the aspect ratio is exercised too.
    let size = [640, 360];
    let image = screenshot(
        &dir,
        "z90.png",
        &[
            "--lesson",
            "axis-angle",
            "--axis",
            "0,0,1",
            "--angle",
            "90deg",
            "--size",
            "640x360",
        ],
    );
    assert_eq!(image.dimensions(), (size[0], size[1]));

    let camera = OrbitCamera::default();
    let mut options = Options::default();
    options
        .set_all([("axis", &json!("0 0 1")), ("angle", &json!("90deg"))])
        .expect("valid options");
    let world_from_model = options.result().expect("a result");
    // 90° about z sends +x to +y: the red x tip sits where the y tip was, and the
    // green y tip points along −x.
    assert_approx_eq!(
        world_from_model.transform_point3(MODEL_MARKERS[0]),
        MODEL_MARKERS[1]
    );
    let at = |point: DVec3| project_to_screen(&camera, size, point).expect("in front");
    let red_tip = at(world_from_model.transform_point3(MODEL_MARKERS[0]));
    let green_tip = at(world_from_model.transform_point3(MODEL_MARKERS[1]));
    assert_eq!(hue_around(&image, red_tip), Hue::Red, "the +x marker");
    assert_eq!(hue_around(&image, green_tip), Hue::Green, "the +y marker");
    // The unrotated +x place shows no red marker ball any more (only the thin
    // red world x axis passes there).
    let old_red = at(MODEL_MARKERS[0]);
    let red_near_old = mat4lab_test_support::count_hue(&image, old_red, Hue::Red);
    assert!(
        red_near_old < 20,
        "{red_near_old} of 25 red at the old +x place"
    );
    // The default theme (auto) renders on the dark background.
    let corner = image.get_pixel(2, 2).0;
    let dark = background_color(true).map(|c| (c * 255.0).round());
    for k in 0..3 {
        assert_approx_eq!(f64::from(corner[k]), f64::from(dark[k]), 2.0);
    }
}

#[test]
fn screenshot_matches_the_reference_image() {
    // Tolerances are explained at mat4lab_test_support::CHANNEL_TOLERANCE and
    // MAX_DIFFERING_FRACTION.
    let dir = scratch_dir("reference");
    let image = screenshot(
        &dir,
        "homogeneous.png",
        &[
            "--lesson",
            "homogeneous",
            "--axis",
            "1 1 0",
            "--angle",
            "pi/3",
            "--translation",
            "0.5 0 -0.5",
            "--theme",
            "light",
            "--size",
            "320x240",
        ],
    );
    mat4lab_test_support::assert_matches_reference(
        env!("CARGO_MANIFEST_DIR"),
        "homogeneous_light_320x240",
        &image,
    );
}

#[test]
fn screenshot_defaults_to_1280x720() {
    let dir = scratch_dir("default-size");
    let image = screenshot(&dir, "default.png", &[]);
    assert_eq!(image.dimensions(), (1280, 720));
}

#[test]
fn bad_arguments_exit_nonzero_and_say_what_was_wrong() {
    let dir = scratch_dir("bad");
    let missing = dir.join("no-such-dir").join("state.json");
    let invalid_json = dir.join("invalid.json");
    std::fs::write(&invalid_json, "{\"lesson\": ").expect("write");
    let bad_option = dir.join("bad-option.json");
    std::fs::write(
        &bad_option,
        r#"{"lesson": "axis-angle", "axis": [0, 0, 0]}"#,
    )
    .expect("write");
    let not_object = dir.join("list.json");
    std::fs::write(&not_object, "[1, 2]").expect("write");
    let out = dir.join("never.png");
    let out = out.to_str().expect("UTF-8");
    let path = |p: &Path| p.to_str().expect("UTF-8").to_owned();
    let (missing, invalid_json, bad_option, not_object) = (
        path(&missing),
        path(&invalid_json),
        path(&bad_option),
        path(&not_object),
    );
    let dir_arg = path(&dir);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--colour", "red"], "unknown option --colour"),
        (vec!["--angle"], "--angle needs a value"),
        (
            vec!["--axis", "0,0,0"],
            "option 'axis': the axis has length 0",
        ),
        (vec!["--angle", "NaN"], "option 'angle': unknown name 'NaN'"),
        (vec!["--axis", "NaN 0 1"], "option 'axis'"),
        (vec!["--angle", "1e999"], "option 'angle'"),
        (vec!["--size", "0x0"], "between 1 and 8192"),
        (vec!["--size", "99999x1"], "between 1 and 8192"),
        (vec!["--size", "abc"], "WIDTHxHEIGHT"),
        (vec!["--state", &missing], "cannot read the state file"),
        (vec!["--state", &dir_arg], "cannot read the state file"),
        (vec!["--state", &invalid_json], "not valid JSON"),
        (vec!["--state", &bad_option], "option 'axis'"),
        (vec!["--state", &not_object], "expected a JSON object"),
        (
            vec!["--theme", "<b>dark</b>"],
            "expected auto, light, dark or contrast, got \"<b>dark</b>\"",
        ),
        (
            vec!["--lesson", "<script>alert(1)</script>"],
            "unknown lesson \"<script>alert(1)</script>\"",
        ),
        (
            vec!["--lesson", "\u{1b}]0;pwned\u{7}"],
            "\\u{1b}]0;pwned\\u{7}",
        ),
        (vec!["axis-angle"], "unexpected argument 'axis-angle'"),
        (
            vec!["--angle", "1", "--angle", "2"],
            "--angle is given twice",
        ),
        (
            vec!["--translation", "1 2 3"],
            "does not apply to the lesson axis-angle",
        ),
        (
            vec!["--quit-after-frames", "many"],
            "--quit-after-frames expects",
        ),
    ];
    for (args, needle) in cases {
        let mut all = args.clone();
        all.extend(["--screenshot", out]);
        let output = run(&all);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("mat4lab-desktop: "),
            "{args:?}: {stderr}"
        );
        assert!(
            stderr.contains(needle),
            "{args:?}: wanted {needle:?} in {stderr}"
        );
        assert!(
            !stderr.contains('\u{1b}'),
            "{args:?}: raw escape in {stderr:?}"
        );
        assert!(output.stdout.is_empty(), "{args:?}");
        assert!(!Path::new(out).exists(), "{args:?} wrote a file");
    }
}

#[test]
fn a_failed_run_exits_1() {
    let dir = scratch_dir("fail");
    let out = dir.join("no-such-dir").join("x.png");
    let output = run(&[
        "--screenshot",
        out.to_str().expect("UTF-8"),
        "--size",
        "8x8",
    ]);
    assert_failed_saying(&output, "writing the PNG");
}

#[test]
fn a_state_file_round_trips_to_the_same_picture() {
    let dir = scratch_dir("state");
    let args = [
        "--lesson",
        "axis-angle",
        "--axis",
        "0.2 1 0.3",
        "--angle",
        "1/3",
        "--theme",
        "dark",
        "--size",
        "200x150",
    ];
    let direct = screenshot(&dir, "direct.png", &args);

    // --save-state writes exactly the options the arguments give.
    let saved = dir.join("saved.json");
    let mut save_args = args.to_vec();
    save_args.extend(["--save-state", saved.to_str().expect("UTF-8")]);
    let output = run(&save_args);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let mut expected = Options::default();
    expected
        .set_all([
            ("axis", &json!("0.2 1 0.3")),
            ("angle", &json!("1/3")),
            ("theme", &json!("dark")),
        ])
        .expect("valid");
    let saved_text = std::fs::read_to_string(&saved).expect("the state file");
    let back = Options::from_json(&saved_text).expect("a valid state");
    assert_eq!(back, expected);
    assert_eq!(back.angle_rad.to_bits(), expected.angle_rad.to_bits());

    // A state written by the core (the web's state()) opens to the same pixels.
    let written = dir.join("written.json");
    std::fs::write(&written, expected.to_json().to_string()).expect("write");
    for state in [&saved, &written] {
        let from_state = screenshot(
            &dir,
            "from-state.png",
            &[
                "--state",
                state.to_str().expect("UTF-8"),
                "--size",
                "200x150",
            ],
        );
        assert!(
            from_state == direct,
            "{} renders differently",
            state.display()
        );
    }

    // Options after --state apply on top of it.
    let turned = screenshot(
        &dir,
        "turned.png",
        &[
            "--state",
            saved.to_str().expect("UTF-8"),
            "--angle",
            "90deg",
            "--size",
            "200x150",
        ],
    );
    assert!(turned != direct);
}

#[test]
fn help_lists_every_option_and_flag() {
    let output = run(&["--help"]);
    assert!(output.status.success());
    let help = text(&output.stdout);
    for key in KEYS.iter() {
        assert!(help.contains(&format!("--{key}")), "--{key} in {help}");
    }
    for flag in [
        "--state FILE",
        "--save-state FILE",
        "--screenshot FILE",
        "--window-screenshot FILE",
        "--size WxH",
        "--no-restore",
        "--quit-after-frames N",
        "--help",
        "XDG_CONFIG_HOME",
        "mat4lab-desktop --lesson axis-angle --axis 0,0,1 --angle 30deg",
    ] {
        assert!(help.contains(flag), "{flag} in {help}");
    }
}
