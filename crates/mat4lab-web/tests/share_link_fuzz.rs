//! Fuzzing the share-link decoder (issue #8): `embed.html?state=<base64url of
//! the state JSON>`, read by [`options_from_query`].
//!
//! A small deterministic generator (xorshift, fixed seed) rather than proptest,
//! which this crate does not depend on; `MAT4LAB_FUZZ_CASES` and
//! `MAT4LAB_FUZZ_SEED` set the number of inputs and the seed, as for the core's
//! targets (`cargo xtask fuzz` raises the count).
//!
//! The values include tasks, answers, seeds, tours and origins (issue #33).
//!
//! Asserted for every input: no panic; every error names a key and is bounded
//! in length; the options are valid (a finite result that round-trips); and a
//! link made by [`share_query`] reads back to the same options, bit for bit.

use mat4lab_core::options::{KEYS, Lesson, OptionError, Options};
use mat4lab_web::{options_from_query, options_from_value, share_query};
use serde_json::{Value, json};

/// Every message is bounded: a huge or hostile link is shortened, never echoed whole.
const MAX_MESSAGE_CHARS: usize = 2000;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*.
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        usize::try_from(self.next() % (n.max(1) as u64)).unwrap_or(0)
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(default)
}

const BASE64URL: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// base64url without padding (the test's own encoder, to wrap arbitrary bytes).
fn encode(bytes: &[u8]) -> String {
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk.first().copied().unwrap_or(0),
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..=chunk.len() {
            out.push(char::from(BASE64URL[((n >> (18 - 6 * k)) & 63) as usize]));
        }
    }
    out
}

/// A value that is often nearly right for some key.
fn value(rng: &mut Rng) -> Value {
    let texts = [
        "0 0 1",
        "1 0 0",
        "0 1 0",
        "30deg",
        "pi/6",
        "NaN",
        "inf",
        "",
        "1e308",
        "1e309",
        "-0",
        "0 0 0",
        "1 2",
        "<script>alert(1)</script>",
        "true",
        "false",
        "dark",
        "matrix view",
        "basis",
        "explore",
        "1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1",
        "[1,",
    ];
    match rng.below(13) {
        0 => json!(rng.pick(&texts)),
        1 => json!([rng.next() % 3, 0, 1]),
        2 => json!(f64::from_bits(rng.next())).clone(),
        3 => json!(rng.chance(50)),
        4 => Value::Null,
        5 => json!([{"kind": "axis-angle", "axis": "0 1 0", "angle": "pi/2"}]),
        6 => {
            json!([{"kind": "inverse", "of": {"kind": "matrix", "m": "1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 0"}}])
        }
        7 => json!("x".repeat(rng.below(3000))),
        // Issue #33: tasks, answers, seeds, tours and origins, good and bad.
        8 => json!(rng.pick(&[
            json!({"prompt": "Write M.", "mode": "entries", "blanks": [[0, 3], [1, 3]], "hints": ["h"], "reveal": true}),
            json!({"prompt": "p", "mode": "entries", "random": {"angle": {"from": "10deg", "to": "80deg", "step": "10deg"}}}),
            json!({"prompt": "p", "mode": "pose", "target": [{"kind": "axis-angle", "axis": "0 1 0", "angle": "90deg"}]}),
            json!({"prompt": "p", "mode": "entries", "tolerance": -1}),
            json!("{\"prompt\": "),
        ])),
        9 => json!([[1, null, "pi/2", 0], [null, null, null, null], [0, 0, 1, 0], [0, 0, 0, 1]]),
        10 => json!(rng.next() >> 11),
        11 => json!([{"caption": "<b>one</b>", "set": {"angle": "90deg"}}, {"caption": "two"}]),
        _ => json!(rng.pick(&["https://lms.example.edu", "*", "javascript:alert(1)", "http://127.0.0.1:8096"])),
    }
}

/// Options that are valid, built leniently from random pairs.
fn options(rng: &mut Rng) -> Options {
    let mut map = serde_json::Map::new();
    map.insert("lesson".to_owned(), json!(rng.pick(&Lesson::ALL).id()));
    for _ in 0..rng.below(5) {
        map.insert((*rng.pick(&KEYS)).to_owned(), value(rng));
    }
    options_from_value(&Value::Object(map)).0
}

/// A share link, often broken: cut, flipped, padded, with junk or extra keys.
fn link(rng: &mut Rng) -> String {
    let junk = [
        "%", "%zz", "=", "==", "&", "+", "/", "%F0%9F", "é", "\u{0}", " ", "<b>", "&state=",
        "&angle=1",
    ];
    let payload = match rng.below(5) {
        0 => share_query(&options(rng))
            .trim_start_matches("?state=")
            .to_owned(),
        1 => {
            // A state JSON, mutated, then encoded: the decoder's JSON path.
            let mut text = options(rng).to_json().to_string();
            if !text.is_empty() {
                let at = rng.below(text.len());
                if text.is_char_boundary(at) {
                    text.insert_str(
                        at,
                        rng.pick::<&str>(&["\"", "}", "{", "1e999", ",", "NaN", "null"]),
                    );
                }
            }
            encode(text.as_bytes())
        }
        2 => {
            let bytes: Vec<u8> = (0..rng.below(200))
                .map(|_| (rng.next() & 0xff) as u8)
                .collect();
            encode(&bytes)
        }
        3 => (0..rng.below(300))
            .map(|_| char::from(*rng.pick(BASE64URL)))
            .collect(),
        _ => (0..rng.below(40)).map(|_| *rng.pick(&junk)).collect(),
    };
    let mut chars: Vec<char> = payload.chars().collect();
    match rng.below(6) {
        0 if !chars.is_empty() => {
            let cut = rng.below(chars.len());
            chars.truncate(cut);
        }
        1 if !chars.is_empty() => {
            let at = rng.below(chars.len());
            chars[at] = char::from(*rng.pick(BASE64URL));
        }
        2 => chars.extend("==".chars()),
        _ => {}
    }
    let mut q = format!("?state={}", chars.into_iter().collect::<String>());
    if rng.chance(20) {
        q.push_str(rng.pick::<&str>(&junk));
    }
    if rng.chance(10) {
        // Many or huge extra keys beside state=.
        for _ in 0..rng.below(300) {
            q.push_str(&format!("&{}=1", "k".repeat(rng.below(200))));
        }
    }
    q
}

fn check_error(query: &str, e: &OptionError) {
    assert!(!e.key.is_empty() && !e.message.is_empty(), "{query}: {e:?}");
    let n = e.to_string().chars().count();
    assert!(
        n <= MAX_MESSAGE_CHARS,
        "{}: a message of {n} characters",
        short(query)
    );
}

fn short(text: &str) -> String {
    mat4lab_core::options::short(text, 200)
}

fn check_options(query: &str, o: &Options) {
    assert!(
        o.result().is_some_and(|r| r.is_finite()),
        "{}: an accepted state without a finite result",
        short(query)
    );
    // What a link reads as, its own link reads back exactly.
    let (back, errors) = options_from_query(&share_query(o));
    assert!(errors.is_empty(), "{}: {errors:?}", short(query));
    assert_eq!(&back, o, "{}", short(query));
}

#[test]
fn share_link_decoder() {
    let cases = env_number("MAT4LAB_FUZZ_CASES", 2000);
    let mut rng = Rng(env_number("MAT4LAB_FUZZ_SEED", 0x4d41_5434_4c41_4221) | 1);
    let started = std::time::Instant::now();
    let mut accepted = 0u64;
    for _ in 0..cases {
        let query = link(&mut rng);
        let (o, errors) = options_from_query(&query);
        for e in &errors {
            check_error(&query, e);
        }
        if errors.iter().any(|e| e.key == "state") {
            assert_eq!(
                o,
                Options::default(),
                "{}: a bad state keeps the defaults",
                short(&query)
            );
        } else {
            accepted += 1;
        }
        check_options(&query, &o);
    }
    println!(
        "fuzz target share-link decoder: {cases} executions in {:.1} s ({accepted} links read)",
        started.elapsed().as_secs_f64()
    );
}

/// Found by this fuzzer: the keys given beside `state=` were listed whole in the
/// message, so a link with thousands of long keys flooded the widget.
#[test]
fn regression_extra_keys_beside_state_are_shortened() {
    let mut q = share_query(&Options::default());
    for _ in 0..500 {
        q.push_str(&format!("&{}=1", "k".repeat(100)));
    }
    let (o, errors) = options_from_query(&q);
    assert_eq!(o, Options::default());
    assert_eq!(errors.len(), 1);
    assert!(errors[0].message.contains("ignored"), "{}", errors[0]);
    check_error(&q, &errors[0]);
}

/// Found by this fuzzer: an empty key beside `state=` (`?state=…&=1`) was
/// reported under the key "", naming nothing.
#[test]
fn regression_empty_key_beside_state_is_named() {
    let q = format!("{}&==x", share_query(&Options::default()));
    let (_, errors) = options_from_query(&q);
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].key, "(empty name)");
}
