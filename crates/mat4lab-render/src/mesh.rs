//! Triangle meshes of the scene, built on the CPU in f64 and uploaded as f32.
//!
//! Lines are thin cylinders, so they have real width on every backend (wgpu's
//! line primitives are 1 px wide). Triangles are wound counter-clockwise seen
//! from outside (checked against the vertex normals as they are added), so the
//! ghost can cull back faces.

use glam::{DVec3, Vec3};
use std::f64::consts::{PI, TAU};

/// Model-space positions of the model's three axis markers: the centers of the
/// balls at the tips of its +x, +y and +z arrows.
///
/// Under `world_from_model = M` the marker j sits at `M · MODEL_MARKERS[j]`
/// (w = 1), i.e. on the image of model axis j, column j of M.
pub const MODEL_MARKERS: [DVec3; 3] = [
    DVec3::new(ARROW_LENGTH, 0.0, 0.0),
    DVec3::new(0.0, ARROW_LENGTH, 0.0),
    DVec3::new(0.0, 0.0, ARROW_LENGTH),
];

/// Radius of the marker balls in model units (about 11 px across at the default
/// camera and 320 × 240, big enough to sample a pixel neighborhood).
pub const MARKER_RADIUS: f64 = 0.1;

/// Display colors (gamma-space RGB) of the model's x, y and z arrows: red, green, blue.
pub const ARROW_COLORS: [[f32; 3]; 3] =
    [[0.91, 0.20, 0.18], [0.20, 0.74, 0.24], [0.22, 0.44, 0.96]];

/// Display color of the rotation axis and its arc: magenta, distinct from the
/// axis colors and the model's faces on dark and light backgrounds.
pub const ROTATION_AXIS_COLOR: [f32; 3] = [0.86, 0.22, 0.80];

/// Display color of the gimbal rings that lie in one plane when the gimbal is
/// locked (the outer and the inner ring): amber, readable on both backgrounds.
/// It has no blue at all, unlike every other color of the scene (the F's
/// orange front included), so a test can tell it apart.
pub const GIMBAL_LOCK_COLOR: [f32; 3] = [0.98, 0.64, 0.0];

/// Background color (gamma-space RGB) for the dark or the light theme.
pub fn background_color(dark_background: bool) -> [f32; 3] {
    backdrop_color(dark_background, false)
}

/// The view's background for a theme: [`background_color`], or black in the
/// high-contrast theme.
pub fn backdrop_color(dark_background: bool, high_contrast: bool) -> [f32; 3] {
    if high_contrast {
        return [0.0; 3];
    }
    if dark_background {
        [0.105, 0.114, 0.133]
    } else {
        [0.965, 0.965, 0.972]
    }
}

/// Length of the model's axis arrows (model units), to the marker centers.
const ARROW_LENGTH: f64 = 1.2;
/// Model-space points the model does not reach beyond: the corners of the
/// F's outline, front and back, and the far side of each arrow's ball.
pub(crate) fn model_extent_points() -> Vec<DVec3> {
    let reach = (ARROW_LENGTH + MARKER_RADIUS) / ARROW_LENGTH;
    body_corners()
        .into_iter()
        .chain(MODEL_MARKERS.iter().map(|m| *m * reach))
        .collect()
}

/// The corners of the F's outline in model space, front (`+z`) and back: the
/// points the model's body (what the ghost and the target draw) does not reach
/// beyond.
pub(crate) fn body_corners() -> Vec<DVec3> {
    F_OUTLINE
        .iter()
        .flat_map(|[x, y]| [-F_HALF_DEPTH, F_HALF_DEPTH].map(|z| DVec3::new(*x, *y, z)))
        .collect()
}
/// Radius of the model's arrow shafts; the highlighted one is thicker.
const ARROW_RADIUS: f64 = 0.026;
const HIGHLIGHT_ARROW_RADIUS: f64 = 0.05;
/// Half length of the world axes and of the rotation axis line.
const WORLD_AXIS_HALF_LENGTH: f64 = 2.2;
const WORLD_AXIS_RADIUS: f64 = 0.012;
const ROTATION_AXIS_HALF_LENGTH: f64 = 2.15;
const ROTATION_AXIS_RADIUS: f64 = 0.02;
/// The right-hand-rule arc: centered on the axis at this distance from the origin
/// (beyond the model's markers, so it never hides the model), with this radius.
const ARC_CENTER_DISTANCE: f64 = 1.72;
const ARC_RADIUS: f64 = 0.5;
const ARC_TUBE_RADIUS: f64 = 0.02;
const ARC_HEAD_LENGTH: f64 = 0.17;
const ARC_HEAD_RADIUS: f64 = 0.06;

/// The gimbal's rings are built at radius 1 and scaled by their radius, so their
/// tube and knob grow with the ring: the tube's radius, the knob ball's radius,
/// and the segments around the ring and around its tube.
const GIMBAL_TUBE_RADIUS: f64 = 0.024;
const GIMBAL_KNOB_RADIUS: f64 = 0.065;
const GIMBAL_SEGMENTS: u32 = 96;
const GIMBAL_TUBE_SIDES: u32 = 12;

/// How much of a surface's color comes from lighting: 1 = fully lit solid, 0 = flat color.
const SOLID_SHADING: f32 = 1.0;
const ARROW_SHADING: f32 = 0.55;
const FLAT: f32 = 0.0;

/// One vertex: position, normal (w = how much lighting applies), display color (a = alpha).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Vertex {
    pub position: [f32; 3],
    pub normal_and_shading: [f32; 4],
    pub color: [f32; 4],
}

impl Vertex {
    /// The vertex buffer layout matching `scene.wgsl`'s `VertexInput`.
    pub(crate) const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4, 2 => Float32x4];
}

/// An indexed triangle list.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    fn push_vertex(
        &mut self,
        position: DVec3,
        normal: DVec3,
        color: [f32; 4],
        shading: f32,
    ) -> u32 {
        let index = self.vertices.len() as u32;
        let n = normal.normalize_or_zero().as_vec3();
        self.vertices.push(Vertex {
            position: position.as_vec3().to_array(),
            normal_and_shading: [n.x, n.y, n.z, shading],
            color,
        });
        index
    }

    /// Adds a triangle, flipped if needed so it is counter-clockwise seen from the
    /// side its vertex normals point to.
    fn triangle(&mut self, a: u32, b: u32, c: u32) {
        let vertex = |i: u32| self.vertices.get(i as usize).copied();
        let (Some(va), Some(vb), Some(vc)) = (vertex(a), vertex(b), vertex(c)) else {
            return;
        };
        let (pa, pb, pc) = (
            Vec3::from(va.position),
            Vec3::from(vb.position),
            Vec3::from(vc.position),
        );
        let normal_sum = [va, vb, vc]
            .iter()
            .map(|v| {
                Vec3::new(
                    v.normal_and_shading[0],
                    v.normal_and_shading[1],
                    v.normal_and_shading[2],
                )
            })
            .sum::<Vec3>();
        if (pb - pa).cross(pc - pa).dot(normal_sum) < 0.0 {
            self.indices.extend_from_slice(&[a, c, b]);
        } else {
            self.indices.extend_from_slice(&[a, b, c]);
        }
    }

    /// A flat quad `a b c d` (in order around its edge) facing `normal`.
    fn quad(&mut self, corners: [DVec3; 4], normal: DVec3, color: [f32; 4], shading: f32) {
        let [a, b, c, d] = corners.map(|p| self.push_vertex(p, normal, color, shading));
        self.triangle(a, b, c);
        self.triangle(a, c, d);
    }

    /// A closed cylinder from `a` to `b`.
    fn cylinder(&mut self, a: DVec3, b: DVec3, radius: f64, color: [f32; 4], shading: f32) {
        let axis = b - a;
        let Some(direction) = axis.try_normalize() else {
            return;
        };
        let (u, v) = direction.any_orthonormal_pair();
        const SIDES: u32 = 12;
        let ring = |i: u32| {
            let t = TAU * f64::from(i) / f64::from(SIDES);
            u * t.cos() + v * t.sin()
        };
        for i in 0..SIDES {
            let (n0, n1) = (ring(i), ring(i + 1));
            let i0 = self.push_vertex(a + n0 * radius, n0, color, shading);
            let i1 = self.push_vertex(a + n1 * radius, n1, color, shading);
            let i2 = self.push_vertex(b + n1 * radius, n1, color, shading);
            let i3 = self.push_vertex(b + n0 * radius, n0, color, shading);
            self.triangle(i0, i1, i2);
            self.triangle(i0, i2, i3);
        }
        self.disc(a, -direction, (u, v), radius, color, shading);
        self.disc(b, direction, (u, v), radius, color, shading);
    }

    /// A flat disc at `center` facing `normal`, spanned by the unit vectors `(u, v)`.
    fn disc(
        &mut self,
        center: DVec3,
        normal: DVec3,
        (u, v): (DVec3, DVec3),
        radius: f64,
        color: [f32; 4],
        shading: f32,
    ) {
        const SIDES: u32 = 12;
        let c = self.push_vertex(center, normal, color, shading);
        let first = self.vertices.len() as u32;
        for i in 0..SIDES {
            let t = TAU * f64::from(i) / f64::from(SIDES);
            self.push_vertex(
                center + (u * t.cos() + v * t.sin()) * radius,
                normal,
                color,
                shading,
            );
        }
        for i in 0..SIDES {
            self.triangle(c, first + i, first + (i + 1) % SIDES);
        }
    }

    /// A cone with its base disc at `base` and its point at `tip`.
    fn cone(&mut self, base: DVec3, tip: DVec3, radius: f64, color: [f32; 4], shading: f32) {
        let Some(direction) = (tip - base).try_normalize() else {
            return;
        };
        let height = (tip - base).length();
        let (u, v) = direction.any_orthonormal_pair();
        const SIDES: u32 = 16;
        for i in 0..SIDES {
            let t0 = TAU * f64::from(i) / f64::from(SIDES);
            let t1 = TAU * f64::from(i + 1) / f64::from(SIDES);
            let tm = 0.5 * (t0 + t1);
            let radial = |t: f64| u * t.cos() + v * t.sin();
            // The side normal tilts toward the tip by the cone's half angle.
            let side_normal =
                |t: f64| (radial(t) * height + direction * radius).normalize_or_zero();
            let i0 = self.push_vertex(base + radial(t0) * radius, side_normal(t0), color, shading);
            let i1 = self.push_vertex(base + radial(t1) * radius, side_normal(t1), color, shading);
            let i2 = self.push_vertex(tip, side_normal(tm), color, shading);
            self.triangle(i0, i1, i2);
        }
        self.disc(base, -direction, (u, v), radius, color, shading);
    }

    /// A UV sphere.
    fn sphere(&mut self, center: DVec3, radius: f64, color: [f32; 4], shading: f32) {
        const STACKS: u32 = 10;
        const SLICES: u32 = 16;
        let first = self.vertices.len() as u32;
        for stack in 0..=STACKS {
            let polar = PI * f64::from(stack) / f64::from(STACKS);
            for slice in 0..=SLICES {
                let azimuth = TAU * f64::from(slice) / f64::from(SLICES);
                let n = DVec3::new(
                    polar.sin() * azimuth.cos(),
                    polar.cos(),
                    polar.sin() * azimuth.sin(),
                );
                self.push_vertex(center + n * radius, n, color, shading);
            }
        }
        let row = SLICES + 1;
        for stack in 0..STACKS {
            for slice in 0..SLICES {
                let i0 = first + stack * row + slice;
                let (i1, i2, i3) = (i0 + 1, i0 + row + 1, i0 + row);
                if stack != 0 {
                    self.triangle(i0, i1, i2);
                }
                if stack != STACKS - 1 {
                    self.triangle(i0, i2, i3);
                }
            }
        }
    }

    /// A tube along a polyline (no caps), of `radius`, with smooth normals.
    fn tube(&mut self, points: &[DVec3], radius: f64, color: [f32; 4], shading: f32) {
        const SIDES: u32 = 10;
        if points.len() < 2 {
            return;
        }
        // The turning arc's tube is rebuilt every frame: room for it at once,
        // not by doubling as it grows.
        let sides = SIDES as usize;
        self.vertices.reserve(points.len() * (sides + 1));
        self.indices.reserve((points.len() - 1) * sides * 6);
        let mut previous_ring: Option<u32> = None;
        let mut reference = None;
        for (i, &p) in points.iter().enumerate() {
            let before = points.get(i.wrapping_sub(1)).copied().unwrap_or(p);
            let after = points.get(i + 1).copied().unwrap_or(p);
            let Some(tangent) = (after - before).try_normalize() else {
                continue;
            };
            // Parallel transport of the ring frame, so the tube does not twist.
            let seed: DVec3 = reference.unwrap_or_else(|| tangent.any_orthogonal_vector());
            let u =
                (seed - tangent * seed.dot(tangent)).normalize_or(tangent.any_orthogonal_vector());
            let v = tangent.cross(u);
            reference = Some(u);
            let ring_start = self.vertices.len() as u32;
            for side in 0..=SIDES {
                let t = TAU * f64::from(side) / f64::from(SIDES);
                let n = u * t.cos() + v * t.sin();
                self.push_vertex(p + n * radius, n, color, shading);
            }
            if let Some(prev) = previous_ring {
                for side in 0..SIDES {
                    let (a, b) = (prev + side, prev + side + 1);
                    let (c, d) = (ring_start + side + 1, ring_start + side);
                    self.triangle(a, b, c);
                    self.triangle(a, c, d);
                }
            }
            previous_ring = Some(ring_start);
        }
    }

    /// A closed torus about the origin: the circle of radius 1 spanned by the
    /// orthonormal `(u, v)`, swept by a tube of radius `tube_radius`.
    fn torus(&mut self, (u, v): (DVec3, DVec3), tube_radius: f64, color: [f32; 4], shading: f32) {
        let normal_axis = u.cross(v);
        let first = self.vertices.len() as u32;
        for segment in 0..=GIMBAL_SEGMENTS {
            let t = TAU * f64::from(segment) / f64::from(GIMBAL_SEGMENTS);
            let radial = u * t.cos() + v * t.sin();
            for side in 0..=GIMBAL_TUBE_SIDES {
                let s = TAU * f64::from(side) / f64::from(GIMBAL_TUBE_SIDES);
                let n = radial * s.cos() + normal_axis * s.sin();
                self.push_vertex(radial + n * tube_radius, n, color, shading);
            }
        }
        let row = GIMBAL_TUBE_SIDES + 1;
        for segment in 0..GIMBAL_SEGMENTS {
            for side in 0..GIMBAL_TUBE_SIDES {
                let i0 = first + segment * row + side;
                let (i1, i2, i3) = (i0 + 1, i0 + row + 1, i0 + row);
                self.triangle(i0, i1, i2);
                self.triangle(i0, i2, i3);
            }
        }
    }

    /// An arrow: a shaft from `from` to near `to`, and a cone head ending at `to`.
    fn arrow(
        &mut self,
        from: DVec3,
        to: DVec3,
        radius: f64,
        head: (f64, f64),
        color: [f32; 4],
        shading: f32,
    ) {
        let (head_length, head_radius) = head;
        let Some(direction) = (to - from).try_normalize() else {
            return;
        };
        let head_length = head_length.min((to - from).length() * 0.5);
        let head_base = to - direction * head_length;
        self.cylinder(from, head_base, radius, color, shading);
        self.cone(head_base, to, head_radius, color, shading);
    }

    /// Number of indices so far: the end of a draw range.
    pub(crate) fn index_count(&self) -> u32 {
        self.indices.len() as u32
    }
}

fn rgba(rgb: [f32; 3], alpha: f32) -> [f32; 4] {
    [rgb[0], rgb[1], rgb[2], alpha]
}

/// `a + (b - a) t` per channel.
fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
}

/// Display colors of the F's faces, by the direction they face in model space.
mod face_color {
    /// Facing +x: teal.
    pub const POS_X: [f32; 3] = [0.24, 0.68, 0.62];
    /// Facing −x: deep blue-gray.
    pub const NEG_X: [f32; 3] = [0.20, 0.36, 0.50];
    /// Facing +y: pale yellow.
    pub const POS_Y: [f32; 3] = [0.96, 0.86, 0.46];
    /// Facing −y: brown.
    pub const NEG_Y: [f32; 3] = [0.52, 0.34, 0.22];
    /// Facing +z (the front, where the F reads correctly): orange.
    pub const POS_Z: [f32; 3] = [0.96, 0.60, 0.18];
    /// Facing −z (the back, where the F reads mirrored): violet.
    pub const NEG_Z: [f32; 3] = [0.50, 0.40, 0.72];
}

/// The F's outline in the xy plane, counter-clockwise seen from +z.
const F_OUTLINE: [[f64; 2]; 10] = [
    [-0.40, -0.60],
    [-0.12, -0.60],
    [-0.12, -0.04],
    [0.28, -0.04],
    [0.28, 0.20],
    [-0.12, 0.20],
    [-0.12, 0.34],
    [0.45, 0.34],
    [0.45, 0.60],
    [-0.40, 0.60],
];
/// The F's outline as three non-overlapping rectangles `[x0, y0, x1, y1]`, for the caps.
const F_RECTANGLES: [[f64; 4]; 3] = [
    [-0.40, -0.60, -0.12, 0.60],
    [-0.12, 0.34, 0.45, 0.60],
    [-0.12, -0.04, 0.28, 0.20],
];
/// Half the F's thickness along z.
const F_HALF_DEPTH: f64 = 0.16;

/// The extruded letter F, about 1.2 units tall, centered near the origin.
fn letter_f(mesh: &mut Mesh) {
    let z = F_HALF_DEPTH;
    for [x0, y0, x1, y1] in F_RECTANGLES {
        for (zc, normal, color) in [
            (z, DVec3::Z, face_color::POS_Z),
            (-z, DVec3::NEG_Z, face_color::NEG_Z),
        ] {
            let corners = [
                DVec3::new(x0, y0, zc),
                DVec3::new(x1, y0, zc),
                DVec3::new(x1, y1, zc),
                DVec3::new(x0, y1, zc),
            ];
            mesh.quad(corners, normal, rgba(color, 1.0), SOLID_SHADING);
        }
    }
    for (i, [x0, y0]) in F_OUTLINE.iter().copied().enumerate() {
        let [x1, y1] = F_OUTLINE[(i + 1) % F_OUTLINE.len()];
        // The outward normal of a counter-clockwise edge is the edge turned clockwise.
        let normal = DVec3::new(y1 - y0, x0 - x1, 0.0).normalize_or_zero();
        let color = if normal.x > 0.5 {
            face_color::POS_X
        } else if normal.x < -0.5 {
            face_color::NEG_X
        } else if normal.y > 0.5 {
            face_color::POS_Y
        } else {
            face_color::NEG_Y
        };
        let corners = [
            DVec3::new(x0, y0, -z),
            DVec3::new(x1, y1, -z),
            DVec3::new(x1, y1, z),
            DVec3::new(x0, y0, z),
        ];
        mesh.quad(corners, normal, rgba(color, 1.0), SOLID_SHADING);
    }
}

/// The model in model space: the F (indices `0..body_index_count`), then its three
/// axis arrows with marker balls, arrow `highlight_column` thicker and brighter.
pub(crate) struct ModelMesh {
    pub mesh: Mesh,
    /// The F's indices come first; the ghost draws only these.
    pub body_index_count: u32,
}

pub(crate) fn model_mesh(highlight_column: Option<usize>) -> ModelMesh {
    let mut mesh = Mesh::default();
    letter_f(&mut mesh);
    let body_index_count = mesh.index_count();
    for (j, (marker, color)) in MODEL_MARKERS.iter().zip(ARROW_COLORS).enumerate() {
        let highlighted = highlight_column == Some(j);
        let (radius, color, ball) = if highlighted {
            (
                HIGHLIGHT_ARROW_RADIUS,
                mix(color, [1.0; 3], 0.3),
                MARKER_RADIUS * 1.35,
            )
        } else {
            (ARROW_RADIUS, color, MARKER_RADIUS)
        };
        mesh.cylinder(
            DVec3::ZERO,
            *marker,
            radius,
            rgba(color, 1.0),
            ARROW_SHADING,
        );
        mesh.sphere(*marker, ball, rgba(color, 1.0), ARROW_SHADING);
    }
    ModelMesh {
        mesh,
        body_index_count,
    }
}

/// The gray of the target's faces, before lighting.
const TARGET_BODY_GRAY: f32 = 0.9;
/// The opacity of the target's faces (its edges are opaque), before the draw's
/// alpha multiplier.
const TARGET_BODY_ALPHA: f32 = 0.4;
/// The radius of the target's edges.
const TARGET_EDGE_RADIUS: f64 = 0.014;

/// The target pose's model: the F's body in a light gray, faint (alpha
/// [`TARGET_BODY_ALPHA`]), with every edge of it (the outline front and back
/// and the edges between them) as a thin opaque white tube, so it reads as an
/// outline and not as a second model or its colored ghost. No arrows.
pub(crate) fn target_mesh() -> Mesh {
    let mut mesh = Mesh::default();
    letter_f(&mut mesh);
    for vertex in &mut mesh.vertices {
        vertex.color = rgba([TARGET_BODY_GRAY; 3], TARGET_BODY_ALPHA);
    }
    let edge = rgba([1.0; 3], 1.0);
    let z = F_HALF_DEPTH;
    for (i, [x0, y0]) in F_OUTLINE.iter().copied().enumerate() {
        let [x1, y1] = F_OUTLINE[(i + 1) % F_OUTLINE.len()];
        for zc in [-z, z] {
            mesh.cylinder(
                DVec3::new(x0, y0, zc),
                DVec3::new(x1, y1, zc),
                TARGET_EDGE_RADIUS,
                edge,
                FLAT,
            );
        }
        mesh.cylinder(
            DVec3::new(x0, y0, -z),
            DVec3::new(x0, y0, z),
            TARGET_EDGE_RADIUS,
            edge,
            FLAT,
        );
    }
    mesh
}

/// The rings a gimbal may draw, all in one mesh built once: for each axis and
/// for normal or locked, a ring of radius 1 about the origin perpendicular to
/// that axis, with its knob (a ball) on the ring at the next axis (y for x, z
/// for y, x for z), as the core's `GimbalRing` describes. A ring is drawn
/// scaled by its radius under its frame, so only transforms change per frame.
pub(crate) struct GimbalMesh {
    pub mesh: Mesh,
    /// The index range of each ring: `[axis index][locked as usize]`.
    pub rings: [[std::ops::Range<u32>; 2]; 3],
}

/// The [`GimbalMesh`]: the tube in the axis color ([`ARROW_COLORS`]), or in
/// [`GIMBAL_LOCK_COLOR`] for a locked ring; the knob always in the axis color,
/// so a locked ring still says which axis it turns about.
pub(crate) fn gimbal_mesh() -> GimbalMesh {
    let mut mesh = Mesh::default();
    let units = [DVec3::X, DVec3::Y, DVec3::Z];
    let rings = std::array::from_fn(|axis| {
        let (u, v) = (units[(axis + 1) % 3], units[(axis + 2) % 3]);
        let axis_color = rgba(ARROW_COLORS[axis], 1.0);
        [axis_color, rgba(GIMBAL_LOCK_COLOR, 1.0)].map(|tube_color| {
            let start = mesh.index_count();
            mesh.torus((u, v), GIMBAL_TUBE_RADIUS, tube_color, SOLID_SHADING);
            mesh.sphere(u, GIMBAL_KNOB_RADIUS, axis_color, SOLID_SHADING);
            start..mesh.index_count()
        })
    });
    GimbalMesh { mesh, rings }
}

/// The ground grid's line colour: faint on the light and dark backgrounds;
/// in the high-contrast theme bright enough for WCAG AAA (7:1) on black.
pub fn grid_line_color(dark_background: bool, high_contrast: bool) -> [f32; 3] {
    let background = backdrop_color(dark_background, high_contrast);
    if high_contrast {
        mix(background, [1.0; 3], 0.7)
    } else if dark_background {
        mix(background, [1.0; 3], 0.12)
    } else {
        mix(background, [0.0; 3], 0.12)
    }
}

/// What the world mesh depends on, to rebuild it only when one of these changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WorldKey {
    pub rotation_axis: Option<DVec3>,
    pub arc_angle_rad: Option<f64>,
    pub dark_background: bool,
    /// The high-contrast theme: a black backdrop and bright grid lines.
    pub high_contrast: bool,
}

/// The world-space geometry: the grid on the y = 0 plane, the world axes, and the
/// rotation axis (its right-hand-rule arc is [`arc_mesh`]; `key.arc_angle_rad`
/// is not used here).
pub(crate) fn world_mesh(key: &WorldKey) -> Mesh {
    let mut mesh = Mesh::default();
    let background = backdrop_color(key.dark_background, key.high_contrast);

    // The ground grid, every 0.5 units; the lines through the origin are the axes.
    let grid_color = grid_line_color(key.dark_background, key.high_contrast);
    let half_width = 0.006;
    for step in -4_i32..=4 {
        if step == 0 {
            continue;
        }
        let c = f64::from(step) * 0.5;
        let extent = 2.0;
        mesh.quad(
            [
                DVec3::new(c - half_width, 0.0, -extent),
                DVec3::new(c + half_width, 0.0, -extent),
                DVec3::new(c + half_width, 0.0, extent),
                DVec3::new(c - half_width, 0.0, extent),
            ],
            DVec3::Y,
            rgba(grid_color, 1.0),
            FLAT,
        );
        mesh.quad(
            [
                DVec3::new(-extent, 0.0, c - half_width),
                DVec3::new(extent, 0.0, c - half_width),
                DVec3::new(extent, 0.0, c + half_width),
                DVec3::new(-extent, 0.0, c + half_width),
            ],
            DVec3::Y,
            rgba(grid_color, 1.0),
            FLAT,
        );
    }

    // The world axes: muted versions of the model's arrow colors, with a small head at +.
    let muted = if key.dark_background { 0.35 } else { 0.4 };
    // The negative half is fainter, so the + direction reads at a glance.
    for (axis, color) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().zip(ARROW_COLORS) {
        let positive = rgba(mix(color, background, muted), 1.0);
        let negative = rgba(mix(color, background, muted + 0.3), 1.0);
        mesh.cylinder(
            -axis * WORLD_AXIS_HALF_LENGTH,
            DVec3::ZERO,
            WORLD_AXIS_RADIUS,
            negative,
            FLAT,
        );
        mesh.arrow(
            DVec3::ZERO,
            axis * WORLD_AXIS_HALF_LENGTH,
            WORLD_AXIS_RADIUS,
            (0.14, 0.04),
            positive,
            FLAT,
        );
    }

    // The rotation axis through the origin, with a head on the + side (the axis u).
    if let Some(axis) = key.rotation_axis.and_then(DVec3::try_normalize) {
        let color = rgba(ROTATION_AXIS_COLOR, 1.0);
        mesh.arrow(
            -axis * ROTATION_AXIS_HALF_LENGTH,
            axis * ROTATION_AXIS_HALF_LENGTH,
            ROTATION_AXIS_RADIUS,
            (0.2, 0.065),
            color,
            ARROW_SHADING,
        );
    }
    mesh
}

/// The right-hand-rule arc of `key` alone: empty without a rotation axis or an
/// angle. It is a mesh of its own because it changes in every frame of a
/// turning animation, while the rest of [`world_mesh`] stays as it is.
pub(crate) fn arc_mesh(key: &WorldKey) -> Mesh {
    arc_mesh_from(&arc_start_mesh(key), key)
}

/// The part of `key`'s arc that the angle does not move: the ball at its start
/// and the spoke to it. Empty without a rotation axis. [`arc_mesh_from`] adds
/// the rest, so a turning animation builds only that in each frame.
pub(crate) fn arc_start_mesh(key: &WorldKey) -> Mesh {
    let mut mesh = Mesh::default();
    if let Some(axis) = key.rotation_axis.and_then(DVec3::try_normalize) {
        let start = arc_point(axis, 0.0);
        let color = rgba(ROTATION_AXIS_COLOR, 1.0);
        mesh.sphere(start, ARC_TUBE_RADIUS, color, ARROW_SHADING);
        let spoke = arc_spoke_color(backdrop_color(key.dark_background, key.high_contrast));
        let center = axis * ARC_CENTER_DISTANCE;
        mesh.cylinder(center, start, ARC_TUBE_RADIUS * 0.45, spoke, FLAT);
    }
    mesh
}

/// `key`'s arc: `start` (its [`arc_start_mesh`], for the same rotation axis and
/// background) and the parts that follow the angle. Empty without a rotation
/// axis or with an angle that draws no arc.
pub(crate) fn arc_mesh_from(start: &Mesh, key: &WorldKey) -> Mesh {
    let (Some(axis), Some(angle_rad)) = (
        key.rotation_axis.and_then(DVec3::try_normalize),
        key.arc_angle_rad,
    ) else {
        return Mesh::default();
    };
    if !angle_rad.is_finite() || angle_rad.abs() < 1e-4 {
        return Mesh::default();
    }
    let mut mesh = start.clone();
    right_hand_arc(
        &mut mesh,
        axis,
        angle_rad,
        backdrop_color(key.dark_background, key.high_contrast),
    );
    mesh
}

/// The color of the faint spokes from the arc's center to its ends.
fn arc_spoke_color(background: [f32; 3]) -> [f32; 4] {
    rgba(mix(ROTATION_AXIS_COLOR, background, 0.5), 1.0)
}

/// The point of the right-hand-rule arc about the unit `axis` at angle `t`:
/// `c + r (cos t e1 + sin t e2)`, with `c` on the axis, `e1 ⟂ axis`, `e2 = axis × e1`.
///
/// That is where the rotation by `t` about `axis` (Rodrigues, tutorial §5) takes
/// the arc's start `c + r e1`, so a positive `t` turns counter-clockwise seen from
/// the axis' tip looking toward the origin.
pub(crate) fn arc_point(axis: DVec3, t: f64) -> DVec3 {
    let (e1, _) = axis.any_orthonormal_pair();
    let e2 = axis.cross(e1);
    axis * ARC_CENTER_DISTANCE + (e1 * t.cos() + e2 * t.sin()) * ARC_RADIUS
}

/// The arc of `angle_rad` about the unit `axis`, counter-clockwise seen from the
/// axis' tip looking toward the origin (right-hand rule), ending in an arrowhead
/// (see [`arc_point`]), without the parts of [`arc_start_mesh`]. The angle must
/// be finite and at least 1e-4 in size.
fn right_hand_arc(mesh: &mut Mesh, axis: DVec3, angle_rad: f64, background: [f32; 3]) {
    // More than a full turn would overlap itself; show at most one turn.
    let sweep = angle_rad.clamp(-TAU, TAU);
    let center = axis * ARC_CENTER_DISTANCE;
    let at = |t: f64| arc_point(axis, t);
    let color = rgba(ROTATION_AXIS_COLOR, 1.0);

    // The head takes the last part of the sweep; tiny angles get a smaller head.
    let arc_length = sweep.abs() * ARC_RADIUS;
    let head_length = ARC_HEAD_LENGTH.min(arc_length * 0.6);
    let head_radius = ARC_HEAD_RADIUS * head_length / ARC_HEAD_LENGTH;
    let body_sweep = sweep - sweep.signum() * head_length / ARC_RADIUS;
    let segments = ((body_sweep.abs() / TAU * 96.0).ceil() as u32).max(1);
    let points: Vec<DVec3> = (0..=segments)
        .map(|i| at(body_sweep * f64::from(i) / f64::from(segments)))
        .collect();
    mesh.tube(&points, ARC_TUBE_RADIUS, color, ARROW_SHADING);
    mesh.cone(
        at(body_sweep),
        at(sweep),
        head_radius.max(ARC_TUBE_RADIUS * 1.5),
        color,
        ARROW_SHADING,
    );

    // Faint spokes from the center to the start (in the start mesh) and the
    // end make the angle readable.
    let spoke_color = arc_spoke_color(background);
    mesh.cylinder(center, at(sweep), ARC_TUBE_RADIUS * 0.45, spoke_color, FLAT);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle of a closed solid faces away from its center.
    #[test]
    fn letter_f_is_wound_outward() {
        let mut mesh = Mesh::default();
        letter_f(&mut mesh);
        for tri in mesh.indices.chunks(3) {
            let p = |i: u32| Vec3::from(mesh.vertices[i as usize].position);
            let (a, b, c) = (p(tri[0]), p(tri[1]), p(tri[2]));
            let n = (b - a).cross(c - a);
            let stored = Vec3::from_slice(&mesh.vertices[tri[0] as usize].normal_and_shading[..3]);
            assert!(n.dot(stored) > 0.0, "triangle {tri:?} is wound inward");
        }
    }

    /// Each ring lies perpendicular to its axis at radius 1, its knob at the
    /// next axis, its tube in the axis or the lock color.
    #[test]
    fn gimbal_rings_are_perpendicular_to_their_axis_with_the_knob_at_the_next() {
        let gimbal = gimbal_mesh();
        let units = [DVec3::X, DVec3::Y, DVec3::Z];
        for (axis, ranges) in gimbal.rings.iter().enumerate() {
            for (locked, range) in ranges.iter().enumerate() {
                assert!(range.end > range.start + 1000, "axis {axis}: {range:?}");
                let used: Vec<Vertex> = gimbal.mesh.indices
                    [range.start as usize..range.end as usize]
                    .iter()
                    .map(|&i| gimbal.mesh.vertices[i as usize])
                    .collect();
                let knob = units[(axis + 1) % 3];
                let tube_color = if locked == 1 {
                    GIMBAL_LOCK_COLOR
                } else {
                    ARROW_COLORS[axis]
                };
                let (mut on_tube, mut on_knob) = (0, 0);
                for v in &used {
                    let p = Vec3::from(v.position).as_dvec3();
                    if (p.distance(knob) - GIMBAL_KNOB_RADIUS).abs() <= 1e-6 {
                        on_knob += 1;
                        assert_eq!(v.color[..3], ARROW_COLORS[axis]);
                    } else {
                        on_tube += 1;
                        assert!(p.dot(units[axis]).abs() <= GIMBAL_TUBE_RADIUS + 1e-6, "{p}");
                        let in_plane = (p - units[axis] * p.dot(units[axis])).length();
                        assert!((in_plane - 1.0).abs() <= GIMBAL_TUBE_RADIUS + 1e-6, "{p}");
                        assert_eq!(v.color[..3], tube_color);
                    }
                }
                assert!(
                    on_tube > 0 && on_knob > 0,
                    "axis {axis}: {on_tube} {on_knob}"
                );
            }
        }
    }

    /// The arc turns the way the rotation does: the right-hand rule.
    #[test]
    fn arc_follows_the_rotation_by_the_same_angle() {
        for axis in [
            DVec3::Z,
            DVec3::X,
            DVec3::new(1.0, 1.0, 1.0).normalize(),
            DVec3::new(-0.3, 0.2, -0.9).normalize(),
        ] {
            let center = axis * ARC_CENTER_DISTANCE;
            for t in [0.3, 1.0, -2.0, 3.0] {
                let rotation = mat4lab_core::rodrigues::rotation(axis, t).expect("unit axis");
                let rotated_start = rotation.transform_vector3(arc_point(axis, 0.0) - center);
                mat4lab_core::assert_approx_eq!(arc_point(axis, t) - center, rotated_start, 1e-12);
            }
        }
    }

    #[test]
    fn the_arc_is_drawn_only_with_an_axis_and_the_world_does_not_depend_on_the_angle() {
        let base = WorldKey {
            rotation_axis: None,
            arc_angle_rad: Some(1.0),
            dark_background: true,
            high_contrast: false,
        };
        let with_axis = WorldKey {
            rotation_axis: Some(DVec3::Z),
            ..base
        };
        assert!(world_mesh(&base).indices.len() < world_mesh(&with_axis).indices.len());
        let other_angle = WorldKey {
            arc_angle_rad: Some(2.0),
            ..with_axis
        };
        assert_eq!(
            world_mesh(&with_axis).indices,
            world_mesh(&other_angle).indices
        );
        assert!(arc_mesh(&base).indices.is_empty());
        assert!(
            arc_mesh(&WorldKey {
                arc_angle_rad: None,
                ..with_axis
            })
            .indices
            .is_empty()
        );
        assert!(!arc_mesh(&with_axis).indices.is_empty());
        assert_ne!(
            arc_mesh(&with_axis).vertices.len(),
            0,
            "the arc has vertices of its own"
        );
    }

    /// The renderer keeps the arc's start from its world key and builds the rest
    /// each frame: the start must be what every angle's arc begins with, the
    /// ball at the start included, and nothing without an arc to draw.
    #[test]
    fn every_arc_begins_with_its_start_mesh() {
        for axis in [
            DVec3::Z,
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(0.0, -2.0, 0.5),
        ] {
            for dark_background in [false, true] {
                let key = |angle: f64| WorldKey {
                    rotation_axis: Some(axis),
                    arc_angle_rad: Some(angle),
                    dark_background,
                    high_contrast: false,
                };
                let start = arc_start_mesh(&WorldKey {
                    arc_angle_rad: None,
                    ..key(0.0)
                });
                let ball = arc_point(axis.normalize(), 0.0);
                let on_ball = start
                    .vertices
                    .iter()
                    .filter(|v| {
                        let d = Vec3::from(v.position).as_dvec3().distance(ball);
                        mat4lab_core::approx::approx_eq(d, ARC_TUBE_RADIUS, 1e-6)
                    })
                    .count();
                assert!(on_ball >= 100, "{on_ball} vertices on the start ball");
                for angle in [1e-3, 0.3, -1.0, PI, -TAU, 9.0] {
                    let arc = arc_mesh(&key(angle));
                    assert!(arc.vertices.len() > start.vertices.len(), "angle {angle}");
                    assert_eq!(arc.vertices[..start.vertices.len()], start.vertices[..]);
                    assert_eq!(arc.indices[..start.indices.len()], start.indices[..]);
                    assert_eq!(arc_mesh_from(&start, &key(angle)), arc);
                }
                for angle in [0.0, 5e-5, f64::NAN, f64::INFINITY] {
                    assert!(arc_mesh(&key(angle)).vertices.is_empty(), "angle {angle}");
                }
            }
        }
    }
}
