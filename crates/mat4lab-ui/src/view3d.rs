//! The 3D view: an [`egui_wgpu`] paint callback that renders the scene with
//! [`mat4lab_render::SceneRenderer`], plus orbit and zoom input.

use egui_wgpu::wgpu;
use mat4lab_render::{OrbitCamera, SceneParams, SceneRenderer};

/// Puts a [`SceneRenderer`] into egui-wgpu's callback resources, once per device.
///
/// Returns false when there is no wgpu render state (the view then shows a note).
pub fn install_renderer(render_state: Option<&egui_wgpu::RenderState>) -> bool {
    let Some(rs) = render_state else {
        return false;
    };
    let renderer = SceneRenderer::new(&rs.device, rs.target_format);
    rs.renderer.write().callback_resources.insert(renderer);
    true
}

/// One frame's paint callback: what to draw and at which pixel size.
pub struct SceneCallback {
    /// The scene to draw.
    pub params: SceneParams,
    /// The size of the view in physical pixels.
    pub size_px: [u32; 2],
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(renderer) = resources.get_mut::<SceneRenderer>() {
            renderer.render(device, queue, egui_encoder, self.size_px, &self.params);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(renderer) = resources.get::<SceneRenderer>() {
            renderer.paint(render_pass);
        }
    }
}

/// What the view reports back after a frame.
#[derive(Debug, Clone, Copy)]
pub struct ViewResponse {
    /// The model axis (0, 1, 2) whose arrow tip the pointer is over, if any.
    pub hovered_column: Option<usize>,
    /// Where the view is, in points (for saving it as an image).
    pub rect: egui::Rect,
}

/// Shows the 3D view filling `ui`'s available space, with orbit (drag, one
/// finger, arrow keys), zoom (wheel, pinch, +/-), pan (two fingers) and reset
/// (double-click, R or Home).
pub fn view_ui(
    ui: &mut egui::Ui,
    camera: &mut OrbitCamera,
    params: &SceneParams,
    has_gpu: bool,
) -> ViewResponse {
    let size = ui.available_size().max(egui::vec2(64.0, 64.0));
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Image,
            true,
            "3D view: drag, one finger or arrow keys to orbit, wheel, pinch or +/- to zoom, two fingers to pan, R to reset",
        )
    });
    let mut out = ViewResponse {
        hovered_column: None,
        rect,
    };

    // Two fingers (or more) on the view pinch to zoom and slide to pan; they
    // do not orbit. One finger or the mouse drags to orbit.
    let pinch = ui
        .input(egui::InputState::multi_touch)
        .filter(|t| t.num_touches >= 2 && rect.contains(t.center_pos));
    if let Some(touch) = pinch {
        camera.zoom(1.0 / touch.zoom_delta);
        camera.pan(
            touch.translation_delta.x,
            touch.translation_delta.y,
            rect.height(),
        );
    } else if response.dragged() {
        let d = response.drag_delta();
        camera.orbit(-d.x * 0.01, d.y * 0.01);
    }
    if response.double_clicked() {
        *camera = OrbitCamera::default();
    }
    if response.hovered() && pinch.is_none() {
        let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        if scroll.abs() > f32::EPSILON {
            camera.zoom((-scroll * 0.002).exp());
        }
        if (zoom - 1.0).abs() > f32::EPSILON {
            camera.zoom(1.0 / zoom);
        }
    }
    if response.clicked() {
        response.request_focus();
    }
    if response.has_focus() {
        ui.input(|i| {
            let step = 0.08;
            if i.key_down(egui::Key::ArrowLeft) {
                camera.orbit(step, 0.0);
            }
            if i.key_down(egui::Key::ArrowRight) {
                camera.orbit(-step, 0.0);
            }
            if i.key_down(egui::Key::ArrowUp) {
                camera.orbit(0.0, step);
            }
            if i.key_down(egui::Key::ArrowDown) {
                camera.orbit(0.0, -step);
            }
            if i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals) {
                camera.zoom(0.9);
            }
            if i.key_pressed(egui::Key::Minus) {
                camera.zoom(1.0 / 0.9);
            }
            if i.key_pressed(egui::Key::R) || i.key_pressed(egui::Key::Home) {
                *camera = OrbitCamera::default();
            }
        });
        ui.painter().rect_stroke(
            rect,
            2.0,
            ui.visuals().selection.stroke,
            egui::StrokeKind::Inside,
        );
    }

    let ppp = ui.ctx().pixels_per_point();
    // The pixels of the viewport egui gives the callback (each edge rounded to
    // a pixel, see `ViewportInPixels::from_points`): the scene is rendered at
    // exactly that size, so the blit copies it texel for pixel. Rounding the
    // width instead could make it one pixel off at a fractional scale (a 1.5×
    // projector), and the whole view was resampled, a little blurred.
    let edge = |x: f32| (x * ppp).round();
    let size_px = [
        ((edge(rect.max.x) - edge(rect.min.x)) as u32).max(1),
        ((edge(rect.max.y) - edge(rect.min.y)) as u32).max(1),
    ];
    let mut params = params.clone();
    params.camera = *camera;

    // Hover linking: the pointer over an axis tip of the model.
    if let Some(pointer) = response.hover_pos() {
        let local = (pointer - rect.min) * ppp;
        for (j, tip) in mat4lab_render::MODEL_MARKERS.iter().enumerate() {
            let world = params.world_from_model.transform_point3(*tip);
            if let Some(p) = mat4lab_render::project_to_screen(camera, size_px, world) {
                let d = egui::vec2(p[0] - local.x, p[1] - local.y).length() / ppp;
                if d < 14.0 {
                    out.hovered_column = Some(j);
                }
            }
        }
    }

    if has_gpu {
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(
            rect,
            SceneCallback { params, size_px },
        ));
    } else {
        ui.painter()
            .rect_filled(rect, 4.0, ui.visuals().extreme_bg_color);
        ui.painter().text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "3D view unavailable: no GPU renderer",
            egui::FontId::proportional(14.0),
            ui.visuals().warn_fg_color,
        );
    }
    out
}
