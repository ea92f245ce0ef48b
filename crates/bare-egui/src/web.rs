//! The wasm32 side: [`start`] and [`BareHandle`].

use wasm_bindgen::prelude::*;

use crate::BareApp;

pub(crate) fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// Starts the bare app on `canvas`; `animate` repaints every frame.
#[wasm_bindgen]
pub async fn start(
    canvas: web_sys::HtmlCanvasElement,
    animate: bool,
) -> Result<BareHandle, JsValue> {
    let runner = eframe::WebRunner::new();
    let mut options = eframe::WebOptions::default();
    if let eframe::egui_wgpu::WgpuSetup::CreateNew(create_new) =
        &mut options.wgpu_options.wgpu_setup
    {
        // The same choice as the widget's (mat4lab-web's web_options).
        create_new.instance_descriptor.backends =
            eframe::wgpu::Backends::BROWSER_WEBGPU | eframe::wgpu::Backends::GL;
    }
    let backend = std::rc::Rc::new(std::cell::RefCell::new(String::from("none")));
    let creator: eframe::AppCreator<'static> = Box::new({
        let backend = std::rc::Rc::clone(&backend);
        move |cc| {
            if let Some(rs) = cc.wgpu_render_state.as_ref() {
                *backend.borrow_mut() = match rs.adapter.get_info().backend {
                    eframe::wgpu::Backend::BrowserWebGpu => "webgpu",
                    eframe::wgpu::Backend::Gl => "webgl2",
                    _ => "other",
                }
                .to_owned();
            }
            Ok(Box::new(BareApp {
                animate,
                ..BareApp::default()
            }))
        }
    });
    runner.start(canvas, options, creator).await?;
    let backend = backend.borrow().clone();
    Ok(BareHandle { runner, backend })
}

/// The running bare app.
#[wasm_bindgen]
pub struct BareHandle {
    runner: eframe::WebRunner,
    backend: String,
}

#[wasm_bindgen]
impl BareHandle {
    /// `performance.now()` of the first frame, once drawn.
    #[wasm_bindgen(js_name = firstFrameMs)]
    pub fn first_frame_ms(&self) -> Option<f64> {
        self.runner
            .app_mut::<BareApp>()
            .and_then(|app| app.first_frame_ms)
    }

    /// `"webgpu"` or `"webgl2"`.
    pub fn backend(&self) -> String {
        self.backend.clone()
    }
}
