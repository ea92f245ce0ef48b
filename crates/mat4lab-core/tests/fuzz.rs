//! Fuzzing on stable (issue #8): proptest with a fixed seed and a bounded number
//! of cases (`MAT4LAB_FUZZ_CASES` raises it, as `cargo xtask fuzz` does).
//!
//! Asserted for every input: no panic, every error has a message, every
//! accepted value is finite, a failed strict set changes nothing, and every
//! accepted state has a result and round-trips through its JSON.

mod common;

use mat4lab_core::options::{KEYS, Options};
use mat4lab_core::parse::{parse_angle, parse_matrix4, parse_number, parse_vector};
use proptest::prelude::*;
use serde_json::{Value, json};

/// Pieces of the grammar, so that generated text often gets deep into the parser.
fn grammar_text() -> impl Strategy<Value = String> {
    let token = prop::sample::select(vec![
        "0", "1", "2.5", "-", "+", "*", "/", "^", "(", ")", "pi", "π", "tau", "sqrt", "sin", "cos",
        "tan", "abs", "e", "1e-3", "1e308", "deg", "°", "rad", "degrees", " ", ",", ";", "[", "]",
        "√", "²", "−", "×", "÷", "·", ".", "\n", "0.", ".5", "9e9", "E",
    ]);
    prop::collection::vec(token, 0..24).prop_map(|t| t.concat())
}

fn any_text() -> impl Strategy<Value = String> {
    prop_oneof![grammar_text(), any::<String>(), "\\PC{0,40}"]
}

fn check_number(r: Result<f64, mat4lab_core::parse::ParseError>) -> Result<(), TestCaseError> {
    match r {
        Ok(v) => prop_assert!(v.is_finite(), "accepted {v}"),
        Err(e) => prop_assert!(!e.message.is_empty()),
    }
    Ok(())
}

/// Arbitrary JSON, a few levels deep.
fn any_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<f64>().prop_map(|x| json!(x)),
        any::<i64>().prop_map(|x| json!(x)),
        any_text().prop_map(Value::String),
    ];
    leaf.prop_recursive(4, 32, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(
                (
                    prop_oneof![
                        prop::sample::select(vec![
                            "kind",
                            "axis",
                            "angle",
                            "translation",
                            "u",
                            "v",
                            "a",
                            "b",
                            "m",
                            "of"
                        ])
                        .prop_map(str::to_owned),
                        any::<String>()
                    ],
                    inner
                ),
                0..5
            )
            .prop_map(|kv| Value::Object(kv.into_iter().collect())),
        ]
    })
}

/// Values that are often nearly right for some key.
fn option_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        any_json(),
        Just(json!("0 0 1")),
        Just(json!([1, 0, 0])),
        Just(json!("30deg")),
        Just(json!("explore")),
        Just(json!("basis")),
        Just(
            json!([{"kind": "inverse", "of": {"kind": "matrix", "m": "1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 0"}}])
        ),
        Just(json!([{"kind": "axis-angle", "axis": "0 1 0", "angle": "pi/2"}])),
        grammar_text().prop_map(Value::String),
    ]
}

fn option_key() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(KEYS.to_vec()).prop_map(str::to_owned),
        1 => any::<String>(),
    ]
}

/// Every accepted state keeps the invariants the UI relies on.
fn check_state(o: &Options) -> Result<(), TestCaseError> {
    prop_assert!(
        o.result_rows().is_some(),
        "accepted state without a result: {o:?}"
    );
    prop_assert!(o.angle_rad.is_finite() && o.axis.is_finite() && o.translation.is_finite());
    let text = o.to_json().to_string();
    let back =
        Options::from_json(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
    // Only the current lesson's keys are in the JSON; compare what it holds.
    prop_assert_eq!(back.to_json(), o.to_json());
    Ok(())
}

/// A valid state of some lesson, as JSON text.
fn valid_state() -> impl Strategy<Value = Value> {
    prop::collection::vec((option_key(), option_value()), 0..6).prop_map(|pairs| {
        let (o, _) = Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)));
        o.to_json()
    })
}

fn mutate(state: Value, key: String, value: Value, drop: bool) -> Value {
    let Value::Object(mut map) = state else {
        return state;
    };
    let existing: Vec<String> = map.keys().cloned().collect();
    let target = existing
        .get(key.len() % existing.len().max(1))
        .cloned()
        .unwrap_or(key);
    if drop {
        map.remove(&target);
    } else {
        map.insert(target, value);
    }
    Value::Object(map)
}

proptest! {
    #![proptest_config(common::config(512))]

    #[test]
    fn parsers_never_panic(text in any_text()) {
        check_number(parse_number(&text))?;
        check_number(parse_angle(&text))?;
        match parse_vector::<3>(&text) {
            Ok(v) => prop_assert!(v.iter().all(|x| x.is_finite())),
            Err(e) => prop_assert!(!e.message.is_empty()),
        }
        match parse_vector::<4>(&text) {
            Ok(v) => prop_assert!(v.iter().all(|x| x.is_finite())),
            Err(e) => prop_assert!(!e.message.is_empty()),
        }
        match parse_matrix4(&text) {
            Ok(m) => prop_assert!(m.iter().flatten().all(|x| x.is_finite())),
            Err(e) => prop_assert!(!e.message.is_empty()),
        }
        // Error positions point inside the text (or just past its end).
        if let Err(e) = parse_number(&text) && let Some(p) = e.position {
            prop_assert!(p <= text.chars().count(), "{e} in {text:?}");
        }
    }

    #[test]
    fn matrices_from_grammar_rows(rows in prop::collection::vec(grammar_text(), 4)) {
        let text = rows.join(";");
        match parse_matrix4(&text) {
            Ok(m) => prop_assert!(m.iter().flatten().all(|x| x.is_finite())),
            Err(e) => prop_assert!(!e.message.is_empty()),
        }
    }

    #[test]
    fn strict_set_changes_nothing_on_error(pairs in prop::collection::vec((option_key(), option_value()), 1..6)) {
        let mut o = Options::default();
        for (key, value) in &pairs {
            let before = o.clone();
            match o.set(key, value) {
                Ok(()) => check_state(&o)?,
                Err(e) => {
                    prop_assert!(!e.message.is_empty() && !e.to_string().is_empty());
                    prop_assert_eq!(&o, &before);
                }
            }
        }
        let before = o.clone();
        match o.set_all(pairs.iter().map(|(k, v)| (k.as_str(), v))) {
            Ok(()) => check_state(&o)?,
            Err(e) => {
                prop_assert!(!e.message.is_empty());
                prop_assert_eq!(&o, &before);
            }
        }
    }

    #[test]
    fn lenient_and_query_strings(pairs in prop::collection::vec((option_key(), option_value()), 0..8), query in any_text()) {
        let (o, errors) = Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)));
        check_state(&o)?;
        prop_assert!(errors.iter().all(|e| !e.message.is_empty()));
        for q in [query.clone(), query.replace(' ', "&"), format!("lesson=basis&{query}")] {
            let pairs = Options::pairs_from_query(&q);
            let (o, errors) = Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)));
            check_state(&o)?;
            prop_assert!(errors.iter().all(|e| !e.message.is_empty()));
        }
    }

    #[test]
    fn state_loader(text in any_text(), state in valid_state(), key in any::<String>(), value in option_value(), drop in any::<bool>(), cut in any::<usize>()) {
        for candidate in [text.clone(), state.to_string()] {
            match Options::from_json(&candidate) {
                Ok(o) => check_state(&o)?,
                Err(e) => prop_assert!(!e.message.is_empty()),
            }
        }
        // Valid states load and reproduce themselves.
        let loaded = Options::from_json(&state.to_string()).map_err(|e| TestCaseError::fail(format!("{e}\n{state}")))?;
        prop_assert_eq!(loaded.to_json(), state.clone());
        // Mutated: one value replaced or dropped, or the text cut short.
        let mutated = mutate(state.clone(), key, value, drop).to_string();
        let chars: Vec<char> = mutated.chars().collect();
        let truncated: String = chars[..cut % (chars.len() + 1)].iter().collect();
        for candidate in [mutated, truncated] {
            match Options::from_json(&candidate) {
                Ok(o) => check_state(&o)?,
                Err(e) => prop_assert!(!e.message.is_empty()),
            }
        }
    }
}

/// Found by the fuzzer: serde_json's default float parser is not exact, so a
/// large angle came back 1 ulp off; core enables `float_roundtrip`.
#[test]
fn regression_state_floats_round_trip_exactly() {
    for angle in [
        -9.766556690857276e17,
        3.1765011361510732e128,
        95510701342894441.0,
        1.9812579044508717e284,
    ] {
        let mut o = Options::default();
        assert!(o.set("angle", &json!(angle)).is_ok());
        let back = Options::from_json(&o.to_json().to_string());
        assert_eq!(
            back.map(|b| b.angle_rad.to_bits()),
            Ok(o.angle_rad.to_bits())
        );
    }
}
