//! Fuzzing on stable (issue #8): proptest with a fixed seed and a bounded number
//! of cases (`MAT4LAB_FUZZ_CASES` raises it, as `cargo xtask fuzz` does).
//!
//! Asserted for every input: no panic, every error has a message, every
//! accepted value is finite, a failed strict set changes nothing, and every
//! accepted state has a result and round-trips through its JSON.

mod common;

use mat4lab_core::options::{KEYS, OptionError, Options, step_from_json};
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
        Just(json!("euler")),
        Just(json!("ZXZ")),
        Just(json!("xyZ")),
        Just(json!("30deg 90deg 40deg")),
        Just(json!([0, 0, 0, 0])),
        Just(json!("1 0 0 0")),
        Just(json!([1e308, 1e308, 0, 0])),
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
    prop_assert!(
        o.result().is_some_and(|r| r.is_finite()),
        "accepted state with a non-finite result: {o:?}"
    );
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

/// Every message is bounded: a huge or hostile value is shortened, never echoed whole.
const MAX_MESSAGE_CHARS: usize = 2000;

fn check_error(e: &OptionError) -> Result<(), TestCaseError> {
    prop_assert!(!e.message.is_empty() && !e.key.is_empty(), "{e:?}");
    prop_assert!(
        e.to_string().chars().count() <= MAX_MESSAGE_CHARS,
        "message of {} characters",
        e.to_string().chars().count()
    );
    Ok(())
}

/// Applies `pairs` leniently (as mount(), data-* and query strings do) and
/// checks what that gives: a valid state, and a well-formed error for each
/// option it dropped. Returns the options.
fn check_lenient<'a>(
    pairs: impl IntoIterator<Item = (&'a str, &'a Value)>,
) -> Result<Options, TestCaseError> {
    let (o, errors) = Options::lenient(pairs);
    check_state(&o)?;
    for e in &errors {
        check_error(e)?;
    }
    Ok(o)
}

/// A strict change (`set`, `set_all`) is all or nothing: it passed and `o` is a
/// valid state, or it failed with a well-formed error and `o` is still `before`.
fn check_all_or_nothing(
    o: &Options,
    before: &Options,
    result: Result<(), OptionError>,
) -> Result<(), TestCaseError> {
    match result {
        Ok(()) => check_state(o),
        Err(e) => {
            check_error(&e)?;
            prop_assert_eq!(o, before);
            Ok(())
        }
    }
}

/// A query string built from pairs, each part percent-encoded or not, with
/// stray `&`, `=`, `%` and `+` between them.
fn query_text() -> impl Strategy<Value = String> {
    let part = prop_oneof![
        option_key(),
        grammar_text(),
        any_text(),
        Just("30%C2%B0".to_owned()),
        Just("%zz%".to_owned()),
        Just("0+0+1".to_owned()),
        Just("%".to_owned()),
        Just("%F0%9F".to_owned()),
    ];
    prop::collection::vec((part.clone(), part, any::<bool>()), 0..6).prop_map(|pairs| {
        let mut q = String::from("?");
        for (k, v, encode) in pairs {
            let v = if encode {
                v.bytes().map(|b| format!("%{b:02X}")).collect()
            } else {
                v
            };
            q.push_str(&format!("{k}={v}&"));
        }
        q
    })
}

#[test]
fn parsers_never_panic() {
    common::fuzz("number/angle/vector parser", 512, any_text(), |text| {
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
        let n = text.chars().count();
        for r in [parse_number(&text), parse_angle(&text)] {
            if let Err(e) = r
                && let Some(p) = e.position
            {
                prop_assert!(p <= n, "{e} in {text:?}");
            }
        }
        if let Err(e) = parse_vector::<3>(&text)
            && let Some(p) = e.position
        {
            prop_assert!(p <= n, "{e} in {text:?}");
        }
        Ok(())
    });
}

#[test]
fn matrices_from_grammar_rows() {
    let rows = prop::collection::vec(grammar_text(), 4);
    common::fuzz("matrix parser", 256, rows, |rows| {
        let text = rows.join(";");
        match parse_matrix4(&text) {
            Ok(m) => prop_assert!(m.iter().flatten().all(|x| x.is_finite())),
            Err(e) => {
                prop_assert!(!e.message.is_empty());
                if let Some(p) = e.position {
                    prop_assert!(p <= text.chars().count(), "{e} in {text:?}");
                }
            }
        }
        Ok(())
    });
}

#[test]
fn strict_set_changes_nothing_on_error() {
    let pairs = prop::collection::vec((option_key(), option_value()), 1..6);
    common::fuzz("set() (strict options)", 512, pairs, |pairs| {
        let mut o = Options::default();
        for (key, value) in &pairs {
            let before = o.clone();
            let result = o.set(key, value);
            check_all_or_nothing(&o, &before, result)?;
        }
        let before = o.clone();
        let result = o.set_all(pairs.iter().map(|(k, v)| (k.as_str(), v)));
        check_all_or_nothing(&o, &before, result)?;
        Ok(())
    });
}

#[test]
fn lenient_pairs() {
    let pairs = prop::collection::vec((option_key(), option_value()), 0..8);
    common::fuzz("lenient options (mount)", 512, pairs, |pairs| {
        check_lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)))?;
        Ok(())
    });
}

#[test]
fn mount_objects() {
    // What mount() receives: any JSON; an object is applied leniently, and set()
    // with it strictly (all or nothing).
    let object = prop_oneof![
        any_json(),
        prop::collection::vec((option_key(), option_value()), 0..8)
            .prop_map(|kv| Value::Object(kv.into_iter().collect())),
    ];
    common::fuzz("mount() objects and set()", 512, object, |value| {
        let Value::Object(map) = value else {
            return Ok(());
        };
        let o = check_lenient(map.iter().map(|(k, v)| (k.as_str(), v)))?;
        let mut strict = o.clone();
        let result = strict.set_all(map.iter().map(|(k, v)| (k.as_str(), v)));
        check_all_or_nothing(&strict, &o, result)?;
        Ok(())
    });
}

#[test]
fn data_attributes() {
    // data-* attributes: every value is text.
    let pairs = prop::collection::vec((option_key(), any_text()), 0..8);
    common::fuzz("data-* attributes", 512, pairs, |pairs| {
        let values: Vec<(String, Value)> = pairs
            .into_iter()
            .map(|(k, v)| (k, Value::String(v)))
            .collect();
        check_lenient(values.iter().map(|(k, v)| (k.as_str(), v)))?;
        Ok(())
    });
}

#[test]
fn query_strings() {
    let queries = prop_oneof![any_text(), query_text()];
    common::fuzz("query strings (embed.html)", 512, queries, |query| {
        for q in [
            query.clone(),
            query.replace(' ', "&"),
            format!("lesson=basis&{query}"),
        ] {
            let pairs = Options::pairs_from_query(&q);
            check_lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)))?;
        }
        Ok(())
    });
}

#[test]
fn steps() {
    let step = prop_oneof![
        any_json(),
        (
            prop::sample::select(vec![
                "axis-angle",
                "translate",
                "basis",
                "matrix",
                "inverse"
            ]),
            prop::collection::vec(
                (
                    prop::sample::select(vec![
                        "axis",
                        "angle",
                        "translation",
                        "u",
                        "v",
                        "a",
                        "b",
                        "m",
                        "of"
                    ]),
                    option_value()
                ),
                0..5
            )
        )
            .prop_map(|(kind, fields)| {
                let mut map: serde_json::Map<String, Value> =
                    fields.into_iter().map(|(k, v)| (k.to_owned(), v)).collect();
                map.insert("kind".to_owned(), json!(kind));
                Value::Object(map)
            }),
    ];
    let lists = prop::collection::vec(step, 0..5);
    common::fuzz("explore steps", 512, lists, |steps| {
        for s in &steps {
            if let Err(e) = step_from_json(s) {
                check_error(&e)?;
            }
        }
        let mut o = Options::default();
        o.set("lesson", &json!("explore"))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let before = o.clone();
        let list = Value::Array(steps);
        for value in [list.clone(), Value::String(list.to_string())] {
            let result = o.set("steps", &value);
            check_all_or_nothing(&o, &before, result)?;
            o = before.clone();
        }
        Ok(())
    });
}

#[test]
fn tasks_and_tours() {
    // Tasks built from their own fields (often nearly valid), then checked,
    // solved and answered: no panic, all or nothing, every state round-trips.
    let field = prop_oneof![
        (
            Just("prompt"),
            prop_oneof![any_json(), Just(json!("Compute M N."))]
        ),
        (
            Just("mode"),
            prop_oneof![any_json(), Just(json!("pose")), Just(json!("entries"))]
        ),
        (Just("target"), option_value()),
        (
            Just("of"),
            prop_oneof![
                any_json(),
                Just(json!("MN")),
                Just(json!("inverse")),
                Just(json!("-Mt t")),
                Just(json!("R1"))
            ]
        ),
        (
            Just("blanks"),
            prop_oneof![
                any_json(),
                Just(json!([[0, 3], [1, 3], [2, 3]])),
                Just(json!([[3, 3]]))
            ]
        ),
        (
            Just("tolerance"),
            prop_oneof![any_json(), Just(json!(1e-3)), Just(json!(0))]
        ),
        (Just("hints"), any_json()),
        (Just("reveal"), any_json()),
        (
            Just("random"),
            prop_oneof![
                any_json(),
                Just(json!({"angle": {"from": "10deg", "to": "80deg", "step": "10deg"}})),
                Just(
                    json!({"axis": [[1, 0, 0], [0, 1, 0]], "translation": {"from": [0, 0, 0], "to": [2, 2, 0], "step": 1}})
                ),
            ]
        ),
    ];
    let tasks = prop::collection::vec(field, 0..7).prop_map(|fields| {
        Value::Object(fields.into_iter().map(|(k, v)| (k.to_owned(), v)).collect())
    });
    let lesson = prop::sample::select(mat4lab_core::lessons::Lesson::ALL.to_vec());
    let inputs = (
        lesson,
        tasks,
        any::<u32>(),
        any_json(),
        any_json(),
        any::<u8>(),
    );
    common::fuzz(
        "tasks and tours",
        512,
        inputs,
        |(lesson, task, seed, answer, tour, step)| {
            let mut o = Options::default();
            o.set("lesson", &json!(lesson.id()))
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let before = o.clone();
            for value in [task.clone(), Value::String(task.to_string())] {
                let result = o.set("task", &value);
                check_all_or_nothing(&o, &before, result)?;
                o = before.clone();
            }
            let pairs = [
                ("seed", json!(seed)),
                ("task", task),
                ("answer", answer),
                ("tour", tour),
                ("tour_step", json!(step)),
            ];
            let (mut l, errors) = Options::lenient(pairs.iter().map(|(k, v)| (*k, v)));
            for e in &errors {
                check_error(e)?;
            }
            check_state(&l)?;
            if l.task.is_some() {
                let checked = l.check_task();
                prop_assert!(
                    checked.is_ok(),
                    "an accepted task cannot be checked: {checked:?}"
                );
                let _ = l.reveal_solution();
                check_state(&l)?;
            }
            Ok(())
        },
    );
}

#[test]
fn state_loader() {
    let inputs = (
        any_text(),
        valid_state(),
        any::<String>(),
        option_value(),
        any::<bool>(),
        any::<usize>(),
    );
    common::fuzz(
        "state JSON loader",
        512,
        inputs,
        |(text, state, key, value, drop, cut)| {
            for candidate in [text.clone(), state.to_string()] {
                match Options::from_json(&candidate) {
                    Ok(o) => check_state(&o)?,
                    Err(e) => check_error(&e)?,
                }
            }
            // Valid states load and reproduce themselves.
            let loaded = Options::from_json(&state.to_string())
                .map_err(|e| TestCaseError::fail(format!("{e}\n{state}")))?;
            prop_assert_eq!(loaded.to_json(), state.clone());
            // Mutated: one value replaced or dropped, or the text cut short.
            let mutated = mutate(state.clone(), key, value, drop).to_string();
            let chars: Vec<char> = mutated.chars().collect();
            let truncated: String = chars[..cut % (chars.len() + 1)].iter().collect();
            for candidate in [mutated, truncated] {
                match Options::from_json(&candidate) {
                    Ok(o) => check_state(&o)?,
                    Err(e) => check_error(&e)?,
                }
            }
            Ok(())
        },
    );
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

/// Found by the fuzzer: an empty option name (`embed.html?=x`, `{"": 1}`) was
/// reported as `option '': …`, naming nothing.
#[test]
fn regression_empty_option_name_is_named() {
    let e = Options::default().set("", &json!(1)).unwrap_err();
    assert_eq!(e.key, "(empty name)");
    let pairs = Options::pairs_from_query("?=lesson&");
    let (o, errors) = Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)));
    assert_eq!(o, Options::default());
    assert_eq!(errors.len(), 1);
    assert!(
        errors[0].to_string().contains("(empty name)"),
        "{}",
        errors[0]
    );
}
