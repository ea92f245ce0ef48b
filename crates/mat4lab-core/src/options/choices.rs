//! The options whose value is one of a few names: theme, angle unit, panels.

/// Light, dark, or following the page / system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Theme {
    /// Follow `prefers-color-scheme` (web) or the system (desktop).
    #[default]
    Auto,
    /// Always light.
    Light,
    /// Always dark.
    Dark,
    /// High contrast: white on black, for low vision and forced colours
    /// (text and lines at WCAG AAA contrast). `auto` becomes it on the web
    /// under `prefers-contrast: more` or `forced-colors: active`.
    Contrast,
}

impl Theme {
    /// The option value (`"auto"`, `"light"`, `"dark"`).
    pub fn id(self) -> &'static str {
        match self {
            Theme::Auto => "auto",
            Theme::Light => "light",
            Theme::Dark => "dark",
            Theme::Contrast => "contrast",
        }
    }
}

/// The unit angles are shown in (typed angles are read in either unit).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AngleUnit {
    /// Degrees: `30°`.
    #[default]
    Deg,
    /// Radians: `0.5236`.
    Rad,
}

impl AngleUnit {
    /// The option value (`"deg"`, `"rad"`).
    pub fn id(self) -> &'static str {
        match self {
            AngleUnit::Deg => "deg",
            AngleUnit::Rad => "rad",
        }
    }

    /// Parses an option value.
    ///
    /// ```
    /// use mat4lab_core::options::AngleUnit;
    /// assert_eq!(AngleUnit::from_id("rad"), Some(AngleUnit::Rad));
    /// assert_eq!(AngleUnit::from_id("grad"), None);
    /// ```
    pub fn from_id(id: &str) -> Option<Self> {
        [AngleUnit::Deg, AngleUnit::Rad]
            .into_iter()
            .find(|u| u.id() == id)
    }
}

/// A part of the widget an author can show or hide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Panel {
    /// The matrices.
    Matrix,
    /// The 3D view.
    View,
    /// The lesson text.
    Text,
    /// The live checks.
    Checks,
}

impl Panel {
    /// Every panel.
    pub const ALL: [Panel; 4] = [Panel::Matrix, Panel::View, Panel::Text, Panel::Checks];

    /// The option value (`"matrix"`, …).
    pub fn id(self) -> &'static str {
        match self {
            Panel::Matrix => "matrix",
            Panel::View => "view",
            Panel::Text => "text",
            Panel::Checks => "checks",
        }
    }

    pub(crate) fn from_id(id: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.id() == id)
    }
}
