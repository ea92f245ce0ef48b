//! Matrices drawn as grids of entries, row by row as in the tutorial.

use egui::{Color32, RichText, Ui};

/// Formats one entry for display: 3 decimals, no negative zero.
///
/// ```
/// assert_eq!(mat4lab_ui::format_entry(-0.0000001), "0.000");
/// assert_eq!(mat4lab_ui::format_entry(0.8660254), "0.866");
/// assert_eq!(mat4lab_ui::format_entry(-1.0), "-1.000");
/// ```
pub fn format_entry(v: f64) -> String {
    let s = format!("{v:.3}");
    if s == "-0.000" { "0.000".to_owned() } else { s }
}

/// The accessible name of entry `(i, j)` of the matrix called `name`, for screen
/// readers and UI tests: `"M row 0 column 2"`.
pub fn entry_label(name: &str, i: usize, j: usize) -> String {
    format!("{name} row {i} column {j}")
}

/// Shows a read-only matrix given by rows, with a caption, as a grid.
///
/// Each entry's accessible label is `"<name> row i column j: <value>"`.
pub fn matrix_grid<const R: usize, const C: usize>(
    ui: &mut Ui,
    name: &str,
    caption: &str,
    rows: &[[f64; C]; R],
    highlight: Option<Color32>,
) {
    ui.vertical(|ui| {
        ui.label(RichText::new(caption).strong());
        let frame = egui::Frame::group(ui.style()).inner_margin(egui::Margin::symmetric(6, 4));
        let frame = match highlight {
            Some(c) => frame.stroke(egui::Stroke::new(2.0, c)),
            None => frame,
        };
        frame.show(ui, |ui| {
            egui::Grid::new(("matrix", name))
                .spacing([10.0, 2.0])
                .min_col_width(44.0)
                .show(ui, |ui| {
                    for (i, row) in rows.iter().enumerate() {
                        for (j, v) in row.iter().enumerate() {
                            let text = format_entry(*v);
                            let label = format!("{}: {text}", entry_label(name, i, j));
                            let response = ui.with_layout(
                                egui::Layout::right_to_left(egui::Align::Center),
                                |ui| ui.label(RichText::new(&text).monospace()),
                            );
                            response
                                .inner
                                .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, &label));
                        }
                        ui.end_row();
                    }
                });
        });
    });
}
