//! What the app put on the clipboard.

/// The texts a frame put on the clipboard (its `CopyText` commands), in order:
/// pass an `egui_kittest` harness's `output()`.
pub fn copied_texts(output: &egui::FullOutput) -> Vec<String> {
    output
        .platform_output
        .commands
        .iter()
        .filter_map(|c| match c {
            egui::OutputCommand::CopyText(t) => Some(t.clone()),
            _ => None,
        })
        .collect()
}
