//! Native per-frame CPU time of the animating lesson (axis-angle: the only one
//! that animates continuously) against
//! the bare app (animating): egui's frame CPU time, i.e. the UI pass plus
//! tessellation (what eframe reports as `frame.info().cpu_usage`), without the
//! GPU paint. Run by `cargo xtask bench`; prints one JSON object, the mean
//! milliseconds per frame of each run.
//!
//! Both run in an `egui_kittest` harness (which also builds the AccessKit tree
//! every frame, for both alike), the 3D view's renderer installed on lavapipe
//! as in the UI tests.
//!
//! `cargo run --release -p bare-egui --example frame_cpu -- [runs] [frames]`

use std::time::Instant;

use egui_kittest::Harness;
use mat4lab_test_support::lavapipe_setup;

/// Mean ms per frame over `frames` frames (after 30 warm-up frames).
fn time_frames<S>(harness: &mut Harness<'_, S>, frames: usize) -> f64 {
    harness.run_steps(30);
    let started = Instant::now();
    for _ in 0..frames {
        harness.step();
        let shapes = harness.output().shapes.clone();
        let ppp = harness.output().pixels_per_point;
        std::hint::black_box(harness.ctx.tessellate(shapes, ppp));
    }
    started.elapsed().as_secs_f64() * 1000.0 / frames as f64
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(300);
    let size = egui::vec2(960.0, 540.0);
    let mut heavy = Vec::new();
    let mut bare = Vec::new();
    for _ in 0..runs {
        let mut options = mat4lab_core::options::Options::default();
        options
            .set_all([
                ("lesson", &serde_json::json!("axis-angle")),
                ("animate", &serde_json::json!(true)),
            ])
            .map_err(|e| e.to_string())?;
        let mut h = Harness::builder()
            .with_size(size)
            .wgpu_setup(lavapipe_setup())
            .build_eframe(move |cc| mat4lab_ui::Mat4LabApp::new(cc, options, Vec::new()));
        heavy.push(time_frames(&mut h, frames));
        let mut b = Harness::builder()
            .with_size(size)
            .wgpu_setup(lavapipe_setup())
            .build_eframe(|_cc| bare_egui::BareApp {
                animate: true,
                ..Default::default()
            });
        bare.push(time_frames(&mut b, frames));
    }
    println!(
        "{}",
        serde_json::json!({ "frames_per_run": frames, "heavy_ms_per_frame": heavy, "bare_ms_per_frame": bare })
    );
    Ok(())
}
