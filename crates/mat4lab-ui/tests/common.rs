//! Shared setup for the UI tests: a kittest harness rendering on lavapipe.

#![allow(dead_code)]

use std::sync::Arc;

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use mat4lab_core::options::Options;
use mat4lab_ui::Mat4LabApp;

/// A wgpu setup that only accepts Mesa's lavapipe (llvmpipe) through Vulkan.
///
/// A machine without it fails the test with the install command: these tests
/// never skip.
pub fn lavapipe_setup() -> egui_wgpu::WgpuSetup {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = egui_wgpu::wgpu::Backends::VULKAN;
    setup.native_adapter_selector = Some(Arc::new(|adapters, _surface| {
        adapters
            .iter()
            .find(|a| a.get_info().name.contains("llvmpipe"))
            .cloned()
            .ok_or_else(|| {
                let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
                format!(
                    "no lavapipe (llvmpipe) Vulkan adapter; found {names:?}. \
                     Install it with: apt-get install -y mesa-vulkan-drivers"
                )
            })
    }));
    egui_wgpu::WgpuSetup::CreateNew(setup)
}

/// A harness running the whole app at `size` with the given options.
pub fn harness(options: Options, size: [f32; 2]) -> Harness<'static, Mat4LabApp> {
    Harness::builder()
        .with_size(egui::vec2(size[0], size[1]))
        .wgpu_setup(lavapipe_setup())
        .build_eframe(move |cc| Mat4LabApp::new(cc, options, Vec::new()))
}

/// Options for the axis-angle lesson, not animating.
pub fn still(axis: [f64; 3], angle: &str) -> Options {
    let mut o = Options::default();
    o.set_all([
        ("axis", &serde_json::json!(axis)),
        ("angle", &serde_json::json!(angle)),
        ("animate", &serde_json::json!(false)),
    ])
    .expect("valid options");
    o
}

/// Reads the displayed entry `(i, j)` of the matrix called `name`.
pub fn shown_entry(h: &Harness<'_, Mat4LabApp>, name: &str, i: usize, j: usize) -> f64 {
    let prefix = format!("{name} row {i} column {j}: ");
    let node = h.get_by_label_contains(&prefix);
    // AccessKit keeps a Label's text in its value.
    let label = node.accesskit_node().value().unwrap_or_default();
    let text = label
        .strip_prefix(&prefix)
        .unwrap_or_else(|| panic!("label {label:?} does not start with {prefix:?}"));
    text.parse()
        .unwrap_or_else(|e| panic!("entry {name}_{i}{j} shows {text:?}: {e}"))
}
