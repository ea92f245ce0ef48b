//! A short message in the top bar ("Copied M as LaTeX", "Saved the view"),
//! shown for a few seconds. Kept in egui's memory, so any widget can raise one.

use egui::{Context, Id, RichText, Ui};

/// How long a message stays, seconds.
const SHOW_S: f64 = 3.0;

#[derive(Clone)]
struct Flash {
    text: String,
    until_s: f64,
}

fn id() -> Id {
    Id::unique("mat4lab_flash")
}

/// Shows `text` in the top bar for a few seconds (replacing any message shown).
pub fn show(ctx: &Context, text: String) {
    let until_s = ctx.input(|i| i.time) + SHOW_S;
    ctx.data_mut(|d| d.insert_temp(id(), Flash { text, until_s }));
    ctx.request_repaint();
}

/// Removes the message (before a screenshot of the view, which it would cover).
pub fn clear(ctx: &Context) {
    ctx.data_mut(|d| d.remove::<Flash>(id()));
}

/// Draws the message while it lasts, floating at the top right under the top
/// bar (so nothing moves when it comes and goes), and asks for the frame that
/// removes it.
pub fn ui(ui: &mut Ui) {
    let ctx = ui.ctx().clone();
    let now = ctx.input(|i| i.time);
    let Some(flash) = ctx.data(|d| d.get_temp::<Flash>(id())) else {
        return;
    };
    if now >= flash.until_s {
        ctx.data_mut(|d| d.remove::<Flash>(id()));
        return;
    }
    egui::Area::new(egui::Id::unique("mat4lab_flash_area"))
        .order(egui::Order::Foreground)
        .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-8.0, 32.0))
        .interactable(false)
        .show(&ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.add(
                    egui::Label::new(RichText::new(flash.text).strong())
                        .wrap_mode(egui::TextWrapMode::Extend),
                );
            });
        });
    ctx.request_repaint_after(std::time::Duration::from_secs_f64(flash.until_s - now));
}
