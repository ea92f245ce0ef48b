//! The task panel: the author's prompt, the answer grid of an entries task,
//! Check, the feedback with the wrong entries marked, the hints, the
//! attempts and "Show solution"; and a tour's Back and Next.

use mat4lab_core::options::Options;
use mat4lab_core::task::TaskCheck;

/// The panel's own state: the blanks as typed, and what to announce.
#[derive(Debug, Default)]
pub struct TaskPanel {
    /// The answer's fields as typed, by row and column.
    pub fields: [[String; 4]; 4],
    /// The last check's message, for the accessible announcement.
    pub announced: Option<String>,
}

impl TaskPanel {
    /// Rewrites the fields from the options' answer (a new task, a state).
    pub fn refresh(&mut self, options: &Options) {
        for (i, row) in options.answer.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                self.fields[i][j] = x.map_or_else(String::new, |v| v.to_string());
            }
        }
    }

    /// Keeps a check's message to announce.
    pub fn announce(&mut self, check: &TaskCheck) {
        self.announced = Some(check.message.clone());
    }
}
