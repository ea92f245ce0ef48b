//! One WebGPU device for all the widgets of a wasm instance.
//!
//! With a device per widget, a page of ten widgets makes ten adapter and device
//! requests, and the browser's GPU process creates every pipeline and buffer ten
//! times over. WebGPU lets any number of canvases draw with one device, so the
//! widgets of an instance share one (egui-wgpu's `WgpuSetup::Existing`) and
//! each pipeline is created once. A WebGL2 context belongs to its canvas, so
//! there each widget keeps its own.
//!
//! A lost device is lost for every widget on it: each of them is told (the loader
//! restarts them with their states) and the next widget to start gets a new
//! device. The last widget to be destroyed destroys the device, which frees its
//! GPU memory now rather than at garbage collection.

use std::cell::{Cell, RefCell};

use eframe::egui_wgpu::{WgpuSetupCreateNew, WgpuSetupExisting};
use eframe::wgpu;
use wasm_bindgen::JsValue;
use wasm_bindgen_futures::JsFuture;

/// The shared device and which one it is (a new one after each loss).
#[derive(Clone)]
pub(crate) struct SharedGpu {
    /// What egui-wgpu draws with.
    pub(crate) setup: WgpuSetupExisting,
    /// Which device this is: widgets are counted by it, a loss names it.
    pub(crate) generation: u32,
}

#[derive(Clone)]
enum Slot {
    /// No device yet, or the last one was lost or destroyed.
    Empty,
    /// Being created; the promise settles (it never rejects) when it is done.
    Pending(js_sys::Promise),
    /// Ready to draw with.
    Ready(SharedGpu),
}

thread_local! {
    static SLOT: RefCell<Slot> = const { RefCell::new(Slot::Empty) };
    /// The widgets that draw (or are starting to draw) with a shared device:
    /// (widget id, generation).
    static USERS: RefCell<Vec<(u32, u32)>> = const { RefCell::new(Vec::new()) };
    static NEXT_GENERATION: Cell<u32> = const { Cell::new(1) };
}

/// The shared WebGPU device, created by the first widget that asks (the others
/// that start meanwhile wait for it). `None` when the browser gives no WebGPU
/// adapter or device, and always in the WebGL2-only build: the widget then sets
/// up graphics of its own (WebGL2, or the error that says why it cannot draw).
pub(crate) async fn get() -> Option<SharedGpu> {
    let pending = match current() {
        Some(Slot::Ready(gpu)) => return Some(gpu),
        Some(Slot::Pending(p)) => p,
        Some(Slot::Empty) | None => {
            let p = wasm_bindgen_futures::future_to_promise(async {
                let gpu = create().await;
                SLOT.with(|s| {
                    if let Ok(mut s) = s.try_borrow_mut() {
                        *s = gpu.map_or(Slot::Empty, Slot::Ready);
                    }
                });
                Ok(JsValue::UNDEFINED)
            });
            SLOT.with(|s| {
                if let Ok(mut s) = s.try_borrow_mut() {
                    *s = Slot::Pending(p.clone());
                }
            });
            p
        }
    };
    // It cannot reject: the future above always returns `Ok`.
    let _ = JsFuture::from(pending).await;
    match current() {
        Some(Slot::Ready(gpu)) => Some(gpu),
        _ => None,
    }
}

/// A copy of what the slot holds (`None` only if it is being written, which
/// cannot happen between two awaits).
fn current() -> Option<Slot> {
    SLOT.with(|s| s.try_borrow().ok().map(|s| s.clone()))
}

/// A WebGPU instance, adapter and device as egui-wgpu would make them for a
/// widget of its own (its default power preference and device descriptor, so
/// the same limits).
async fn create() -> Option<SharedGpu> {
    // No round trip to the GPU process for this: the loader chose the WebGPU
    // build because the browser gave it an adapter, and `request_adapter` below
    // says so again.
    if !cfg!(feature = "webgpu") || !has_navigator_gpu() {
        return None;
    }
    let defaults = WgpuSetupCreateNew::without_display_handle();
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::BROWSER_WEBGPU,
        ..defaults.instance_descriptor
    });
    let adapter = match instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: defaults.power_preference,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        })
        .await
    {
        Ok(adapter) => adapter,
        Err(e) => {
            log::warn!("Mat4 Lab: no WebGPU adapter to share ({e})");
            return None;
        }
    };
    let (device, queue) = match adapter
        .request_device(&(defaults.device_descriptor)(&adapter))
        .await
    {
        Ok(pair) => pair,
        Err(e) => {
            log::warn!("Mat4 Lab: no WebGPU device to share ({e})");
            return None;
        }
    };
    let generation = NEXT_GENERATION.with(|n| {
        let g = n.get();
        n.set(g.wrapping_add(1));
        g
    });
    device.set_device_lost_callback(move |reason, message| lost(generation, reason, &message));
    Some(SharedGpu {
        setup: WgpuSetupExisting {
            instance,
            adapter,
            device,
            queue,
        },
        generation,
    })
}

/// Whether `navigator.gpu` exists (wgpu's WebGPU backend needs it).
fn has_navigator_gpu() -> bool {
    let global = js_sys::global();
    js_sys::Reflect::get(&global, &JsValue::from_str("navigator"))
        .ok()
        .filter(|n| n.is_object())
        .and_then(|n| js_sys::Reflect::get(&n, &JsValue::from_str("gpu")).ok())
        .is_some_and(|gpu| gpu.is_object())
}

/// Counts `widget` as drawing with the device of `generation`.
pub(crate) fn add_user(widget: u32, generation: u32) {
    USERS.with(|u| {
        if let Ok(mut u) = u.try_borrow_mut() {
            u.push((widget, generation));
        }
    });
}

/// `widget` stopped drawing (or failed to start). The last widget of a device
/// destroys it (a lost one too: harmless); the next widget to start creates a
/// new one. Does nothing for a widget that was not counted.
pub(crate) fn remove_user(widget: u32) {
    let Some(generation) = USERS.with(|u| {
        let mut u = u.try_borrow_mut().ok()?;
        let at = u.iter().position(|(w, _)| *w == widget)?;
        Some(u.swap_remove(at).1)
    }) else {
        return;
    };
    if users_of(generation).is_empty()
        && let Some(gpu) = take_if(generation)
    {
        gpu.setup.device.destroy();
    }
}

/// The widgets counted on the device of `generation`.
fn users_of(generation: u32) -> Vec<u32> {
    USERS.with(|u| {
        u.try_borrow()
            .map(|u| {
                u.iter()
                    .filter(|(_, g)| *g == generation)
                    .map(|(w, _)| *w)
                    .collect()
            })
            .unwrap_or_default()
    })
}

/// Empties the slot if it holds the device of `generation`, and returns that device.
fn take_if(generation: u32) -> Option<SharedGpu> {
    SLOT.with(|s| {
        let mut s = s.try_borrow_mut().ok()?;
        if !matches!(&*s, Slot::Ready(gpu) if gpu.generation == generation) {
            return None;
        }
        match std::mem::replace(&mut *s, Slot::Empty) {
            Slot::Ready(gpu) => Some(gpu),
            Slot::Empty | Slot::Pending(_) => None,
        }
    })
}

thread_local! {
    /// The loader's device-lost listeners, by widget id (registered while the
    /// widget runs; wgpu's lost callback must be `Send`, so it carries the id only).
    static LOST_LISTENERS: RefCell<Vec<(u32, js_sys::Function)>> = const { RefCell::new(Vec::new()) };
}

/// Calls the loader's device-lost listener of widget `id`, if it is still registered.
pub(crate) fn device_lost(id: u32, reason: wgpu::DeviceLostReason, message: &str) {
    log::warn!("Mat4 Lab: the graphics device of widget {id} was lost ({reason:?}): {message}");
    let listener = LOST_LISTENERS.with(|l| {
        l.try_borrow()
            .ok()
            .and_then(|l| l.iter().find(|(i, _)| *i == id).map(|(_, f)| f.clone()))
    });
    if let Some(f) = listener
        && let Err(e) = f.call1(&JsValue::NULL, &JsValue::from_str(message))
    {
        log::error!("Mat4 Lab: the device-lost listener threw: {e:?}");
    }
}

/// Registers (or, with `None`, removes) the loader's device-lost listener of widget `id`.
pub(crate) fn set_lost_listener(id: u32, listener: Option<js_sys::Function>) {
    LOST_LISTENERS.with(|l| {
        if let Ok(mut l) = l.try_borrow_mut() {
            l.retain(|(i, _)| *i != id);
            if let Some(f) = listener {
                l.push((id, f));
            }
        }
    });
}

/// The device of `generation` is lost: no new widget gets it, and every widget
/// drawing with it is told (through its loader listener).
fn lost(generation: u32, reason: wgpu::DeviceLostReason, message: &str) {
    drop(take_if(generation));
    for widget in users_of(generation) {
        device_lost(widget, reason, message);
    }
}
