//! The lesson registry: every lesson of the widget, and what each one is.
//!
//! A lesson is a [`Lesson`] variant and a [`LessonSpec`] implementation (one
//! file each in `lessons/`): its [`LessonInfo`] (id, title, text, formula,
//! example), its result matrix, its live checks and its 3D scene. Everything that shows a
//! lesson asks the registry, never a match of its own: the UI (`mat4lab-ui`),
//! the web's accessible mirror (`mat4lab-web`), the desktop's offscreen render
//! and `--help`, and the loader's lesson list and types (`web/src/generated.ts`,
//! written from here by [`crate::generated`]).
//!
//! Adding a lesson: a variant here, its entry in [`Lesson::ALL`] (the array's
//! length is the number of variants, so a forgotten entry does not compile)
//! and in [`Lesson::spec`] (an exhaustive match), and its spec module.

mod axis_angle;
mod basis;
/// The Euler lesson's pieces the UI draws with: its factors, gimbal and lock note.
pub mod euler;
mod explore;
mod homogeneous;
mod inverse;
mod multiply;

use glam::{DMat4, DVec3};

use crate::convert::Axis;
use crate::exercise::{Mistake, Part};
use crate::options::Options;

pub use homogeneous::DEFAULT_POINT;

/// A lesson of the widget, one per section of the tutorial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, strum::EnumCount, strum::EnumIter)]
pub enum Lesson {
    /// Section 1: M v and M N.
    Multiply,
    /// Section 2: homogeneous coordinates, T M.
    Homogeneous,
    /// Section 3: (TM)⁻¹ = Mᵀ T⁻¹.
    Inverse,
    /// Section 4: M = S Rᵀ from two orthonormal pairs.
    Basis,
    /// Section 5: Rodrigues' formula.
    #[default]
    AxisAngle,
    /// Beyond the tutorial: Euler angles in 24 conventions, and gimbal lock.
    Euler,
    /// All sections: a pipeline of steps.
    Explore,
}

/// The number of lessons.
pub const LESSON_COUNT: usize = <Lesson as strum::EnumCount>::COUNT;

impl Lesson {
    /// Every lesson, in the order of the tutorial (the picker's order).
    pub const ALL: [Lesson; LESSON_COUNT] = [
        Lesson::Multiply,
        Lesson::Homogeneous,
        Lesson::Inverse,
        Lesson::Basis,
        Lesson::AxisAngle,
        Lesson::Euler,
        Lesson::Explore,
    ];

    /// What the lesson is: its id, title, text, result, checks and scene.
    pub fn spec(self) -> &'static dyn LessonSpec {
        match self {
            Lesson::Multiply => &multiply::Multiply,
            Lesson::Homogeneous => &homogeneous::Homogeneous,
            Lesson::Inverse => &inverse::Inverse,
            Lesson::Basis => &basis::Basis,
            Lesson::AxisAngle => &axis_angle::AxisAngle,
            Lesson::Euler => &euler::Euler,
            Lesson::Explore => &explore::Explore,
        }
    }

    /// The id used in options (`"axis-angle"`).
    pub fn id(self) -> &'static str {
        self.spec().info().id
    }

    /// The title shown in the lesson picker.
    pub fn title(self) -> &'static str {
        self.spec().info().title
    }

    /// Parses a lesson id.
    ///
    /// ```
    /// use mat4lab_core::lessons::Lesson;
    /// assert_eq!(Lesson::from_id("axis-angle"), Some(Lesson::AxisAngle));
    /// assert_eq!(Lesson::from_id("nope"), None);
    /// ```
    pub fn from_id(id: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.id() == id)
    }

    /// The lesson's place in [`Lesson::ALL`].
    pub fn index(self) -> usize {
        Self::ALL.iter().position(|l| *l == self).unwrap_or(0)
    }

    /// Every lesson id, in order, joined with `", "` (for messages and help).
    pub fn ids_joined() -> String {
        Self::ALL.map(Lesson::id).join(", ")
    }
}

/// What a lesson says about itself: every field is required, so a lesson
/// without a title or a text does not compile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LessonInfo {
    /// The id used in options, share links and the loader (`"axis-angle"`).
    pub id: &'static str,
    /// The title shown in the lesson picker and read by screen readers.
    pub title: &'static str,
    /// What to look at and what to try, in plain words.
    pub text: &'static str,
    /// The lesson's formula, in the tutorial's notation.
    pub formula: &'static str,
    /// Options (JSON text of an object) that show the lesson at its best: the
    /// registry tests check its result, checks and scene with them.
    pub example: &'static str,
}

/// The tolerance of the live checks: far above f64 rounding of these small
/// products, far below anything a student would see in 3 decimals.
pub const CHECK_TOL: f64 = 1e-9;

/// What one lesson is. Each lesson implements it once, in the core, and every
/// shell asks it: the methods have no defaults where forgetting one would
/// leave a lesson half-made (its info, result, checks, scene).
pub trait LessonSpec: Sync {
    /// The lesson's id, title, texts and example.
    fn info(&self) -> &'static LessonInfo;

    /// Whether the lesson animates its angle (Play / Pause).
    fn animates(&self) -> bool {
        false
    }

    /// The lesson's result matrix at the set values (what `matrix()` reports).
    ///
    /// `None` only if the options break their own invariants (they are
    /// validated when set, so this does not happen through [`Options::set`]).
    fn result(&self, options: &Options) -> Option<DMat4>;

    /// Whether every number the lesson shows is finite (by default its result).
    fn all_finite(&self, options: &Options) -> bool {
        self.result(options).is_none_or(|r| r.is_finite())
    }

    /// What overflows when [`LessonSpec::all_finite`] fails, for the message.
    fn overflow_subject(&self) -> &'static str {
        "the lesson's matrix"
    }

    /// The live checks at `moment`, in the order shown.
    fn checks(&self, options: &Options, moment: &Moment) -> Vec<Check>;

    /// The 3D scene at `moment`: the model's transform, the rotation axis and arc.
    fn scene(&self, options: &Options, moment: &Moment) -> LessonScene;

    /// The matrices a task may ask for (a task's `of`), the lesson's result
    /// first; empty only when the options break their invariants.
    fn parts(&self, options: &Options) -> Vec<Part>;

    /// The classic mistakes for the part named `part`, most telling first,
    /// each as the entries a student who made it would write (see
    /// [`crate::exercise::check`]).
    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake>;
}

/// What a lesson's checks and scene are computed at besides its options: the
/// moment the UI shows (an animated angle, the homogeneous lesson's vector p).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moment {
    /// The angle shown now, radians (animated, or the set one).
    pub angle_rad: f64,
    /// The vector p the homogeneous lesson shows as a point and a direction.
    pub point: DVec3,
}

impl Moment {
    /// The lesson at rest: the set angle, the default p (the web mirror, the
    /// desktop's offscreen render).
    pub fn at_rest(options: &Options) -> Self {
        Self {
            angle_rad: options.angle_rad,
            point: DEFAULT_POINT,
        }
    }
}

/// One live check of a lesson.
#[derive(Debug, Clone, PartialEq)]
pub enum Check {
    /// A statement that holds when its residual is at most `tol` (a NaN fails).
    Residual {
        /// What is checked: `"M u = u (the axis does not move)"`.
        statement: &'static str,
        /// How far from holding it is.
        residual: f64,
        /// The largest residual that passes.
        tol: f64,
    },
    /// A measured fact that is neither passed nor failed (how far MN is from NM).
    Fact {
        /// The fact.
        statement: &'static str,
        /// Its measure, in words.
        detail: String,
    },
    /// A check that cannot be made here, and why.
    Unavailable {
        /// Why, in words.
        reason: String,
    },
}

impl Check {
    /// A residual check against [`CHECK_TOL`].
    pub fn residual(statement: &'static str, residual: f64) -> Self {
        Check::Residual {
            statement,
            residual,
            tol: CHECK_TOL,
        }
    }

    /// Whether the check passed: `None` for a fact or an unavailable check.
    pub fn passed(&self) -> Option<bool> {
        match self {
            // `!(residual > tol)` would pass NaN; a NaN residual must fail.
            Check::Residual { residual, tol, .. } => Some(*residual <= *tol),
            Check::Fact { .. } | Check::Unavailable { .. } => None,
        }
    }

    /// The check as one line of text, as the accessible mirror reads it.
    pub fn text(&self) -> String {
        match self {
            Check::Residual {
                statement,
                residual,
                tol,
            } => format!(
                "{statement}: residual {residual:.1e} (≤ {tol:.0e}: {})",
                if self.passed() == Some(true) {
                    "passed"
                } else {
                    "failed"
                }
            ),
            Check::Fact { statement, detail } => format!("{statement} ({detail})"),
            Check::Unavailable { reason } => reason.clone(),
        }
    }
}

/// A lesson's 3D scene: what the render crate's `SceneParams` takes from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LessonScene {
    /// The model's transform.
    pub world_from_model: DMat4,
    /// The rotation axis drawn through the origin, if the lesson has one.
    pub rotation_axis: Option<DVec3>,
    /// The right-hand-rule arc's angle around the axis, radians.
    pub arc_angle_rad: Option<f64>,
    /// A gimbal of three nested rings (the Euler lesson).
    pub gimbal: Option<GimbalScene>,
}

/// One ring of a gimbal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GimbalRing {
    /// The ring's frame, its own turn included: the ring is the circle of
    /// radius [`GimbalRing::radius`] about the origin, perpendicular to
    /// [`GimbalRing::axis`] of this frame, with a knob on the ring at the
    /// frame's next axis (y for an x ring, z for y, x for z), so that its
    /// turn shows.
    pub world_from_ring: DMat4,
    /// The axis the ring turns about, in its own frame.
    pub axis: Axis,
    /// The ring's radius in world units (the outer ring is the largest).
    pub radius: f64,
}

/// A gimbal: three nested rings, outer first, each turning about its axis
/// inside the one before it; the model sits in the inner ring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GimbalScene {
    /// Outer, middle, inner.
    pub rings: [GimbalRing; 3],
    /// Whether the gimbal is locked: the outer and inner rings lie in one
    /// plane (drawn highlighted).
    pub locked: bool,
}

impl Default for LessonScene {
    /// The model at the identity, no axis.
    fn default() -> Self {
        Self {
            world_from_model: DMat4::IDENTITY,
            rotation_axis: None,
            arc_angle_rad: None,
            gimbal: None,
        }
    }
}

impl LessonScene {
    /// The model under `world_from_model`, no axis.
    pub fn model_at(world_from_model: DMat4) -> Self {
        Self {
            world_from_model,
            ..Self::default()
        }
    }
}
