//! # bare-egui
//!
//! The smallest eframe app that draws something: a heading, a line of text and
//! a slider, on the same eframe, egui, wgpu, profile and wasm-bindgen steps as
//! `mat4lab-web`. `cargo xtask bench` measures it beside the widget, as the floor
//! of what any egui app costs here (bytes, time to first frame, time per frame).
//!
//! On wasm32 it exports `start(canvas, animate)`, which resolves to a handle with
//! `firstFrameMs()` and `backend()`, like the widget's. With `animate` it repaints
//! every frame (the floor of an animating widget); without, only on input.
//!
//! Depends on eframe and egui only (and, on wasm32, wasm-bindgen and web-sys).

/// The bare app: one panel, a heading, a label, a slider.
#[derive(Debug, Default)]
pub struct BareApp {
    /// The slider's value.
    pub value: f32,
    /// Repaint every frame (moves the slider) instead of only on input.
    pub animate: bool,
    /// `performance.now()` (ms) of the end of the first UI pass, on the web.
    pub first_frame_ms: Option<f64>,
}

impl BareApp {
    /// Draws one frame of the app into `ui`.
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Bare egui");
        ui.label("The floor Mat4 Lab is measured against.");
        ui.add(egui::Slider::new(&mut self.value, 0.0..=1.0).text("value"));
        if self.animate {
            self.value = (self.value + 0.01) % 1.0;
            ui.ctx().request_repaint();
        }
    }
}

impl eframe::App for BareApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::CentralPanel::default().show(ui, |ui| self.frame_ui(ui));
        #[cfg(target_arch = "wasm32")]
        if self.first_frame_ms.is_none() {
            self.first_frame_ms = Some(web::now_ms());
        }
    }

    // eframe's web runner hands the app back through this (`WebRunner::app_mut`).
    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

#[cfg(target_arch = "wasm32")]
mod web;

#[cfg(target_arch = "wasm32")]
pub use web::{BareHandle, start};
