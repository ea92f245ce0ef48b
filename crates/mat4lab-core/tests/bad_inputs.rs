//! The catalog of bad inputs (issue #8), through every way in that shares the
//! core's code path, tested natively:
//!
//! - `data-*` attributes: [`Options::lenient`] with string values (what the
//!   loader collects from the element);
//! - query strings (`embed.html?…`): [`Options::pairs_from_query`], then
//!   [`Options::lenient`], each value percent-encoded as a browser would;
//! - `mount()` objects: [`Options::lenient`] with JSON values;
//! - `set()`: [`Options::set_all`] with JSON values, all or nothing;
//! - state files (and share links, once decoded): [`Options::from_json`].
//!
//! Every case asserts the message (it names the key and says what was
//! expected) and that the previous state is unchanged: the key keeps its
//! default in the lenient ways, and `set()` leaves the options exactly as they
//! were. The UI fields (`mat4lab-ui/tests/bad_input.rs`) and the desktop's
//! command line (`mat4lab-desktop/tests/bad_args_catalog.rs`) have their own
//! tables for the ways in that are not plain option values.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers: a failed unwrap is a failed test, with its message"
)]

use mat4lab_core::options::{OptionError, Options};
use serde_json::{Value, json};

/// One bad input: the lesson it is given in, the key, the value (as JSON; a
/// JSON string is also what `data-*` and query strings deliver) and a piece of
/// the expected message.
struct Case {
    lesson: &'static str,
    key: String,
    value: Value,
    needle: &'static str,
}

fn case(lesson: &'static str, key: &str, value: Value, needle: &'static str) -> Case {
    Case {
        lesson,
        key: key.to_owned(),
        value,
        needle,
    }
}

const SCRIPT: &str = "<script>alert(1)</script>";
const IMG: &str = "<img src=x onerror=alert(1)>";

fn catalog() -> Vec<Case> {
    let huge = "1".repeat(10_000);
    let deep = "(".repeat(300);
    let steps_33 = Value::Array(vec![
        json!({"kind": "translate", "translation": [1, 0, 0]});
        33
    ]);
    let aa = "axis-angle";
    vec![
        // Numbers and angles.
        case(aa, "angle", json!("NaN"), "unknown name 'NaN'"),
        case(aa, "angle", json!("inf"), "unknown name 'inf'"),
        case(aa, "angle", json!("-infinity"), "unknown name 'infinity'"),
        case(
            aa,
            "angle",
            json!(""),
            "the field is empty; expected a number",
        ),
        case(aa, "angle", json!("   "), "the field is empty"),
        case(aa, "angle", json!("1e309"), "numbers must be finite"),
        case(aa, "angle", json!("1e308*10"), "expected a finite number"),
        case(aa, "angle", json!("1/0"), "division by zero"),
        case(aa, "angle", json!("30 furlongs"), "unknown name 'furlongs'"),
        case(aa, "angle", json!("deg"), "needs a number before it"),
        case(aa, "angle", json!(huge), "at most 400 are accepted"),
        case(aa, "angle", json!(deep), "nested more than 48 levels"),
        case(aa, "angle", json!(true), "expected an angle"),
        case(aa, "angle", json!([30]), "expected an angle"),
        case(aa, "angle", json!(SCRIPT), "unexpected '<'"),
        // Vectors: wrong lengths, zero axis (also −0), non-finite parts.
        case(
            aa,
            "axis",
            json!("0 0 0"),
            "a rotation axis needs a non-zero direction",
        ),
        case(aa, "axis", json!("-0 -0 -0"), "needs a non-zero direction"),
        case(aa, "axis", json!("1e-13 0 0"), "needs a non-zero direction"),
        case(aa, "axis", json!("1 2"), "expected 3 numbers"),
        case(aa, "axis", json!("1 2 3 4"), "expected 3 numbers"),
        case(aa, "axis", json!("1,,2"), "number 2 of 3"),
        case(
            aa,
            "axis",
            json!("NaN 0 1"),
            "number 1 of 3: unknown name 'NaN'",
        ),
        case(aa, "axis", json!("0 0 1e309"), "number 3 of 3"),
        case(
            aa,
            "axis",
            json!([1, 2]),
            "expected a list of 3 numbers, got 2 items",
        ),
        case(aa, "axis", json!([0, 0, "x"]), "unknown name 'x'"),
        case(
            aa,
            "axis",
            json!([0, 0, null]),
            "expected item 2 as a number, got null",
        ),
        case(aa, "axis", json!({"x": 1}), "expected 3 numbers"),
        case(aa, "axis", json!(IMG), "unexpected '<'"),
        // Keys that do not exist or do not apply.
        case(
            aa,
            "colour",
            json!("red"),
            "unknown option; known options are lesson",
        ),
        case(aa, IMG, json!("1"), "unknown option"),
        case(aa, &"k".repeat(5000), json!("1"), "unknown option"),
        case(aa, "", json!("1"), "unknown option"),
        case(
            aa,
            "translation",
            json!("1 2 3"),
            "does not apply to the lesson axis-angle",
        ),
        case(
            aa,
            "m",
            json!("1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1"),
            "it is used by multiply",
        ),
        // Lessons, themes, booleans, panels: unknown values and wrong types.
        case(
            aa,
            "lesson",
            json!("trig"),
            "unknown lesson \"trig\"; expected one of multiply",
        ),
        case(
            aa,
            "lesson",
            json!(SCRIPT),
            "unknown lesson \"<script>alert(1)</script>\"",
        ),
        case(
            aa,
            "lesson",
            json!(3),
            "expected a lesson id, got the number 3",
        ),
        case(
            aa,
            "theme",
            json!("<b>dark</b>"),
            "expected auto, light, dark or contrast",
        ),
        case(
            aa,
            "theme",
            json!(null),
            "expected auto, light, dark or contrast, got null",
        ),
        case(aa, "animate", json!("yes"), "expected true or false"),
        case(
            aa,
            "editable",
            json!(1),
            "expected true or false, got the number 1",
        ),
        case(
            aa,
            "panels",
            json!("matrix chart"),
            "unknown panel \"chart\"",
        ),
        case(aa, "panels", json!([]), "expected at least one of matrix"),
        case(aa, "panels", json!([1]), "expected a panel name"),
        case(
            aa,
            "panels",
            json!(SCRIPT),
            "unknown panel \"<script>alert(1)</script>\"",
        ),
        // Homogeneous and inverse: the translation.
        case(
            "homogeneous",
            "translation",
            json!("1 2"),
            "expected 3 numbers",
        ),
        case(
            "homogeneous",
            "translation",
            json!("1 2 inf"),
            "unknown name 'inf'",
        ),
        case(
            "inverse",
            "axis",
            json!([0, 0, 0]),
            "needs a non-zero direction",
        ),
        case(
            "inverse",
            "translation",
            json!([1.7e308, 1.7e308, 1.7e308]),
            "overflows",
        ),
        // Multiply: matrices and vectors of the wrong shape, overflow.
        case(
            "multiply",
            "m",
            json!("1 0; 0 1"),
            "expected 4 rows separated by ';', found 2",
        ),
        case(
            "multiply",
            "m",
            json!([[1, 0, 0, 0]]),
            "expected 4 rows of 4 numbers, got 1 rows",
        ),
        case(
            "multiply",
            "n",
            json!("1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0"),
            "row 3: expected 4 numbers",
        ),
        case(
            "multiply",
            "n",
            json!([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, "<i>"]]),
            "row 3",
        ),
        case("multiply", "vector", json!("1 2 3"), "expected 4 numbers"),
        case(
            "multiply",
            "m",
            json!("1e308 1e308 1e308 1e308; 0 1 0 0; 0 0 1 0; 0 0 0 1"),
            "overflows",
        ),
        // Basis: non-unit, non-orthogonal, parallel, zero.
        case("basis", "u", json!("2 0 0"), "u has length 2, not 1"),
        case("basis", "u", json!("0.7071 0.7071 0"), "not 1 (off by"),
        case(
            "basis",
            "v",
            json!("1 0 0"),
            "u and v are not perpendicular",
        ),
        case(
            "basis",
            "v",
            json!("0.6 0.8 0"),
            "not perpendicular: u · v = 6.000e-1",
        ),
        case("basis", "a", json!("0 0 0"), "a has length 0, not 1"),
        case(
            "basis",
            "b",
            json!([0, 1, 0]),
            "a and b are not perpendicular",
        ),
        case("basis", "u", json!("1 0"), "expected 3 numbers"),
        // Explore: steps with singular inverses, unknown kinds, broken JSON.
        case(
            "explore",
            "steps",
            json!([{"kind": "inverse", "of": {"kind": "matrix", "m": "1 2 0 0; 2 4 0 0; 0 0 1 0; 0 0 0 1"}}]),
            "singular",
        ),
        case(
            "explore",
            "steps",
            json!([{"kind": "inverse", "of": {"kind": "matrix", "m": [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]}}]),
            "singular",
        ),
        case(
            "explore",
            "steps",
            json!([{"kind": "shear"}]),
            "unknown step kind \"shear\"",
        ),
        case(
            "explore",
            "steps",
            json!([{"kind": SCRIPT}]),
            "unknown step kind \"<script>alert(1)</script>\"",
        ),
        case(
            "explore",
            "steps",
            json!("[1,"),
            "expected a JSON list of steps",
        ),
        case(
            "explore",
            "steps",
            json!([{"kind": "translate", "translation": [1, 0]}]),
            "expected a list of 3 numbers",
        ),
        case(
            "explore",
            "steps",
            json!([{"kind": "translate", "translation": [1, 0, 0], "<b>": 1}]),
            "has no field \"<b>\"",
        ),
        case(
            "explore",
            "steps",
            json!([{"kind": "basis", "u": "1 0 0", "v": "1 0 0", "a": "0 1 0", "b": "0 0 1"}]),
            "not perpendicular",
        ),
        case(
            "explore",
            "steps",
            json!([{"kind": "axis-angle", "axis": "0 0 0", "angle": 1}]),
            "needs a non-zero direction",
        ),
        case("explore", "steps", steps_33, "33 steps given; at most 32"),
        case(
            "explore",
            "steps",
            json!({"kind": "translate"}),
            "expected a list of steps",
        ),
        // Text size (#34).
        case(
            aa,
            "text_scale",
            json!(3),
            "expected 1, 1.25, 1.5 or 2, got 3",
        ),
        case(
            aa,
            "text_scale",
            json!("big"),
            "expected 1, 1.25, 1.5 or 2, got \"big\"",
        ),
        case(
            aa,
            "text_scale",
            json!(true),
            "expected 1, 1.25, 1.5 or 2, got the boolean",
        ),
        case(aa, "text_scale", json!(0), "got 0"),
        // Rotation forms (#32): quaternions, Euler orders, Euler angles.
        case(aa, "quaternion", json!("0 0 0 0"), "the quaternion is zero"),
        case(
            aa,
            "quaternion",
            json!([0, 0, 0, 0]),
            "the quaternion is zero",
        ),
        case(aa, "quaternion", json!("1 0 0"), "expected 4 numbers"),
        case(aa, "quaternion", json!("1 0 0 inf"), "unknown name 'inf'"),
        case(
            aa,
            "quaternion",
            json!([1, 0, 0, "NaN"]),
            "unknown name 'NaN'",
        ),
        case(aa, "quaternion", json!({"w": 1}), "expected 4 numbers"),
        case(
            "multiply",
            "quaternion",
            json!("1 0 0 0"),
            "does not apply to the lesson multiply",
        ),
        case(
            "basis",
            "quaternion",
            json!([1, 0, 0, 0]),
            "does not apply to the lesson basis",
        ),
        case(aa, "euler_order", json!("XYZZ"), "is not an Euler order"),
        case(aa, "euler_order", json!("XXY"), "twice in a row"),
        case(aa, "euler_order", json!("XyZ"), "mixes cases"),
        case(aa, "euler_order", json!("abc"), "is not an Euler order"),
        case(aa, "euler_order", json!(3), "expected an Euler order"),
        case("euler", "euler", json!("30deg 45deg"), "found 2 parts"),
        case("euler", "euler", json!([0.1, 0.2]), "got 2 items"),
        case(
            "euler",
            "euler",
            json!("30 deg 45 deg 60 deg"),
            "without a space",
        ),
        case(
            "euler",
            "euler",
            json!("30deg, 45furlongs, 60deg"),
            "angle 2 of 3",
        ),
        case("euler", "euler", json!([1, 2, "inf"]), "angle 3 of 3"),
        case("euler", "euler", json!(1.0), "expected three angles"),
        // Tasks (issue #33): each malformed part names the task.
        case(
            "inverse",
            "task",
            json!({"prompt": "p", "mode": "guess"}),
            "unknown mode",
        ),
        case(
            "inverse",
            "task",
            json!({"prompt": "p", "mode": "entries", "colour": 1}),
            "unknown field \"colour\"",
        ),
        case(
            "inverse",
            "task",
            json!({"prompt": "p", "mode": "pose", "target": [{"kind": "shear"}]}),
            "target: step 1 of 1",
        ),
        case(
            "inverse",
            "task",
            json!({"prompt": "p", "mode": "entries", "blanks": [[0, 4]]}),
            "out of range",
        ),
        case(
            "inverse",
            "task",
            json!({"prompt": "p", "mode": "entries", "tolerance": -1}),
            "positive number",
        ),
        case(
            "inverse",
            "task",
            json!({"prompt": "p", "mode": "entries", "random": {"angle": {"from": 2, "to": 1, "step": 0.1}}}),
            "the range is empty",
        ),
        case(
            "inverse",
            "task",
            json!({"prompt": "x".repeat(2001), "mode": "entries"}),
            "at most 2000",
        ),
        case(
            aa,
            "task",
            json!({"prompt": "p", "mode": "pose", "target": [{"kind": "translate", "translation": [1, 0, 0]}]}),
            "rotations only",
        ),
        case(aa, "answer", json!([[1, 0], [0, 1]]), "entries mode"),
        case(aa, "seed", json!("-3"), "whole number"),
        case(
            aa,
            "report_to",
            json!("https://lms.example.edu/x"),
            "not an origin",
        ),
        case(aa, "tour", json!([{"caption": 1}]), "must be text"),
        case(aa, "tour_step", json!(1), "no tour"),
        case(
            aa,
            "euler",
            json!("0 0 0"),
            "does not apply to the lesson axis-angle",
        ),
    ]
}

/// The key as an error reports it: shortened to 40 characters, and named when empty.
fn reported_key(key: &str) -> String {
    if key.is_empty() {
        return "(empty name)".to_owned();
    }
    mat4lab_core::options::short(key, 40)
}

/// The options a widget of `lesson` starts from, with one good non-default
/// value already set, so "unchanged" is not just "default".
fn before(lesson: &str) -> Options {
    let mut o = Options::default();
    o.set("lesson", &json!(lesson)).unwrap();
    o.set("theme", &json!("dark")).unwrap();
    o
}

/// What a lenient start with only the lesson gives: a bad key must leave this.
fn lenient_baseline(lesson: &str) -> Options {
    let l = json!(lesson);
    let (o, errors) = Options::lenient([("lesson", &l)]);
    assert!(errors.is_empty());
    o
}

/// The message names the key and the expectation, and shows hostile text only
/// as plain text: markup from the input appears verbatim (never interpreted, the
/// loader and egui both show text) or shortened, and the whole is bounded.
fn check_message(way: &str, c: &Case, e: &OptionError) {
    let shown = e.to_string();
    assert_eq!(e.key, reported_key(&c.key), "{way}: {shown}");
    assert!(
        shown.starts_with(&format!("option '{}': ", reported_key(&c.key))),
        "{way}: {shown}"
    );
    assert!(
        shown.contains(c.needle),
        "{way}: expected {:?} in {shown}",
        c.needle
    );
    assert!(
        shown.chars().count() <= 600,
        "{way}: {} characters",
        shown.chars().count()
    );
    assert!(
        !shown.contains("&lt;") && !shown.contains("&gt;"),
        "{way}: {shown}"
    );
}

/// The value as a `data-*` attribute or query parameter delivers it, if it has
/// a text form.
fn as_text(value: &Value) -> Option<&str> {
    value.as_str()
}

fn percent_encode(s: &str) -> String {
    s.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' => {
                char::from(b).to_string()
            }
            b' ' => "+".to_owned(),
            _ => format!("%{b:02X}"),
        })
        .collect()
}

/// Counts the cases tried per way in, for the report at the end.
#[derive(Default)]
struct Tally {
    data_attributes: usize,
    query: usize,
    mount: usize,
    set: usize,
    state: usize,
}

#[test]
fn every_bad_input_is_named_and_changes_nothing() {
    let cases = catalog();
    assert!(cases.len() >= 40, "the catalog has {} cases", cases.len());
    let mut tally = Tally::default();
    for c in &cases {
        let lesson = json!(c.lesson);
        let baseline = lenient_baseline(c.lesson);
        let lenient = |way: &str, pairs: Vec<(&str, &Value)>| {
            let (o, errors) = Options::lenient(pairs);
            assert_eq!(errors.len(), 1, "{way} {}: {errors:?}", c.key);
            check_message(way, c, &errors[0]);
            assert_eq!(o, baseline, "{way} {}: the default must stay", c.key);
        };

        // data-* attributes and query parameters: text only.
        if let Some(text) = as_text(&c.value) {
            let t = json!(text);
            let l = json!(c.lesson);
            lenient("data-*", vec![("lesson", &l), (c.key.as_str(), &t)]);
            tally.data_attributes += 1;
            if !c.key.is_empty() {
                let query = format!(
                    "?lesson={}&{}={}",
                    c.lesson,
                    percent_encode(&c.key),
                    percent_encode(text)
                );
                let pairs = Options::pairs_from_query(&query);
                assert_eq!(pairs.len(), 2, "{query}");
                assert_eq!(pairs[1].1, t, "{query}");
                lenient(
                    "query",
                    pairs.iter().map(|(k, v)| (k.as_str(), v)).collect(),
                );
                tally.query += 1;
            }
        }

        // mount(): a JSON object, lenient.
        lenient(
            "mount()",
            vec![("lesson", &lesson), (c.key.as_str(), &c.value)],
        );
        tally.mount += 1;

        // set(): strict, all or nothing, from a state with a non-default value.
        let mut o = before(c.lesson);
        let was = o.clone();
        let e = o
            .set_all([(c.key.as_str(), &c.value)])
            .expect_err("set() must refuse");
        check_message("set()", c, &e);
        assert_eq!(o, was, "set() {}: nothing may change", c.key);
        // set() with a good key beside the bad one changes nothing either.
        let good = json!("light");
        let e = o
            .set_all([("theme", &good), (c.key.as_str(), &c.value)])
            .expect_err("set() must refuse");
        check_message("set() with a good key", c, &e);
        assert_eq!(o, was);
        tally.set += 1;

        // A state file (or a decoded share link) with the bad value.
        let mut map = serde_json::Map::new();
        map.insert("lesson".to_owned(), lesson.clone());
        map.insert(c.key.clone(), c.value.clone());
        let text = Value::Object(map).to_string();
        let e = Options::from_json(&text).expect_err("the state loader must refuse");
        check_message("state file", c, &e);
        tally.state += 1;
    }
    println!(
        "bad inputs: {} cases; data-* {}, query {}, mount() {}, set() {}, state files {}",
        cases.len(),
        tally.data_attributes,
        tally.query,
        tally.mount,
        tally.set,
        tally.state
    );
}

#[test]
fn bad_state_files_are_named() {
    for (text, needle) in [
        ("", "not valid JSON"),
        ("{", "not valid JSON"),
        (
            "[1, 2]",
            "expected a JSON object of options, got a list of 2 items",
        ),
        (
            "\"<script>alert(1)</script>\"",
            "expected a JSON object of options, got the text \"<script>alert(1)</script>\"",
        ),
        ("null", "expected a JSON object of options, got null"),
        (
            "{\"lesson\": \"axis-angle\", \"angle\": NaN}",
            "not valid JSON",
        ),
        ("{\"angle\": 1e999}", "not valid JSON"),
    ] {
        let e = Options::from_json(text).expect_err(text);
        assert_eq!(e.key, "(state)");
        assert!(e.to_string().contains(needle), "{text}: {e}");
    }
}

#[test]
fn the_web_loader_never_parses_text_as_html() {
    // Option text reaches the page only through textContent (and the canvas);
    // no script in web/ may hand a string to the HTML parser.
    let web = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../web");
    let mut checked = 0;
    for entry in std::fs::read_dir(&web).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "js") {
            let text = std::fs::read_to_string(&path).unwrap();
            for sink in [
                "innerHTML",
                "outerHTML",
                "insertAdjacentHTML",
                "document.write",
                "createContextualFragment",
                "DOMParser",
            ] {
                assert!(!text.contains(sink), "{} uses {sink}", path.display());
            }
            checked += 1;
        }
    }
    assert!(checked >= 1, "no scripts found in {}", web.display());
}

#[test]
fn markup_in_every_string_option_stays_plain_text() {
    // Hostile pages: every key, in a lesson it applies to, given markup as its
    // text (as data-*, a query parameter, mount() or set() would deliver it).
    // The message shows the markup only as the literal characters typed (or
    // shortened, or as the one character the parser stopped at): text for
    // textContent and egui labels, never HTML and never entity-escaped twice.
    let long = format!("<b>{}</b>", "x".repeat(5000));
    let markups = [
        SCRIPT,
        IMG,
        "\"><svg onload=alert(1)>",
        "javascript:alert(1)",
        "{{constructor.constructor('alert(1)')()}}",
        long.as_str(),
    ];
    let mut tried = 0;
    for key in mat4lab_core::options::KEYS.iter().copied() {
        let lesson = mat4lab_core::options::key_lessons(key)
            .and_then(|ls| ls.first())
            .map_or("axis-angle", |l| l.id());
        for markup in markups {
            let value = json!(markup);
            let mut o = before(lesson);
            let was = o.clone();
            if key == "caption" && markup.chars().count() <= mat4lab_core::task::MAX_TEXT_CHARS {
                // A caption is the author's plain text: kept as typed, never markup.
                o.set(key, &value).expect("a caption is any short text");
                assert_eq!(o.caption_text(), Some(markup));
                continue;
            }
            let e = o
                .set(key, &value)
                .expect_err("markup is no valid value of any option");
            assert_eq!(o, was);
            assert_eq!(e.key, key);
            let shown = e.to_string();
            assert!(shown.chars().count() <= 600, "{key}: {shown}");
            let mut rest = shown.clone();
            // The whole text, shortened, or one of its words (panels are words).
            let mut allowed = vec![
                markup.to_owned(),
                mat4lab_core::options::short(markup, 40),
                "'<'".to_owned(),
                "'\"'".to_owned(),
                "'{'".to_owned(),
            ];
            allowed.extend(
                markup
                    .split(|c: char| c.is_whitespace() || c == ',')
                    .map(|w| mat4lab_core::options::short(w, 40)),
            );
            for a in allowed.iter().filter(|a| !a.is_empty()) {
                rest = rest.replace(a.as_str(), "");
            }
            assert!(
                !rest.contains('<') && !rest.contains('>') && !rest.contains("&lt;"),
                "{key} ← {}: {shown}",
                mat4lab_core::options::short(markup, 40)
            );
            // The lenient ways report the same message and keep the default.
            let l = json!(lesson);
            let (lenient, errors) = Options::lenient([("lesson", &l), (key, &value)]);
            assert_eq!(errors.len(), 1, "{key}: {errors:?}");
            assert_eq!(errors[0].to_string(), shown);
            assert_eq!(lenient, lenient_baseline(lesson));
            tried += 1;
        }
    }
    println!("markup in every string option: {tried} cases");
}
