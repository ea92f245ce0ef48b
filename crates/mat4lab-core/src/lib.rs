//! # mat4lab-core
//!
//! The math of Mat4 Lab: every construction of the 4 × 4 matrix tutorial as typed,
//! tested code, plus the parsers for what people type and the lesson options.
//! No GPU and no UI live here, so every number on screen has one source.
//!
//! ## Conventions (stated once, used everywhere)
//! - **Column vectors**: `v' = M v`.
//! - **Entries** `M_ij` are row `i`, column `j`, 0-based, as in the tutorial.
//!   [`entry`] reads one; [`rows`] gives the 4 rows a UI draws.
//! - **Products** `MN` mean "N first, then M". A pipeline S1, S2, …, Sn in time
//!   order has composite `Sn ⋯ S2 S1`.
//! - **Right-handed** axes; a positive angle turns counter-clockwise looking down
//!   the axis toward the origin (right-hand rule).
//! - **Angles** are radians in code; [`parse::parse_angle`] accepts `30deg`, `30°`,
//!   `pi/6`, `0.5236`.
//! - **Storage**: glam stores column-major (`DMat4::col(j)` is column `j`). Code that
//!   hands matrices elsewhere says which order it uses.
//! - Math in `f64` (`DMat4`, `DVec3`); `f32` only at the GPU boundary.
//!
//! Depends on glam (f64 linear algebra), serde/serde_json (options and state),
//! thiserror (typed errors), strum (the lesson count for the registry).

// `!(error <= tol)` is deliberate throughout: unlike `error > tol`, it also
// rejects NaN, which is how a non-finite input must fail a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod approx;
pub mod basis;
pub mod convert;
pub mod exercise;
pub mod export;
pub mod generated;
pub mod homogeneous;
pub mod inverse;
pub mod lessons;
pub mod multiply;
pub mod options;
pub mod parse;
pub mod pipeline;
pub mod presets;
pub mod rodrigues;
pub mod rotation;
pub mod task;

pub use glam::{DMat3, DMat4, DQuat, DVec3, DVec4};

/// Entry `M_ij` (row `i`, column `j`, 0-based) of a 4 × 4 matrix, or `None` when
/// `i` or `j` is out of range.
///
/// glam stores columns, so this is `m.col(j)[i]`.
///
/// ```
/// use mat4lab_core::{entry, DMat4, DVec3};
/// let t = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0));
/// assert_eq!(entry(&t, 0, 3), Some(1.0)); // t_0 sits in row 0, column 3
/// assert_eq!(entry(&t, 4, 0), None);
/// ```
pub fn entry(m: &DMat4, i: usize, j: usize) -> Option<f64> {
    if i > 3 || j > 3 {
        return None;
    }
    Some(m.col(j)[i])
}

/// The 4 rows of `m`, so that `rows(m)[i][j]` is `M_ij`.
///
/// This is the order the UI draws and the JS API's `matrix()` returns.
///
/// ```
/// use mat4lab_core::{rows, DMat4, DVec3};
/// let t = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0));
/// assert_eq!(rows(&t)[1], [0.0, 1.0, 0.0, 2.0]);
/// ```
pub fn rows(m: &DMat4) -> [[f64; 4]; 4] {
    let c = m.to_cols_array_2d();
    std::array::from_fn(|i| std::array::from_fn(|j| c[j][i]))
}

/// The 3 rows of a 3 × 3 matrix, so that `rows3(m)[i][j]` is `M_ij`.
pub fn rows3(m: &DMat3) -> [[f64; 3]; 3] {
    let c = m.to_cols_array_2d();
    std::array::from_fn(|i| std::array::from_fn(|j| c[j][i]))
}

/// Builds a 4 × 4 matrix from its rows (`rows[i][j]` is `M_ij`).
///
/// ```
/// use mat4lab_core::{from_rows, rows, DMat4};
/// let r = [[1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// assert_eq!(rows(&from_rows(r)), r);
/// ```
pub fn from_rows(r: [[f64; 4]; 4]) -> DMat4 {
    DMat4::from_cols_array_2d(&std::array::from_fn(|j| std::array::from_fn(|i| r[i][j])))
}

/// Homogenizes a 3 × 3 matrix: appends a row and a column of 0s with a 1 in the
/// corner (tutorial section 2).
///
/// ```
/// use mat4lab_core::{homogenize, entry, DMat3};
/// let m = homogenize(&DMat3::from_diagonal(glam::DVec3::new(2.0, 3.0, 4.0)));
/// assert_eq!(entry(&m, 3, 3), Some(1.0));
/// assert_eq!(entry(&m, 0, 3), Some(0.0));
/// ```
pub fn homogenize(m: &DMat3) -> DMat4 {
    DMat4::from_mat3(*m)
}
