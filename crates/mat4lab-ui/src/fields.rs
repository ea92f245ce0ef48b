//! Typed input fields: text in, a parsed value out, a visible reason when the text
//! is rejected (the last good value stays in use).

use egui::{Color32, RichText, Ui};

/// A text field bound to a value of type `T` parsed by the core.
#[derive(Debug, Clone, Default)]
pub struct ParsedField {
    /// What the user typed.
    pub text: String,
    /// Why the text was rejected, if it was.
    pub error: Option<String>,
}

impl ParsedField {
    /// A field showing `text` with no error.
    pub fn new(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            error: None,
        }
    }

    /// Shows the field with an accessible `label`; when the text changed and
    /// `parse` accepts it, returns the new value. A rejection is kept and shown.
    pub fn ui<T>(
        &mut self,
        ui: &mut Ui,
        label: &str,
        width: f32,
        enabled: bool,
        parse: impl Fn(&str) -> Result<T, String>,
    ) -> Option<T> {
        let mut out = None;
        ui.horizontal(|ui| {
            let label_response = ui.label(label);
            let response = self
                .edit_ui(ui, ("parsed_field", label), width, enabled)
                .labelled_by(label_response.id);
            if response.changed() {
                match parse(&self.text) {
                    Ok(v) => {
                        self.error = None;
                        out = Some(v);
                    }
                    Err(e) => self.error = Some(e),
                }
            }
        });
        if let Some(e) = &self.error {
            ui.label(
                RichText::new(format!("⚠ {label}: {e}"))
                    .color(ui.visuals().error_fg_color)
                    .small(),
            );
        }
        out
    }
}

impl ParsedField {
    /// Shows the bare text field (no visible label, no error line) for a grid
    /// cell, named `label` for screen readers and tests, outlined in red while
    /// its text is rejected. The caller parses the text when the response
    /// reports a change.
    pub fn cell_ui(
        &mut self,
        ui: &mut Ui,
        label: &str,
        width: f32,
        enabled: bool,
    ) -> egui::Response {
        let response = self.edit_ui(ui, ("parsed_cell", label), width, enabled);
        let name = label.to_owned();
        ui.ctx()
            .accesskit_node_builder(response.id, move |node| node.set_label(name));
        response
    }

    /// The text edit itself, in the error color and outlined in red while the
    /// text is rejected (shared by [`Self::ui`] and [`Self::cell_ui`]).
    fn edit_ui(
        &mut self,
        ui: &mut Ui,
        id_salt: impl egui::AsIdSalt,
        width: f32,
        enabled: bool,
    ) -> egui::Response {
        let mut edit = egui::TextEdit::singleline(&mut self.text)
            .id_salt(id_salt)
            .desired_width(width)
            .char_limit(400);
        if self.error.is_some() {
            edit = edit.text_color(ui.visuals().error_fg_color);
        }
        let response = ui.add_enabled(enabled, edit);
        if self.error.is_some() {
            ui.painter().rect_stroke(
                response.rect.expand(1.0),
                2.0,
                egui::Stroke::new(1.5, ui.visuals().error_fg_color),
                egui::StrokeKind::Outside,
            );
        }
        response
    }
}

/// A small colored note (for "the axis was normalized" and such).
pub fn note(ui: &mut Ui, text: &str) {
    let color = note_color(ui.visuals());
    ui.label(RichText::new(text).color(color).small());
}

/// The colour of a note: light blue on dark backgrounds, dark blue on light.
pub fn note_color(visuals: &egui::Visuals) -> Color32 {
    if visuals.dark_mode {
        Color32::from_rgb(150, 190, 255)
    } else {
        Color32::from_rgb(20, 80, 170)
    }
}
