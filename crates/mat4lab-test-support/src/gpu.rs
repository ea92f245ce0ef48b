//! Mesa's lavapipe for the tests: the headless device and the kittest setup.

use std::sync::{Arc, OnceLock};

use mat4lab_render::Headless;

/// The lavapipe device, shared by the tests of one binary. Panics (the test
/// fails, never skips) with the install hint when lavapipe is missing.
pub fn lavapipe() -> &'static Headless {
    static DEVICE: OnceLock<Headless> = OnceLock::new();
    DEVICE.get_or_init(|| Headless::lavapipe().unwrap_or_else(|error| panic!("{error}")))
}

/// A wgpu setup (for an `egui_kittest` harness) that only accepts Mesa's
/// lavapipe through Vulkan, chosen as [`mat4lab_render::find_lavapipe`] chooses
/// it. Without lavapipe, creating the harness fails with the install command.
pub fn lavapipe_setup() -> egui_wgpu::WgpuSetup {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = egui_wgpu::wgpu::Backends::VULKAN;
    setup.native_adapter_selector = Some(Arc::new(|adapters, _surface| {
        mat4lab_render::find_lavapipe(adapters)
            .cloned()
            .map_err(|error| error.to_string())
    }));
    egui_wgpu::WgpuSetup::CreateNew(setup)
}
