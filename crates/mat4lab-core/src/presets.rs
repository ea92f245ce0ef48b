//! The lessons' examples to start from: "Start from:" in the canvas, and the
//! accessible twin's buttons of the same names (written into
//! `web/src/generated.ts` by [`crate::generated`]). Each sets some of its
//! lesson's inputs, as the text `set()` takes, so the canvas, the twin and
//! `set()` apply the same values.

use crate::lessons::Lesson;

/// An example to start a lesson from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Preset {
    /// The lesson it belongs to.
    pub lesson: Lesson,
    /// Its button's label.
    pub label: &'static str,
    /// What it does, for the button's tooltip and description (`""`: none).
    pub hint: &'static str,
    /// The option keys it sets, with their values as `set()`'s text.
    pub set: &'static [(&'static str, &'static str)],
}

/// A quarter turn about z.
const TURN_Z: &str = "0 -1 0 0; 1 0 0 0; 0 0 1 0; 0 0 0 1";
/// A shift by 1.5 along x.
const SHIFT_X: &str = "1 0 0 1.5; 0 1 0 0; 0 0 1 0; 0 0 0 1";
/// A stretch of x by 2.
const STRETCH_X: &str = "2 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1";
/// The identity.
const IDENTITY: &str = "1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1";

/// Every lesson's examples, in the lessons' order and each lesson's own.
pub const PRESETS: [Preset; 6] = [
    Preset {
        lesson: Lesson::Multiply,
        label: "Turn, then shift",
        hint: "M shifts along x, N turns 90° about z",
        set: &[("m", SHIFT_X), ("n", TURN_Z)],
    },
    Preset {
        lesson: Lesson::Multiply,
        label: "Stretch, then turn",
        hint: "M turns 90° about z, N stretches x by 2",
        set: &[("m", TURN_Z), ("n", STRETCH_X)],
    },
    Preset {
        lesson: Lesson::Multiply,
        label: "Identity",
        hint: "M = N = I",
        set: &[("m", IDENTITY), ("n", IDENTITY)],
    },
    Preset {
        lesson: Lesson::Basis,
        label: "x, y → y, z",
        hint: "",
        set: &[
            ("u", "1 0 0"),
            ("v", "0 1 0"),
            ("a", "0 1 0"),
            ("b", "0 0 1"),
        ],
    },
    Preset {
        lesson: Lesson::Basis,
        label: "x, y → a 45° turn about z",
        hint: "",
        // √½, as f64 prints it (the shortest text that reads back the same).
        set: &[
            ("u", "1 0 0"),
            ("v", "0 1 0"),
            ("a", "0.7071067811865476 0.7071067811865476 0"),
            ("b", "-0.7071067811865476 0.7071067811865476 0"),
        ],
    },
    Preset {
        lesson: Lesson::Basis,
        label: "x, y → z, x",
        hint: "",
        set: &[
            ("u", "1 0 0"),
            ("v", "0 1 0"),
            ("a", "0 0 1"),
            ("b", "1 0 0"),
        ],
    },
];

/// The examples of `lesson`, in their order.
pub fn presets(lesson: Lesson) -> impl Iterator<Item = &'static Preset> {
    PRESETS.iter().filter(move |p| p.lesson == lesson)
}

impl Preset {
    /// Its values as `set_all`'s pairs.
    pub fn values(&self) -> Vec<(&'static str, serde_json::Value)> {
        self.set
            .iter()
            .map(|&(k, v)| (k, serde_json::Value::String(v.to_owned())))
            .collect()
    }
}
