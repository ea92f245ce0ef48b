//! Renders one scene to a PNG on lavapipe, to look at the scene while working on it.
//!
//! `cargo run -p mat4lab-render --example snapshot -- OUT.png [WIDTH HEIGHT [AXIS_X AXIS_Y AXIS_Z ANGLE_DEG [light]]]`

use glam::DVec3;
use mat4lab_render::{Headless, SceneParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = args
        .first()
        .ok_or("usage: snapshot OUT.png [W H [AX AY AZ DEG [light]]]")?;
    let number = |i: usize, default: f64| -> Result<f64, Box<dyn std::error::Error>> {
        Ok(args
            .get(i)
            .map(|s| s.parse::<f64>())
            .transpose()?
            .unwrap_or(default))
    };
    let size = [number(1, 640.0)? as u32, number(2, 480.0)? as u32];
    let mut params = SceneParams::default();
    if args.len() >= 7 {
        let axis = DVec3::new(number(3, 0.0)?, number(4, 0.0)?, number(5, 1.0)?);
        let angle_rad = number(6, 0.0)?.to_radians();
        params.world_from_model = mat4lab_core::rodrigues::rotation(axis, angle_rad)?;
        params.rotation_axis = Some(axis.normalize());
        params.arc_angle_rad = Some(angle_rad);
    }
    params.dark_background = args.get(7).is_none_or(|s| s != "light");
    let headless = Headless::lavapipe()?;
    headless.render_image(size, &params)?.save(out)?;
    println!(
        "wrote {out} ({}x{}) on {}",
        size[0], size[1], headless.adapter_info.name
    );
    Ok(())
}
