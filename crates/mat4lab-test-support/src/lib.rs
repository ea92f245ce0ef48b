//! # mat4lab-test-support
//!
//! What the native tests of the workspace share (a dev-dependency only, never
//! published):
//!
//! - [`lavapipe`] and [`lavapipe_setup`]: Mesa's lavapipe, the one device the
//!   render tests and the kittest harnesses draw with, so their pixels are the
//!   same on every machine. A machine without it fails the tests with the
//!   install command: they never skip. The selection itself is
//!   [`mat4lab_render::find_lavapipe`], shared with the product's `Headless`.
//! - [`assert_matches_reference`]: a rendered image against
//!   `<crate>/tests/reference/<name>.png`, within [`CHANNEL_TOLERANCE`] and
//!   [`MAX_DIFFERING_FRACTION`] (where the tolerance is explained).
//! - [`Hue`], [`hue`], [`hue_around`], [`count_hue`]: the colour classifier of
//!   the tests that check what a picture means (which marker lands where).
//! - [`copied_texts`]: what a frame of a harness put on the clipboard.

#![cfg(not(target_arch = "wasm32"))]

mod clipboard;
mod gpu;
mod hue;
mod reference;

pub use clipboard::copied_texts;
pub use gpu::{lavapipe, lavapipe_setup};
pub use hue::{Hue, count_hue, hue, hue_around};
pub use reference::{
    CHANNEL_TOLERANCE, MAX_DIFFERING_FRACTION, assert_matches_reference, reference_dir,
};
