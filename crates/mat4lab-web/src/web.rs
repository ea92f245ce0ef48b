//! The wasm32 side: [`start`], [`start_from_query`] and the [`Widget`] handle.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use eframe::egui;
use mat4lab_core::options::{OptionError, Options};
use mat4lab_core::task::TaskCheck;
use mat4lab_ui::Mat4LabApp;
use serde_json::Value;
use wasm_bindgen::prelude::*;

use crate::shared_gpu::{self, SharedGpu, device_lost, set_lost_listener};

thread_local! {
    /// The loader's panic listener (one per wasm instance; the inline widgets of
    /// a page share an instance until one of them panics).
    static PANIC_LISTENER: RefCell<Option<js_sys::Function>> = const { RefCell::new(None) };
    /// The id of the widget whose code runs now: set for its frame (`logic`,
    /// `ui` and the paint that follows in the same animation frame) and around
    /// each handle method JS calls; passed to the panic listener, so the loader
    /// knows which widget panicked.
    static CURRENT: Cell<Option<u32>> = const { Cell::new(None) };
    /// The id the next widget gets.
    static NEXT_ID: Cell<u32> = const { Cell::new(1) };
}

/// Marks widget `id` as the one running until the guard drops (then the previous one).
struct Running(Option<u32>);

impl Running {
    fn enter(id: u32) -> Self {
        Self(CURRENT.with(|c| c.replace(Some(id))))
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        CURRENT.with(|c| c.set(self.0));
    }
}

static INIT: std::sync::Once = std::sync::Once::new();

/// eframe's console logger, showing each distinct warning once per page (see
/// `log_once`): the widgets of a page share this instance, so a warning about
/// the browser or the GPU would otherwise come once per widget.
struct OncePerPage {
    inner: eframe::WebLogger,
    seen: std::sync::Mutex<crate::log_once::Seen>,
}

impl log::Log for OncePerPage {
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        self.inner.enabled(metadata)
    }

    fn log(&self, record: &log::Record<'_>) {
        if !self.inner.enabled(record.metadata()) {
            return;
        }
        let line = format!("{}: {}", record.target(), record.args());
        // A poisoned lock (a panic while logging) shows everything.
        let show = self
            .seen
            .lock()
            .map_or(true, |mut seen| seen.show(record.level(), &line));
        if show {
            self.inner.log(record);
        }
    }

    fn flush(&self) {}
}

/// Routes `log` to the console and installs the panic hook, once per page.
fn init_once() {
    INIT.call_once(|| {
        // A second logger can only come from another copy of this crate; keep theirs.
        let logger = OncePerPage {
            inner: eframe::WebLogger::new(log::LevelFilter::Info),
            seen: std::sync::Mutex::new(crate::log_once::Seen::default()),
        };
        let installed = log::set_boxed_logger(Box::new(logger))
            .map(|()| log::set_max_level(log::LevelFilter::Info));
        if installed.is_err() {
            web_sys::console::warn_1(&"Mat4 Lab: a logger was already installed".into());
        }
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let message = info.to_string();
            let widget = CURRENT
                .with(Cell::get)
                .map_or(JsValue::UNDEFINED, JsValue::from);
            PANIC_LISTENER.with(|cell| {
                // A panic inside the listener itself must not recurse.
                if let Ok(listener) = cell.try_borrow()
                    && let Some(f) = listener.as_ref()
                {
                    // An error thrown by the listener has nowhere better to go.
                    let _ = f.call2(&JsValue::NULL, &JsValue::from_str(&message), &widget);
                }
            });
            previous(info);
        }));
    });
}

/// Registers the function called when the wasm code panics, with the panic
/// message and the id ([`Widget::id`]) of the widget whose code was running
/// (`undefined` if none). After a panic this wasm instance cannot be trusted:
/// the loader shows the message in that widget and moves the others to a
/// fresh instance.
#[wasm_bindgen(js_name = setPanicListener)]
pub fn set_panic_listener(listener: js_sys::Function) {
    init_once();
    PANIC_LISTENER.with(|cell| {
        if let Ok(mut slot) = cell.try_borrow_mut() {
            *slot = Some(listener);
        }
    });
}

/// State shared between the handle and the running app.
#[derive(Default)]
struct Shared {
    /// This widget's id (see [`Widget::id`]).
    id: u32,
    /// `performance.now()` at the end of the first UI pass (its paint follows in
    /// the same animation frame).
    first_frame_ms: Cell<Option<f64>>,
    /// The loader's change dispatcher, called with the state JSON text.
    on_change: RefCell<Option<js_sys::Function>>,
    /// The loader's check dispatcher, called after every check of the task
    /// (the widget's Check button or `check()`) with the result JSON text
    /// and the state JSON text.
    on_check: RefCell<Option<js_sys::Function>>,
    /// The egui context, to request a repaint after `set()`.
    ctx: RefCell<Option<egui::Context>>,
    /// `"webgpu"`, `"webgl2"`, or `"none"`: the wgpu backend in use.
    backend: RefCell<String>,
    /// The loader's frame hook, called after each UI pass with whether egui
    /// wants another frame (the loader holds an idle widget's frame requests).
    on_frame: RefCell<Option<js_sys::Function>>,
    /// UI passes run so far.
    frames: Cell<u32>,
    /// Whether the last pass used dark visuals.
    dark: Cell<bool>,
    /// Test only: set by [`Widget::test_panic`]; the next UI pass panics.
    panic_requested: Cell<bool>,
    /// The widget's own WebGPU device, destroyed with the widget (wgpu's web
    /// device is only freed by the garbage collector otherwise). `None` on
    /// WebGL2, and on the shared device (`shared_gpu` destroys that one with its
    /// last widget).
    device: RefCell<Option<eframe::wgpu::Device>>,
}

impl Shared {
    fn notify(&self, options: &Options) {
        let Ok(slot) = self.on_change.try_borrow() else {
            return;
        };
        if let Some(f) = slot.as_ref()
            && let Err(e) = f.call1(
                &JsValue::NULL,
                &JsValue::from_str(&crate::state_json(options)),
            )
        {
            log::error!("Mat4 Lab: the change listener threw: {e:?}");
        }
    }

    fn notify_check(&self, check: &TaskCheck, options: &Options) {
        let Ok(slot) = self.on_check.try_borrow() else {
            return;
        };
        if let Some(f) = slot.as_ref()
            && let Err(e) = f.call2(
                &JsValue::NULL,
                &JsValue::from_str(&check.to_json().to_string()),
                &JsValue::from_str(&crate::state_json(options)),
            )
        {
            log::error!("Mat4 Lab: the check listener threw: {e:?}");
        }
    }

    fn request_repaint(&self) {
        if let Ok(ctx) = self.ctx.try_borrow()
            && let Some(ctx) = ctx.as_ref()
        {
            ctx.request_repaint();
        }
    }
}

/// The app eframe runs: [`Mat4LabApp`] plus what the web handle needs
/// (`as_any_mut` for [`eframe::WebRunner::app_mut`], the first-frame time).
struct WebApp {
    app: Mat4LabApp,
    shared: Rc<Shared>,
    /// Whether a "Save view as PNG" was under way at the end of the last frame.
    saving: bool,
}

impl eframe::App for WebApp {
    fn logic(&mut self, ctx: &egui::Context, frame: &mut eframe::Frame) {
        // Not reset at the end: the paint of this frame is this widget's too.
        CURRENT.with(|c| c.set(Some(self.shared.id)));
        self.app.logic(ctx, frame);
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        CURRENT.with(|c| c.set(Some(self.shared.id)));
        if self.shared.panic_requested.get() {
            // Test only (issue #8): what a bug in a frame would do.
            panic!("a test panic, requested with __testPanic()");
        }
        self.app.ui(ui, frame);
        let saving = self.app.saving_view();
        if saving && !self.saving {
            // Info, so past `release_max_level_warn`: says the press landed
            // before the (maybe slow) readback; the tests wait for this line.
            web_sys::console::info_1(&"Mat4 Lab: saving the 3D view as PNG".into());
        }
        self.saving = saving;
        let shared = &self.shared;
        shared.frames.set(shared.frames.get().saturating_add(1));
        shared.dark.set(ui.visuals().dark_mode);
        let wants_more = ui.ctx().has_requested_repaint();
        if let Ok(hook) = shared.on_frame.try_borrow()
            && let Some(f) = hook.as_ref()
            && let Err(e) = f.call1(&JsValue::NULL, &JsValue::from_bool(wants_more))
        {
            log::error!("Mat4 Lab: the frame hook threw: {e:?}");
        }
        if self.shared.first_frame_ms.get().is_none() {
            let now = now_ms();
            self.shared.first_frame_ms.set(Some(now));
            log::info!("Mat4 Lab: first frame at {now:.0} ms after navigation");
        }
    }

    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        self.app.clear_color(visuals)
    }

    fn raw_input_hook(&mut self, ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        self.app.raw_input_hook(ctx, raw_input);
    }
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

fn backend_name(backend: eframe::wgpu::Backend) -> &'static str {
    match backend {
        eframe::wgpu::Backend::BrowserWebGpu => "webgpu",
        eframe::wgpu::Backend::Gl => "webgl2",
        _ => "other",
    }
}

/// JS value → JSON, through `JSON.stringify` (`undefined` becomes `null`).
fn js_to_json(value: &JsValue) -> Result<Value, OptionError> {
    if value.is_undefined() || value.is_null() {
        return Ok(Value::Null);
    }
    let bad = |message: String| OptionError {
        key: "(options)".to_owned(),
        message,
    };
    let text = js_sys::JSON::stringify(value)
        .map_err(|e| bad(format!("cannot be written as JSON: {}", js_error_text(&e))))?;
    let text: String = text.into();
    serde_json::from_str(&text).map_err(|e| bad(format!("not valid JSON: {e}")))
}

fn js_error_text(e: &JsValue) -> String {
    if let Some(s) = e.as_string() {
        return s;
    }
    if let Some(err) = e.dyn_ref::<js_sys::Error>() {
        return err.message().into();
    }
    format!("{e:?}")
}

/// eframe's options for a widget: the page's shared WebGPU device when there is
/// one (see `shared_gpu`), else a setup of its own.
fn web_options(shared_gpu: Option<&SharedGpu>) -> eframe::WebOptions {
    let mut options = eframe::WebOptions::default();
    if let Some(gpu) = shared_gpu {
        options.wgpu_options.wgpu_setup = gpu.setup.clone().into();
    } else if let eframe::egui_wgpu::WgpuSetup::CreateNew(create_new) =
        &mut options.wgpu_options.wgpu_setup
    {
        // WebGPU when the browser gives an adapter, else WebGL2; a backend whose
        // Cargo feature is off is simply not compiled in.
        create_new.instance_descriptor.backends =
            eframe::wgpu::Backends::BROWSER_WEBGPU | eframe::wgpu::Backends::GL;
    }
    options
}

/// Starts a widget on `canvas` (already in the document) with `options`, a JS
/// object of options (as `mount()` takes them; `data-*` values arrive as strings).
///
/// Bad options never fail the start: each keeps its default and is listed in
/// [`Widget::messages`] (and shown in the widget, and logged). The promise
/// rejects with an `Error` only when the widget cannot run at all (no WebGPU
/// adapter and no WebGL2).
#[wasm_bindgen]
pub async fn start(
    canvas: web_sys::HtmlCanvasElement,
    options: JsValue,
) -> Result<Widget, JsValue> {
    init_once();
    let (options, rejected) = match js_to_json(&options) {
        Ok(value) => crate::options_from_value(&value),
        Err(e) => (Options::default(), vec![e]),
    };
    start_with(canvas, options, rejected).await
}

/// Starts a widget on `canvas` from a query string (`?lesson=axis-angle&angle=30deg`,
/// as `embed.html` receives it); the values are parsed as text, like `data-*`.
#[wasm_bindgen(js_name = startFromQuery)]
pub async fn start_from_query(
    canvas: web_sys::HtmlCanvasElement,
    query: String,
) -> Result<Widget, JsValue> {
    init_once();
    let (options, rejected) = crate::options_from_query(&query);
    start_with(canvas, options, rejected).await
}

/// A fresh seed from `Math.random()` (see [`crate::seed_from_unit`]).
fn random_seed() -> u64 {
    crate::seed_from_unit(js_sys::Math::random())
}

/// Gives a task that draws without a seed one of its own (each student gets
/// their own problem, kept in `state()` and share links): `seed` if given,
/// else a random one. A failure (none is expected: the draws were checked
/// with the task) is logged and the options stay as they were.
fn seed_task(options: &mut Options, seed: Option<u64>) {
    if let Err(e) = crate::ensure_seed(options, seed.unwrap_or_else(random_seed)) {
        log::error!("Mat4 Lab: could not seed the task: {e}");
    }
}

async fn start_with(
    canvas: web_sys::HtmlCanvasElement,
    mut options: Options,
    rejected: Vec<OptionError>,
) -> Result<Widget, JsValue> {
    seed_task(&mut options, None);
    let messages: Vec<String> = rejected.iter().map(crate::rejected_message).collect();
    let id = NEXT_ID.with(|n| {
        let id = n.get();
        n.set(id.wrapping_add(1));
        id
    });
    let _running = Running::enter(id);
    let shared = Rc::new(Shared {
        id,
        ..Shared::default()
    });
    // (Always `None` in the WebGL2-only build: no WebGPU backend to share.)
    let gpu = shared_gpu::get().await;
    let generation = gpu.as_ref().map(|g| g.generation);
    // Counted from now: a widget destroyed while this one starts must not take
    // the device with it.
    if let Some(generation) = generation {
        shared_gpu::add_user(id, generation);
    }
    let runner = eframe::WebRunner::new();
    let creator: eframe::AppCreator<'static> = Box::new({
        let shared = Rc::clone(&shared);
        move |cc| {
            let (name, adapter) = match cc.wgpu_render_state.as_ref() {
                Some(rs) => {
                    let info = rs.adapter.get_info();
                    (backend_name(info.backend), info.name)
                }
                None => ("none", String::new()),
            };
            log::info!("Mat4 Lab: rendering with {name} (adapter \"{adapter}\")");
            // A shared device has its lost callback already (it tells every widget on it).
            if let Some(rs) = cc.wgpu_render_state.as_ref()
                && generation.is_none()
            {
                if name == "webgpu" {
                    *shared.device.borrow_mut() = Some(rs.device.clone());
                }
                // A lost device (driver reset, GPU process crash, `destroy()`)
                // draws nothing more: the loader restarts the widget on a new one.
                rs.device.set_device_lost_callback(move |reason, message| {
                    device_lost(id, reason, &message);
                });
            }
            *shared.backend.borrow_mut() = name.to_owned();
            *shared.ctx.borrow_mut() = Some(cc.egui_ctx.clone());
            let mut app = Mat4LabApp::new(cc, options, rejected);
            let notify = Rc::clone(&shared);
            app.set_on_change(Box::new(move |o: &Options| notify.notify(o)));
            let notify = Rc::clone(&shared);
            app.set_on_check(Box::new(move |c: &TaskCheck, o: &Options| {
                notify.notify_check(c, o);
            }));
            // "Save view as PNG": the browser encodes and downloads it.
            app.set_png_sink(crate::png_download::sink());
            // "Third-party notices": the file beside the loader, wherever the page is.
            app.set_notices(crate::notices_url::notices());
            app.set_text_view_available();
            Ok(Box::new(WebApp {
                app,
                shared,
                saving: false,
            }))
        }
    });
    if let Err(e) = runner
        .start(canvas.clone(), web_options(gpu.as_ref()), creator)
        .await
    {
        runner.destroy();
        shared_gpu::remove_user(id);
        let why = js_error_text(&e);
        let message = format!(
            "Mat4 Lab could not start its graphics: {why}. It needs a browser with WebGPU or WebGL2 \
             (and hardware acceleration switched on)."
        );
        log::error!("{message}");
        return Err(js_sys::Error::new(&message).into());
    }
    let backend = shared.backend.borrow().clone();
    Ok(Widget {
        runner,
        canvas,
        backend,
        messages,
        shared,
    })
}

/// One running widget, as returned by [`start`]. The loader (`web/src/widget.ts`) wraps it in
/// the public handle.
#[wasm_bindgen]
pub struct Widget {
    runner: eframe::WebRunner,
    canvas: web_sys::HtmlCanvasElement,
    backend: String,
    messages: Vec<String>,
    shared: Rc<Shared>,
}

/// Rows of a matrix as a JS array of arrays.
fn rows_to_js(rows: [[f64; 4]; 4]) -> JsValue {
    let out = js_sys::Array::new();
    for row in rows {
        let r = js_sys::Array::new();
        for x in row {
            r.push(&JsValue::from_f64(x));
        }
        out.push(&r);
    }
    out.into()
}

impl Widget {
    fn replace_with(
        &self,
        mut options: Options,
        rejected: &[OptionError],
    ) -> Result<Vec<String>, JsError> {
        let _running = Running::enter(self.shared.id);
        {
            let mut app = self
                .runner
                .app_mut::<WebApp>()
                .ok_or_else(|| self.stopped())?;
            // Back to the author's options (a reset): the same problem, with
            // the seed this widget drew.
            seed_task(&mut options, app.app.options().seed);
            app.app.replace_options(options);
        }
        self.shared.request_repaint();
        Ok(rejected.iter().map(crate::rejected_message).collect())
    }

    fn stopped(&self) -> JsError {
        match self.runner.panic_summary() {
            Some(p) => JsError::new(&format!("Mat4 Lab has crashed: {}", p.message())),
            None => JsError::new("Mat4 Lab: this widget was destroyed"),
        }
    }
}

#[wasm_bindgen]
impl Widget {
    /// The lesson's result matrix as 4 rows (`m[i][j]` is `M_ij`), or `null` for a
    /// lesson that has no result yet.
    pub fn matrix(&self) -> Result<JsValue, JsError> {
        let _running = Running::enter(self.shared.id);
        let app = self
            .runner
            .app_mut::<WebApp>()
            .ok_or_else(|| self.stopped())?;
        Ok(app.app.matrix_rows().map_or(JsValue::NULL, rows_to_js))
    }

    /// The rotation block of the lesson's result in every form, as JSON text
    /// (`{ axis, angle, quaternion: [w, x, y, z], euler: { order, angles },
    /// gimbal_lock }`), or `undefined` when the block is not a rotation.
    pub fn rotation(&self) -> Result<Option<String>, JsError> {
        let _running = Running::enter(self.shared.id);
        let app = self
            .runner
            .app_mut::<WebApp>()
            .ok_or_else(|| self.stopped())?;
        Ok(app.app.rotation().map(|v| v.to_string()))
    }

    /// Replaces every option, leniently, as a new widget would start with
    /// `options` (a bad one keeps its default); returns the messages about the
    /// rejected ones. Used by `reset()` and to restore a saved state.
    pub fn replace(&self, options: JsValue) -> Result<Vec<String>, JsError> {
        let (options, rejected) = match js_to_json(&options) {
            Ok(value) => crate::options_from_value(&value),
            Err(e) => (Options::default(), vec![e]),
        };
        self.replace_with(options, &rejected)
    }

    /// Like [`Widget::replace`], from a query string (`embed.html`'s options).
    #[wasm_bindgen(js_name = replaceFromQuery)]
    pub fn replace_from_query(&self, query: String) -> Result<Vec<String>, JsError> {
        let (options, rejected) = crate::options_from_query(&query);
        self.replace_with(options, &rejected)
    }

    /// The query string of a share link (`?state=…`, the state JSON in base64url).
    #[wasm_bindgen(js_name = shareQuery)]
    pub fn share_query(&self) -> Result<String, JsError> {
        let _running = Running::enter(self.shared.id);
        let app = self
            .runner
            .app_mut::<WebApp>()
            .ok_or_else(|| self.stopped())?;
        Ok(crate::share_query(app.app.options()))
    }

    /// The checks of the accessibility mirror, as JSON text: `[[name, residual], …]`.
    pub fn checks(&self) -> Result<String, JsError> {
        let _running = Running::enter(self.shared.id);
        let app = self
            .runner
            .app_mut::<WebApp>()
            .ok_or_else(|| self.stopped())?;
        let checks = crate::mirror_checks(app.app.options());
        Ok(serde_json::json!(checks).to_string())
    }

    /// Pauses (`false`) or resumes (`true`) the widget's animation: while the
    /// widget is off screen or the page hidden it requests no frames.
    #[wasm_bindgen(js_name = setVisible)]
    pub fn set_visible(&self, visible: bool) -> Result<(), JsError> {
        let _running = Running::enter(self.shared.id);
        {
            let mut app = self
                .runner
                .app_mut::<WebApp>()
                .ok_or_else(|| self.stopped())?;
            app.app.set_visible(visible);
        }
        if visible {
            self.shared.request_repaint();
        }
        Ok(())
    }

    /// Whether the page prefers more contrast (`prefers-contrast: more` or
    /// `forced-colors: active`): `theme: "auto"` then shows the high-contrast
    /// theme (the state keeps `auto`).
    #[wasm_bindgen(js_name = setPrefersContrast)]
    pub fn set_prefers_contrast(&self, prefers: bool) -> Result<(), JsError> {
        let _running = Running::enter(self.shared.id);
        {
            let mut app = self
                .runner
                .app_mut::<WebApp>()
                .ok_or_else(|| self.stopped())?;
            app.app.set_prefers_contrast(prefers);
        }
        self.shared.request_repaint();
        Ok(())
    }

    /// Asks for one more frame (after the loader lets held frames go).
    #[wasm_bindgen(js_name = requestRepaint)]
    pub fn request_repaint(&self) {
        self.shared.request_repaint();
    }

    /// Registers the frame hook, called after each UI pass with whether egui
    /// wants another frame (`null` removes it).
    #[wasm_bindgen(js_name = setFrameListener)]
    pub fn set_frame_listener(&self, listener: Option<js_sys::Function>) {
        if let Ok(mut slot) = self.shared.on_frame.try_borrow_mut() {
            *slot = listener;
        }
    }

    /// UI passes run so far.
    pub fn frames(&self) -> u32 {
        self.shared.frames.get()
    }

    /// Whether the last frame used dark visuals (`theme: "auto"` follows the page).
    #[wasm_bindgen(js_name = darkMode)]
    pub fn dark_mode(&self) -> bool {
        self.shared.dark.get()
    }

    /// Sets options strictly: on an error nothing changes and the thrown `Error`
    /// names the key and what was expected.
    pub fn set(&self, options: JsValue) -> Result<(), JsError> {
        let _running = Running::enter(self.shared.id);
        let value = js_to_json(&options).map_err(|e| JsError::new(&e.to_string()))?;
        {
            let mut app = self
                .runner
                .app_mut::<WebApp>()
                .ok_or_else(|| self.stopped())?;
            app.app
                .set(&value)
                .map_err(|e| JsError::new(&e.to_string()))?;
            // A new task that draws: a seed of its own, as at the start.
            if app.app.options().needs_seed() {
                let seed = serde_json::json!({ "seed": random_seed() });
                if let Err(e) = app.app.set(&seed) {
                    log::error!("Mat4 Lab: could not seed the task: {e}");
                }
            }
        }
        self.shared.request_repaint();
        Ok(())
    }

    /// Checks the task's answer as the widget's Check button does (an entries
    /// task: `answer`; a pose task: the lesson's result), counts the attempt
    /// and calls the check listener, then the change listener. Returns the
    /// result as JSON text: `{correct, score, attempts, wrong, mistake, cause,
    /// message, hints, can_reveal}`. Throws an `Error` naming `task` when no
    /// task is set.
    pub fn check(&self) -> Result<String, JsError> {
        let _running = Running::enter(self.shared.id);
        let result = {
            let mut app = self
                .runner
                .app_mut::<WebApp>()
                .ok_or_else(|| self.stopped())?;
            app.app
                .check_task()
                .map_err(|e| JsError::new(&e.to_string()))?
        };
        self.shared.request_repaint();
        Ok(result.to_json().to_string())
    }

    /// Shows the task's solution ("Show solution"), where the task offers it
    /// (`reveal: true`, after three wrong checks); else throws an `Error`
    /// naming `task` and changes nothing.
    #[wasm_bindgen(js_name = showSolution)]
    pub fn show_solution(&self) -> Result<(), JsError> {
        let _running = Running::enter(self.shared.id);
        {
            let mut app = self
                .runner
                .app_mut::<WebApp>()
                .ok_or_else(|| self.stopped())?;
            app.app
                .show_solution()
                .map_err(|e| JsError::new(&e.to_string()))?;
        }
        self.shared.request_repaint();
        Ok(())
    }

    /// Starts the task again: no attempts, an empty answer, no feedback.
    #[wasm_bindgen(js_name = resetTask)]
    pub fn reset_task(&self) -> Result<(), JsError> {
        let _running = Running::enter(self.shared.id);
        {
            let mut app = self
                .runner
                .app_mut::<WebApp>()
                .ok_or_else(|| self.stopped())?;
            app.app.reset_task();
        }
        self.shared.request_repaint();
        Ok(())
    }

    /// What the accessibility mirror says beside the matrix, as JSON text
    /// (see [`crate::mirror_json`]: the caption or lesson text, the tour step,
    /// the task and its last check).
    pub fn mirror(&self) -> Result<String, JsError> {
        let _running = Running::enter(self.shared.id);
        let app = self
            .runner
            .app_mut::<WebApp>()
            .ok_or_else(|| self.stopped())?;
        Ok(crate::mirror_json(app.app.options()).to_string())
    }

    /// Registers the one check dispatcher, called after every check of the
    /// task (the Check button and [`Widget::check`]) with the result JSON
    /// text and the state JSON text (`null` removes it).
    #[wasm_bindgen(js_name = setCheckListener)]
    pub fn set_check_listener(&self, listener: Option<js_sys::Function>) {
        if let Ok(mut slot) = self.shared.on_check.try_borrow_mut() {
            *slot = listener;
        }
    }

    /// The options that reproduce this view exactly, as JSON text (numbers in
    /// shortest round-trip form).
    pub fn state(&self) -> Result<String, JsError> {
        let _running = Running::enter(self.shared.id);
        let app = self
            .runner
            .app_mut::<WebApp>()
            .ok_or_else(|| self.stopped())?;
        Ok(crate::state_json(app.app.options()))
    }

    /// Registers the one change dispatcher, called with the state JSON text after
    /// each change the student makes in the widget (`null` removes it).
    #[wasm_bindgen(js_name = setChangeListener)]
    pub fn set_change_listener(&self, listener: Option<js_sys::Function>) {
        if let Ok(mut slot) = self.shared.on_change.try_borrow_mut() {
            *slot = listener;
        }
    }

    /// This widget's id, unique in its wasm instance (the panic listener gets
    /// the id of the widget that panicked).
    pub fn id(&self) -> u32 {
        self.shared.id
    }

    /// Registers the function called (with the browser's message) when this
    /// widget's WebGPU device is lost; `null` removes it. The widget draws
    /// nothing more after that: the loader starts a new one with its state.
    /// (A lost WebGL2 context is seen by the loader on the canvas itself.)
    #[wasm_bindgen(js_name = setDeviceLostListener)]
    pub fn set_device_lost_listener(&self, listener: Option<js_sys::Function>) {
        set_lost_listener(self.shared.id, listener);
    }

    /// The wgpu backend in use: `"webgpu"` or `"webgl2"`.
    pub fn backend(&self) -> String {
        self.backend.clone()
    }

    /// The messages about options rejected at start (each names the option).
    pub fn messages(&self) -> Vec<String> {
        self.messages.clone()
    }

    /// `performance.now()` (ms since navigation) of the first rendered frame, if any yet.
    #[wasm_bindgen(js_name = firstFrameMs)]
    pub fn first_frame_ms(&self) -> Option<f64> {
        self.shared.first_frame_ms.get()
    }

    /// **Test only** (issue #8): makes this widget's next frame panic, as a bug
    /// in the UI would, so the browser tests can check what the page shows then
    /// (the message with a Reload button in this widget, the console, and the
    /// page's other widgets restarted on a fresh wasm instance).
    /// Not part of the API: the loader's handle has it as `__testPanic()`, left
    /// out of `mat4lab.d.ts`; nothing else calls it.
    #[wasm_bindgen(js_name = __testPanic)]
    pub fn test_panic(&self) {
        let _running = Running::enter(self.shared.id);
        self.shared.panic_requested.set(true);
        self.shared.request_repaint();
    }

    /// The panic message, if the wasm code has panicked.
    #[wasm_bindgen(js_name = panicMessage)]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|p| p.message())
    }

    /// Stops the widget: unsubscribes its events, drops its GPU resources and
    /// removes its canvas from the page.
    pub fn destroy(&self) {
        let _running = Running::enter(self.shared.id);
        // First: dropping the device may report it lost, which is no fault here.
        set_lost_listener(self.shared.id, None);
        self.set_change_listener(None);
        self.set_check_listener(None);
        self.set_frame_listener(None);
        self.runner.destroy();
        if let Ok(mut ctx) = self.shared.ctx.try_borrow_mut() {
            *ctx = None;
        }
        // Frees its GPU memory now (its lost callback finds no listener: removed
        // above); a shared device only when this was the last widget on it.
        if let Ok(mut device) = self.shared.device.try_borrow_mut()
            && let Some(device) = device.take()
        {
            device.destroy();
        }
        shared_gpu::remove_user(self.shared.id);
        self.canvas.remove();
    }
}
