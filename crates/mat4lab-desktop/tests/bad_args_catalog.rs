//! The catalog of bad inputs (issue #8) on the desktop's command line: the
//! binary is run with one bad `--KEY VALUE` on top of a good saved state and
//! `--save-state`, so that "nothing changed" is checkable: it must exit with
//! status 2, say on stderr which option was wrong and what was expected, and
//! write no state. The same values through the web's ways in are in
//! `mat4lab-core/tests/bad_inputs.rs`; the flags' own errors in `tests/cli.rs`.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use common::{run, scratch_dir, text};
use mat4lab_core::options::Options;
use serde_json::json;
use std::path::Path;

/// Arguments and the text stderr must contain.
type Case = (Vec<String>, &'static str);

fn case(args: &[&str], needle: &'static str) -> Case {
    (args.iter().map(|s| (*s).to_owned()).collect(), needle)
}

fn catalog() -> Vec<Case> {
    let huge = "1".repeat(10_000);
    let singular = r#"[{"kind": "inverse", "of": {"kind": "matrix", "m": "1 2 0 0; 2 4 0 0; 0 0 1 0; 0 0 0 1"}}]"#;
    let steps_33 = json!(vec![
        json!({"kind": "translate", "translation": [1, 0, 0]});
        33
    ])
    .to_string();
    vec![
        case(&["--angle", "NaN"], "option 'angle': unknown name 'NaN'"),
        case(&["--angle", "inf"], "option 'angle': unknown name 'inf'"),
        case(&["--angle", ""], "option 'angle': the field is empty"),
        case(&["--angle", "1e309"], "numbers must be finite"),
        case(&["--angle", "1e308*10"], "expected a finite number"),
        case(&["--angle", "1/0"], "division by zero"),
        case(
            &["--angle", &huge],
            "option 'angle': the text is 10000 characters long; at most 400",
        ),
        case(&["--angle", "30 furlongs"], "unknown name 'furlongs'"),
        case(
            &["--angle=<script>alert(1)</script>"],
            "option 'angle': unexpected '<'",
        ),
        case(&["--axis", "0 0 0"], "option 'axis': the axis has length 0"),
        case(&["--axis", "-0,-0,-0"], "needs a non-zero direction"),
        case(&["--axis", "1e-13 0 0"], "needs a non-zero direction"),
        case(&["--axis", "1 2"], "option 'axis': expected 3 numbers"),
        case(&["--axis", "1 2 3 4"], "expected 3 numbers"),
        case(
            &["--lesson", "trig"],
            "option 'lesson': unknown lesson \"trig\"",
        ),
        case(
            &["--lesson", "<img src=x onerror=alert(1)>"],
            "unknown lesson \"<img src=x onerror=alert(1)>\"",
        ),
        case(
            &["--theme", "<b>dark</b>"],
            "option 'theme': expected auto, light, dark or contrast",
        ),
        case(
            &["--animate", "yes"],
            "option 'animate': expected true or false",
        ),
        case(
            &["--editable", "1"],
            "option 'editable': expected true or false",
        ),
        case(
            &["--panels", "matrix chart"],
            "option 'panels': unknown panel \"chart\"",
        ),
        case(&["--panels", ""], "option 'panels': expected at least one"),
        case(
            &["--translation", "1 2 3"],
            "does not apply to the lesson axis-angle",
        ),
        case(
            &["--lesson", "homogeneous", "--translation", "1 2"],
            "option 'translation': expected 3 numbers",
        ),
        case(
            &[
                "--lesson",
                "inverse",
                "--axis",
                "1 1 1",
                "--translation",
                "1.7e308 1.7e308 1.7e308",
            ],
            "option 'axis, translation': with this value the lesson's matrix overflows",
        ),
        case(
            &["--lesson", "multiply", "--m", "1 0; 0 1"],
            "option 'm': expected 4 rows",
        ),
        case(
            &[
                "--lesson",
                "multiply",
                "--n",
                "1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0",
            ],
            "option 'n': row 3",
        ),
        case(
            &["--lesson", "multiply", "--vector", "1 2 3"],
            "option 'vector': expected 4 numbers",
        ),
        case(
            &[
                "--lesson",
                "multiply",
                "--m",
                "1e308 1e308 1e308 1e308; 0 1 0 0; 0 0 1 0; 0 0 0 1",
            ],
            "option 'm': with this value M N, M v or N v overflows",
        ),
        case(
            &["--lesson", "basis", "--u", "2 0 0"],
            "option 'u': u has length 2, not 1",
        ),
        case(
            &["--lesson", "basis", "--u", "0.7071 0.7071 0"],
            "not 1 (off by",
        ),
        case(
            &["--lesson", "basis", "--v", "1 0 0"],
            "option 'v': u and v are not perpendicular",
        ),
        case(
            &["--lesson", "basis", "--a", "0 1 0", "--b", "0 1 0"],
            "option 'a, b': a and b are not perpendicular",
        ),
        case(
            &["--lesson", "explore", "--steps", singular],
            "option 'steps': step 1 of 1 (inverse): ",
        ),
        case(
            &["--lesson", "explore", "--steps", r#"[{"kind": "shear"}]"#],
            "unknown step kind \"shear\"",
        ),
        case(
            &["--lesson", "explore", "--steps", "[1,"],
            "option 'steps': expected a JSON list of steps",
        ),
        case(
            &["--lesson", "explore", "--steps", &steps_33],
            "33 steps given; at most 32",
        ),
        case(
            &[
                "--lesson",
                "explore",
                "--steps",
                r#"[{"kind": "axis-angle", "axis": "0 0 0", "angle": 1}]"#,
            ],
            "needs a non-zero direction",
        ),
        case(&["--colour", "red"], "unknown option --colour"),
        case(&["--<script>", "1"], "unknown option --<script>"),
        case(&["--lesson", "\u{1b}[2J"], "\\u{1b}[2J"),
    ]
}

#[test]
fn every_bad_argument_is_named_and_nothing_is_saved() {
    let dir = scratch_dir("catalog");
    // A good state that differs from the defaults, as the starting point.
    let good = dir.join("good.json");
    let mut start = Options::default();
    start.set("theme", &json!("dark")).expect("a good option");
    let good_text = start.to_json().to_string();
    std::fs::write(&good, &good_text).expect("write the good state");
    let good_arg = good.to_str().expect("UTF-8").to_owned();
    let out = dir.join("saved.json");
    let out_arg = out.to_str().expect("UTF-8").to_owned();

    // The control: a good option on the same command line is saved.
    let output = run(&[
        "--state",
        &good_arg,
        "--angle",
        "45deg",
        "--save-state",
        &out_arg,
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let saved = Options::from_json(&std::fs::read_to_string(&out).expect("saved")).expect("valid");
    mat4lab_core::assert_approx_eq!(saved.angle_rad, std::f64::consts::FRAC_PI_4);
    std::fs::remove_file(&out).expect("remove");

    let cases = catalog();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    for (args, needle) in &cases {
        let mut all: Vec<&str> = vec!["--state", &good_arg];
        all.extend(args.iter().map(String::as_str));
        all.extend(["--save-state", &out_arg]);
        let output = run(&all);
        let stderr = text(&output.stderr);
        let shown = mat4lab_core::options::short(&format!("{args:?}"), 80);
        assert_eq!(output.status.code(), Some(2), "{shown}: {stderr}");
        assert!(stderr.starts_with("mat4lab-desktop: "), "{shown}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{shown}: wanted {needle:?} in {stderr}"
        );
        // Hostile text comes back as plain, bounded text: no raw escapes.
        assert!(
            !stderr.contains('\u{1b}'),
            "{shown}: raw escape in {stderr:?}"
        );
        assert!(
            stderr.chars().count() <= 1200,
            "{shown}: {} characters",
            stderr.chars().count()
        );
        assert!(output.stdout.is_empty(), "{shown}");
        assert!(!Path::new(&out).exists(), "{shown} saved a state");
        assert_eq!(std::fs::read_to_string(&good).expect("read"), good_text);
    }
    println!("bad command lines: {} cases", cases.len());
}

#[test]
fn bad_state_files_are_named_and_nothing_is_saved() {
    let dir = scratch_dir("catalog-states");
    let out = dir.join("saved.json");
    let out_arg = out.to_str().expect("UTF-8").to_owned();
    for (name, content, needle) in [
        ("empty.json", "", "not valid JSON"),
        ("nan.json", r#"{"angle": NaN}"#, "not valid JSON"),
        (
            "markup.json",
            r#""<script>alert(1)</script>""#,
            "expected a JSON object of options, got the text \"<script>alert(1)</script>\"",
        ),
        (
            "zero-axis.json",
            r#"{"axis": [0, 0, 0]}"#,
            "option 'axis': the axis has length 0",
        ),
        (
            "wrong-type.json",
            r#"{"lesson": 7}"#,
            "option 'lesson': expected a lesson id, got the number 7",
        ),
        (
            "unknown-key.json",
            r#"{"colour": "red"}"#,
            "option 'colour': unknown option",
        ),
        (
            "parallel.json",
            r#"{"lesson": "basis", "u": [1, 0, 0], "v": [1, 0, 0]}"#,
            "not perpendicular",
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, content).expect("write");
        let output = run(&[
            "--state",
            path.to_str().expect("UTF-8"),
            "--save-state",
            &out_arg,
        ]);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{name}: {stderr}");
        assert!(
            stderr.contains("is not a valid Mat4 Lab state"),
            "{name}: {stderr}"
        );
        assert!(
            stderr.contains(needle),
            "{name}: wanted {needle:?} in {stderr}"
        );
        assert!(!out.exists(), "{name} saved a state");
    }
}
