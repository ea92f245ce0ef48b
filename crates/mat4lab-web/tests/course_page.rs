//! The example pages' exercises (issue #33): every `data-mat4lab` element of
//! `web/course.html` starts with no rejected option (its task, tour and seed
//! are good), one exercise per lesson, and the iframes' queries of
//! `web/exercises.html` likewise. Read the way the loader reads them: the
//! `data-*` attributes as text, through the same lenient parser.

#![allow(clippy::expect_used)]

use mat4lab_core::options::{Lesson, Options};
use mat4lab_web::{options_from_query, options_from_value};
use serde_json::{Map, Value};

fn page(name: &str) -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../web/").to_owned() + name;
    std::fs::read_to_string(&path).expect(&path)
}

/// The text of an attribute value: the entities the pages use.
fn unescape(text: &str) -> String {
    text.replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

/// The attributes of each start tag of `html` that has `marker` among them.
fn tags_with(html: &str, marker: &str) -> Vec<Vec<(String, String)>> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(start) = rest.find('<') {
        rest = &rest[start + 1..];
        let mut attrs = Vec::new();
        // The tag name.
        let name_end = rest
            .find(|c: char| c.is_whitespace() || c == '>')
            .unwrap_or(rest.len());
        rest = &rest[name_end..];
        loop {
            rest = rest.trim_start();
            if rest.is_empty() || rest.starts_with('>') || rest.starts_with("/>") {
                break;
            }
            let end = rest
                .find(|c: char| c == '=' || c.is_whitespace() || c == '>')
                .unwrap_or(rest.len());
            let name = rest[..end].to_owned();
            rest = &rest[end..];
            let value = if let Some(after) = rest.strip_prefix('=') {
                let quote = after.chars().next().expect("a value");
                if quote == '"' || quote == '\'' {
                    let close = after[1..].find(quote).expect("a closing quote") + 1;
                    let v = unescape(&after[1..close]);
                    rest = &after[close + 1..];
                    v
                } else {
                    let end = after
                        .find(|c: char| c.is_whitespace() || c == '>')
                        .unwrap_or(after.len());
                    let v = unescape(&after[..end]);
                    rest = &after[end..];
                    v
                }
            } else {
                String::new()
            };
            attrs.push((name, value));
        }
        if attrs.iter().any(|(n, _)| n == marker) {
            out.push(attrs);
        }
    }
    out
}

/// The options of a `data-mat4lab` element, as the loader passes them to the
/// core: `data-angle-unit` is `angle_unit`; the loader's own keys left out.
fn dataset_options(attrs: &[(String, String)]) -> Value {
    let mut map = Map::new();
    for (name, value) in attrs {
        let Some(key) = name.strip_prefix("data-") else {
            continue;
        };
        if matches!(key, "mat4lab" | "lazy" | "persist") {
            continue;
        }
        map.insert(key.replace('-', "_"), Value::String(value.clone()));
    }
    Value::Object(map)
}

#[test]
fn every_course_widget_has_a_good_exercise_and_one_per_lesson() {
    let html = page("course.html");
    let widgets = tags_with(&html, "data-mat4lab");
    let mut lessons = Vec::new();
    let (mut entries_with_blanks, mut seeded, mut tours) = (0, 0, 0);
    for attrs in &widgets {
        let options = dataset_options(attrs);
        let (o, bad) = options_from_value(&options);
        assert!(bad.is_empty(), "{options}: {bad:?}");
        let task = o
            .task
            .as_ref()
            .unwrap_or_else(|| panic!("{options}: no task"));
        lessons.push(o.lesson.id());
        if task.blanks == [(0, 3), (1, 3), (2, 3)] && task.of.as_deref() == Some("inverse") {
            entries_with_blanks += 1;
        }
        if !task.random.is_empty() {
            assert!(
                o.seed.is_some(),
                "{options}: a randomized task without data-seed"
            );
            seeded += 1;
        }
        if !o.tour.is_empty() {
            tours += 1;
            // Every step of the tour applies.
            for k in 0..o.tour.len() {
                let mut step = o.clone();
                step.set("tour_step", &serde_json::json!(k))
                    .unwrap_or_else(|e| panic!("tour step {k}: {e}"));
                assert!(step.caption_text().is_some());
            }
        }
        // A fresh check of the author's start is not already right.
        let mut fresh = o.clone();
        let c = fresh.check_task().unwrap_or_else(|e| panic!("{e}"));
        assert!(!c.correct, "{options}: solved before the student starts");
    }
    lessons.sort_unstable();
    let mut all: Vec<&str> = Lesson::ALL.iter().map(|l| l.id()).collect();
    all.sort_unstable();
    assert_eq!(lessons, all, "one exercise per lesson");
    assert_eq!(
        (entries_with_blanks, seeded, tours),
        (1, 1, 1),
        "the last column of an inverse, a seeded task, a tour"
    );
}

#[test]
fn the_exercises_page_frames_good_exercises() {
    let html = page("exercises.html");
    let slots = tags_with(&html, "data-exercise");
    assert!(slots.len() >= 2, "{} exercises", slots.len());
    for attrs in slots {
        let text = attrs
            .iter()
            .find(|(n, _)| n == "data-exercise")
            .map(|(_, v)| v.clone())
            .expect("data-exercise");
        let Ok(Value::Object(map)) = serde_json::from_str::<Value>(&text) else {
            panic!("data-exercise is not a JSON object: {text}");
        };
        // As exercises.js writes the frame's query: text as it is, the rest as JSON text.
        let query: Vec<String> = map
            .iter()
            .map(|(k, v)| {
                let text = v.as_str().map_or_else(|| v.to_string(), str::to_owned);
                format!("{k}={}", percent(&text))
            })
            .collect();
        let (o, bad) = options_from_query(&query.join("&"));
        assert!(bad.is_empty(), "{text}: {bad:?}");
        assert!(o.task.is_some(), "{text}: no task");
        // The page adds report_to itself: its own origin.
        assert_eq!(o.report_to, None, "{text}");
        assert_ne!(o, Options::default());
    }
}

/// Percent-encodes everything but unreserved characters.
fn percent(text: &str) -> String {
    let mut out = String::new();
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}
