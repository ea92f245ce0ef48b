//! The orbit camera and the CPU twin of the GPU projection.

use glam::{DVec3, DVec4, Mat4, Vec3};

/// Smallest and largest camera distance from the origin (world units).
const DISTANCE_RANGE: (f32, f32) = (1.5, 40.0);
/// Pitch is kept inside ±this (radians, about 84°) so the view never flips over the pole.
const MAX_PITCH_RAD: f32 = 1.47;
/// Near and far clip planes (world units); the scene spans a few units.
const NEAR: f32 = 0.05;
const FAR: f32 = 200.0;

/// Orbit camera looking at a target point (the origin unless the view was
/// framed to show a model that moved away from it).
///
/// The eye sits at `distance` from the target, at longitude `yaw_rad` and latitude
/// `pitch_rad`: yaw 0 and pitch 0 look from +z toward the origin with +x right and
/// +y up; positive yaw moves the eye toward +x, positive pitch moves it up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// Rotation of the eye about the world +y axis (radians), from +z toward +x.
    pub yaw_rad: f32,
    /// Elevation of the eye above the xz plane (radians), clamped by [`OrbitCamera::orbit`].
    pub pitch_rad: f32,
    /// Distance from the eye to the origin (world units).
    pub distance: f32,
    /// Vertical field of view (radians).
    pub vertical_fov_rad: f32,
    /// The point looked at (world space); orbiting turns about it.
    pub target: Vec3,
}

/// How far from the origin a pan may take the target (world units): far
/// beyond any lesson's model, near enough that Reset view is never needed
/// to find the scene again after a wild swipe.
const PAN_LIMIT: f32 = 50.0;

impl Default for OrbitCamera {
    /// A 3/4 view, slightly from above and from the right: +x points right and a
    /// little toward the viewer, +y up, +z toward the viewer and to the left, so all
    /// three axes are visible and distinguishable.
    fn default() -> Self {
        Self {
            yaw_rad: 35_f32.to_radians(),
            pitch_rad: 24_f32.to_radians(),
            distance: 5.6,
            vertical_fov_rad: 40_f32.to_radians(),
            target: Vec3::ZERO,
        }
    }
}

impl OrbitCamera {
    /// The eye position in world space.
    pub fn eye_in_world(&self) -> Vec3 {
        self.target + self.distance * self.back()
    }

    /// The unit direction from the target toward the eye.
    fn back(&self) -> Vec3 {
        let (sin_yaw, cos_yaw) = self.yaw_rad.sin_cos();
        let (sin_pitch, cos_pitch) = self.pitch_rad.sin_cos();
        Vec3::new(cos_pitch * sin_yaw, sin_pitch, cos_pitch * cos_yaw)
    }

    /// The view matrix: world space to the camera's right-handed view space
    /// (looking down −z, y up).
    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye_in_world(), self.target, Vec3::Y)
    }

    /// The camera's projection times view: world space to wgpu clip space
    /// (right-handed, depth `0..1`). `aspect` is width / height.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let clip_from_view = Mat4::perspective_rh(self.vertical_fov_rad, aspect, NEAR, FAR);
        clip_from_view * self.view_from_world()
    }

    /// Turns the camera about the origin: `delta_yaw` about world +y, `delta_pitch`
    /// up or down. Pitch stays within ±84° so the view never flips.
    pub fn orbit(&mut self, delta_yaw: f32, delta_pitch: f32) {
        if delta_yaw.is_finite() {
            self.yaw_rad = (self.yaw_rad + delta_yaw).rem_euclid(std::f32::consts::TAU);
        }
        if delta_pitch.is_finite() {
            self.pitch_rad = (self.pitch_rad + delta_pitch).clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD);
        }
    }

    /// Multiplies the distance by `factor` (< 1 zooms in), kept within 1.5 to 40
    /// units. Non-positive or non-finite factors are ignored.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1);
        }
    }

    /// Slides the target (and the eye with it) across the view, so that what
    /// was under the fingers follows them: `dx`, `dy` are screen points
    /// (right, down) on a view `view_height` points tall. Non-finite or
    /// degenerate input is ignored.
    pub fn pan(&mut self, dx: f32, dy: f32, view_height: f32) {
        if !(dx.is_finite() && dy.is_finite() && view_height.is_finite() && view_height > 0.0) {
            return;
        }
        // World units per point at the target's depth.
        let per_point = 2.0 * self.distance * (self.vertical_fov_rad * 0.5).tan() / view_height;
        let (right, up, _) = self.basis_in_world();
        let moved = self.target - right * dx * per_point + up * dy * per_point;
        if moved.is_finite() && moved.length() < PAN_LIMIT {
            self.target = moved;
        }
    }

    /// The unit directions right, up and back (toward the eye) of the camera, in world space.
    pub(crate) fn basis_in_world(&self) -> (Vec3, Vec3, Vec3) {
        let back = self.back().normalize_or(Vec3::Z);
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        (right, up, back)
    }
}

impl OrbitCamera {
    /// Whether every point of `points` is inside the view at `aspect`
    /// (width / height), with `margin` of the half-extent to spare
    /// (0.1: within 90 % of the way from the center to each edge).
    pub fn sees_all(&self, points: &[DVec3], aspect: f32, margin: f32) -> bool {
        let clip_from_world = self.clip_from_world(aspect).as_dmat4();
        let limit = f64::from(1.0 - margin);
        points.iter().all(|p| {
            let clip = clip_from_world * DVec4::from((*p, 1.0));
            clip.w > 1e-9 && (clip.x / clip.w).abs() <= limit && (clip.y / clip.w).abs() <= limit
        })
    }

    /// This camera's direction, looking at the center of `points` from far
    /// enough that all of them fit the view at `aspect` with 10 % to spare;
    /// never closer than `self` (a small scene keeps its size). Non-finite
    /// points are left out; with none left, `self` is returned.
    pub fn framing(&self, points: &[DVec3], aspect: f32) -> OrbitCamera {
        let finite: Vec<Vec3> = points
            .iter()
            .filter(|p| p.is_finite())
            .map(|p| p.as_vec3())
            .collect();
        let Some(first) = finite.first() else {
            return *self;
        };
        let (lo, hi) = finite
            .iter()
            .fold((*first, *first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let center = (lo + hi) * 0.5;
        let radius = finite
            .iter()
            .map(|p| p.distance(center))
            .fold(0.0_f32, f32::max);
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        // The narrower of the two fields of view decides.
        let half_v = self.vertical_fov_rad * 0.5;
        let half_h = (half_v.tan() * aspect).atan();
        let half = half_v.min(half_h).max(0.05);
        let needed = radius / half.sin() / 0.9;
        OrbitCamera {
            target: center,
            distance: needed
                .max(self.distance)
                .clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1),
            ..*self
        }
    }
}

/// Screen position in pixels (origin top-left, x right, y down) of a world point,
/// as the GPU draws it at `size_px`, or `None` if the point is behind the camera.
///
/// Pixel `(i, j)` covers `[i, i + 1) × [j, j + 1)`, so its center is at `(i + 0.5, j + 0.5)`.
///
/// ```
/// use mat4lab_render::{project_to_screen, OrbitCamera};
/// let camera = OrbitCamera::default();
/// let origin = project_to_screen(&camera, [320, 240], glam::DVec3::ZERO).unwrap();
/// assert!((origin[0] - 160.0).abs() < 1e-3 && (origin[1] - 120.0).abs() < 1e-3);
/// ```
pub fn project_to_screen(
    camera: &OrbitCamera,
    size_px: [u32; 2],
    point_in_world: DVec3,
) -> Option<[f32; 2]> {
    let [width, height] = size_px.map(|side| f64::from(side.max(1)));
    let clip_from_world = camera.clip_from_world((width / height) as f32).as_dmat4();
    let clip = clip_from_world * DVec4::from((point_in_world, 1.0));
    if clip.w <= 1e-9 {
        return None;
    }
    let ndc_x = clip.x / clip.w;
    let ndc_y = clip.y / clip.w;
    Some([
        ((ndc_x * 0.5 + 0.5) * width) as f32,
        ((0.5 - ndc_y * 0.5) * height) as f32,
    ])
}
