//! # mat4lab-ui
//!
//! The egui side of Mat4 Lab: the lessons, the matrix grids, the typed fields and
//! the 3D view (a [`egui_wgpu`] paint callback around [`mat4lab_render`]), wrapped in
//! one [`eframe::App`], [`Mat4LabApp`], that the web and desktop shells both run.
//!
//! Data flows one way: options and edits go into [`mat4lab_core::options::Options`]
//! (validated, typed), the widgets read it, and the renderer only reads what the UI
//! hands it. Depends on core (all numbers), render (the scene), egui/eframe (UI).

mod app;
mod batch;
pub mod contrast;
mod fields;
mod flash;
pub mod fonts;
mod lessons;
mod matrix_ui;
mod rotation_ui;
mod task_ui;
mod view3d;

pub use app::{
    ChangeListener, CheckListener, Mat4LabApp, NARROW_WIDTH, NOTICES_FILE, Notices, PngSink,
};
pub use matrix_ui::format_entry;
pub use view3d::{SceneCallback, ViewResponse, install_renderer, view_ui};
