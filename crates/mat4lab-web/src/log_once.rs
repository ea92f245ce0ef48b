//! Which log lines reach the console: every error, and each distinct warning
//! once per page.
//!
//! The widgets of a page share one wasm instance, so a warning about the
//! browser or the GPU comes once per widget: egui-wgpu's "Software rasterizer
//! detected" ten times on a page of ten widgets. A course author reading the
//! console needs it once.

use std::collections::HashSet;

/// How many distinct lines are remembered; past that, new lines are all shown.
const MAX_REMEMBERED: usize = 256;

/// The lines shown so far.
#[derive(Default)]
pub(crate) struct Seen {
    lines: HashSet<String>,
}

impl Seen {
    /// Whether a line at `level` with this text (target and message) is shown:
    /// always for errors, else only the first time.
    pub(crate) fn show(&mut self, level: log::Level, line: &str) -> bool {
        if level == log::Level::Error {
            return true;
        }
        if self.lines.contains(line) {
            return false;
        }
        if self.lines.len() < MAX_REMEMBERED {
            self.lines.insert(line.to_owned());
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_warning_shows_once_and_errors_always() {
        let mut seen = Seen::default();
        assert!(seen.show(log::Level::Warn, "egui_wgpu: Software rasterizer detected"));
        assert!(!seen.show(log::Level::Warn, "egui_wgpu: Software rasterizer detected"));
        assert!(seen.show(log::Level::Warn, "wgpu: another warning"));
        assert!(seen.show(
            log::Level::Info,
            "egui_wgpu: Software rasterizer detected (info)"
        ));
        for _ in 0..3 {
            assert!(seen.show(log::Level::Error, "mat4lab: the same error"));
        }
    }

    #[test]
    fn past_the_bound_new_lines_still_show() {
        let mut seen = Seen::default();
        for i in 0..MAX_REMEMBERED {
            assert!(seen.show(log::Level::Warn, &format!("line {i}")));
        }
        assert!(!seen.show(log::Level::Warn, "line 0"));
        // Not remembered any more, so shown every time rather than never.
        assert!(seen.show(log::Level::Warn, "one too many"));
        assert!(seen.show(log::Level::Warn, "one too many"));
    }
}
