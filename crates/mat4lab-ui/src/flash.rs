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

/// Draws the message while it lasts, and asks for the frame that removes it.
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
    ui.label(RichText::new(flash.text).strong());
    ctx.request_repaint_after(std::time::Duration::from_secs_f64(flash.until_s - now));
}
