//! Scenes shared by the render tests.

use glam::DMat4;
use mat4lab_core::convert::Axis;
use mat4lab_core::lessons::{GimbalRing, GimbalScene};
use mat4lab_render::SceneParams;

/// The radii of the outer, middle and inner rings.
pub const GIMBAL_RADII: [f64; 3] = [1.6, 1.35, 1.1];

/// The gimbal of intrinsic Euler angles `angles_deg` in `order` (A, B, C):
/// the outer ring's frame is R_A(a), the middle's R_A(a)·R_B(b), the inner's
/// R_A(a)·R_B(b)·R_C(c); locked when b is 90°. The model sits in the inner
/// ring (its transform is the inner frame).
pub fn gimbal_scene(order: [Axis; 3], angles_deg: [f64; 3]) -> SceneParams {
    let mut frame = DMat4::IDENTITY;
    let rings = std::array::from_fn(|i| {
        frame *= DMat4::from_axis_angle(order[i].unit(), angles_deg[i].to_radians());
        GimbalRing {
            world_from_ring: frame,
            axis: order[i],
            radius: GIMBAL_RADII[i],
        }
    });
    SceneParams {
        world_from_model: frame,
        gimbal: Some(GimbalScene {
            rings,
            locked: (angles_deg[1].abs() - 90.0).abs() < 1e-9,
        }),
        ..SceneParams::default()
    }
}

/// Intrinsic ZYX: yaw about z, pitch about the new y, roll about the newest x.
pub const ZYX: [Axis; 3] = [Axis::Z, Axis::Y, Axis::X];
