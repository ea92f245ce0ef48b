//! Fewer draw calls per frame: an egui [`Plugin`] that lets a shape lying wholly
//! inside its own clip rect take the clip rect of the shape painted before it.
//!
//! egui's tessellator starts a new mesh whenever the clip rect changes, and
//! egui-wgpu spends five GPU calls on each mesh (scissor, bind group, index and
//! vertex buffer, draw). Every single-line text field paints its text under a
//! clip rect of its own, so a panel of fields and matrix grids broke into a new
//! mesh at every field. A shape that lies inside its own clip rect is not cut
//! by it, so drawing it under any other clip rect that also holds it gives the
//! same pixels: such a shape keeps the clip rect of the run it follows, and the
//! run stays one mesh. Paint order is unchanged.
//!
//! Measured in the browser by `cargo xtask bench` (main thread per frame); the
//! mesh count is pinned by a UI test.

use egui::emath::TSTransform;
use egui::epaint::ClippedShape;
use egui::{Context, FullOutput, Plugin, Rect, Shape};

/// The plugin, added to the app's context by [`crate::Mat4LabApp::new`].
pub(crate) struct MergeClips;

impl Plugin for MergeClips {
    fn debug_name(&self) -> &'static str {
        "mat4lab::MergeClips"
    }

    fn output_hook(&mut self, _ctx: &Context, output: &mut FullOutput) {
        merge_clips(&mut output.shapes, output.pixels_per_point);
    }
}

/// A run of consecutive shapes that will share one clip rect (one mesh).
struct Run {
    /// Index of its first shape.
    start: usize,
    /// The clip rect its shapes get.
    clip: Rect,
    /// Where its shapes paint (with the margin).
    bounds: Rect,
    /// Whether no shape of it is cut by its own clip rect: then any clip rect
    /// holding `bounds` draws it alike, and `clip` may still change.
    free: bool,
}

/// Joins consecutive shapes into runs that share one clip rect, as far as that
/// draws the same pixels, and gives each shape its run's clip rect. A shape
/// whose pixels lie inside its own clip rect (with a margin for anti-aliasing
/// and the rounding of clip rects to whole pixels) is not cut by it, so it may
/// take any clip rect that holds it; a run of such shapes may take any clip
/// rect that holds them all. A shape that is cut keeps its clip rect, and so
/// does the run it joins. Returns how many shapes changed clip rect.
pub(crate) fn merge_clips(shapes: &mut [ClippedShape], pixels_per_point: f32) -> usize {
    // Feathering reaches half a pixel out, and egui-wgpu rounds a clip rect to
    // whole pixels (half a pixel in): one pixel, at least one point.
    let margin = if pixels_per_point > 0.0 {
        (1.0 / pixels_per_point).max(1.0)
    } else {
        1.0
    };
    let mut changed = 0;
    let mut run: Option<Run> = None;
    for i in 0..shapes.len() {
        let clipped = &shapes[i];
        // Paint callbacks are drawn on their own, and shapes of a transformed
        // layer have their clip rect in another space: both end a run.
        if matches!(clipped.shape, Shape::Callback(_))
            || clipped.transform_after_tessellation != TSTransform::IDENTITY
        {
            if let Some(r) = run.take() {
                changed += close(shapes, &r, i);
            }
            continue;
        }
        let own = clipped.clip_rect;
        let bounds = paint_bounds(&clipped.shape).expand(margin);
        let free = !bounds.is_positive() || own.contains_rect(bounds);
        let bounds = if bounds.is_positive() {
            bounds
        } else {
            Rect::NOTHING
        };
        if let Some(r) = run.as_mut() {
            let joined = if own == r.clip {
                r.free &= free;
                true
            } else if free && r.clip.contains_rect(bounds) {
                true
            } else if r.free && own.contains_rect(r.bounds) {
                // The run moves to this shape's clip rect, which holds it.
                r.clip = own;
                r.free = free;
                true
            } else if r.free && free {
                // Neither is cut: one clip rect around both.
                r.clip = r.bounds | bounds;
                true
            } else {
                false
            };
            if joined {
                r.bounds |= bounds;
                continue;
            }
        }
        if let Some(r) = run.take() {
            changed += close(shapes, &r, i);
        }
        run = Some(Run {
            start: i,
            clip: own,
            bounds,
            free,
        });
    }
    if let Some(r) = run {
        changed += close(shapes, &r, shapes.len());
    }
    changed
}

/// Gives the shapes of `run` (up to `end`) its clip rect; returns how many changed.
fn close(shapes: &mut [ClippedShape], run: &Run, end: usize) -> usize {
    let mut changed = 0;
    for s in &mut shapes[run.start..end] {
        if s.clip_rect != run.clip {
            s.clip_rect = run.clip;
            changed += 1;
        }
    }
    changed
}

/// Where `shape` can put pixels: its visual bounding rect, with the whole row
/// rect of a text (an underline lies below the glyphs' mesh bounds).
fn paint_bounds(shape: &Shape) -> Rect {
    match shape {
        Shape::Vec(shapes) => shapes
            .iter()
            .fold(Rect::NOTHING, |r, s| r | paint_bounds(s)),
        Shape::Text(text) => {
            let rect = text.galley.rect | text.galley.mesh_bounds;
            let rect = rect.expand(text.underline.width);
            rect.rotate_bb(egui::emath::Rot2::from_angle(text.angle))
                .translate(text.pos.to_vec2())
        }
        other => other.visual_bounding_rect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::{Color32, CornerRadius, Pos2, Stroke, StrokeKind, pos2, vec2};

    fn rect_shape(min: Pos2, size: egui::Vec2) -> Shape {
        Shape::rect_filled(
            Rect::from_min_size(min, size),
            CornerRadius::ZERO,
            Color32::RED,
        )
    }

    fn clipped(clip: Rect, shape: Shape) -> ClippedShape {
        ClippedShape {
            clip_rect: clip,
            shape,
            transform_after_tessellation: TSTransform::IDENTITY,
        }
    }

    fn panel() -> Rect {
        Rect::from_min_size(pos2(0.0, 0.0), vec2(400.0, 300.0))
    }

    fn field() -> Rect {
        Rect::from_min_size(pos2(10.0, 10.0), vec2(60.0, 20.0))
    }

    #[test]
    fn a_shape_inside_its_clip_joins_the_run_before_it() {
        let mut shapes = vec![
            clipped(panel(), rect_shape(pos2(0.0, 0.0), vec2(100.0, 100.0))),
            clipped(field(), rect_shape(pos2(12.0, 12.0), vec2(30.0, 10.0))),
            clipped(panel(), rect_shape(pos2(200.0, 0.0), vec2(10.0, 10.0))),
        ];
        assert_eq!(merge_clips(&mut shapes, 1.0), 1);
        assert!(shapes.iter().all(|s| s.clip_rect == panel()));
    }

    #[test]
    fn a_shape_cut_by_its_clip_keeps_it() {
        // Text scrolled in a field: wider than the field's clip rect.
        let wide = rect_shape(pos2(12.0, 12.0), vec2(300.0, 10.0));
        // Touching the clip edge: within the anti-aliasing margin.
        let edge = rect_shape(pos2(10.5, 12.0), vec2(20.0, 10.0));
        let mut shapes = vec![
            clipped(panel(), rect_shape(pos2(0.0, 0.0), vec2(100.0, 100.0))),
            clipped(field(), wide),
            clipped(panel(), rect_shape(pos2(0.0, 0.0), vec2(1.0, 1.0))),
            clipped(field(), edge),
        ];
        assert_eq!(merge_clips(&mut shapes, 1.0), 0);
        assert_eq!(shapes[1].clip_rect, field());
        assert_eq!(shapes[3].clip_rect, field());
    }

    #[test]
    fn a_shape_outside_the_run_clip_starts_a_new_run() {
        let small = Rect::from_min_size(pos2(0.0, 0.0), vec2(50.0, 50.0));
        let mut shapes = vec![
            clipped(small, rect_shape(pos2(0.0, 0.0), vec2(10.0, 10.0))),
            // Inside its own clip (the panel) but not inside the run's.
            clipped(panel(), rect_shape(pos2(100.0, 100.0), vec2(10.0, 10.0))),
            // Inside both the field's clip and the new run's (the panel).
            clipped(field(), rect_shape(pos2(12.0, 12.0), vec2(10.0, 10.0))),
        ];
        assert_eq!(merge_clips(&mut shapes, 1.0), 1);
        assert_eq!(shapes[1].clip_rect, panel());
        assert_eq!(shapes[2].clip_rect, panel());
    }

    #[test]
    fn paint_callbacks_and_transformed_layers_end_a_run() {
        let callback = Shape::Callback(egui::epaint::PaintCallback {
            rect: Rect::from_min_size(pos2(0.0, 0.0), vec2(10.0, 10.0)),
            callback: std::sync::Arc::new(()),
        });
        let mut moved = clipped(field(), rect_shape(pos2(12.0, 12.0), vec2(5.0, 5.0)));
        moved.transform_after_tessellation = TSTransform::from_translation(vec2(3.0, 0.0));
        let mut shapes = vec![
            clipped(panel(), rect_shape(pos2(0.0, 0.0), vec2(100.0, 100.0))),
            clipped(panel(), callback),
            clipped(field(), rect_shape(pos2(12.0, 12.0), vec2(5.0, 5.0))),
            clipped(panel(), rect_shape(pos2(0.0, 0.0), vec2(1.0, 1.0))),
            moved,
            clipped(field(), rect_shape(pos2(12.0, 12.0), vec2(5.0, 5.0))),
        ];
        // Only the field's shape after the callback moves to the panel's clip
        // rect (the next shape's, which holds it).
        assert_eq!(merge_clips(&mut shapes, 1.0), 1);
        assert_eq!(shapes[2].clip_rect, panel());
        assert_eq!(shapes[4].clip_rect, field());
        assert_eq!(shapes[5].clip_rect, field());
    }

    #[test]
    fn shapes_of_side_by_side_panels_share_one_clip_rect() {
        let top = Rect::from_min_size(pos2(0.0, 0.0), vec2(400.0, 30.0));
        let side = Rect::from_min_size(pos2(0.0, 30.0), vec2(200.0, 270.0));
        let in_top = rect_shape(pos2(5.0, 5.0), vec2(50.0, 20.0));
        let in_side = rect_shape(pos2(5.0, 40.0), vec2(50.0, 20.0));
        let mut shapes = vec![clipped(top, in_top.clone()), clipped(side, in_side.clone())];
        assert_eq!(merge_clips(&mut shapes, 1.0), 2);
        assert_eq!(shapes[0].clip_rect, shapes[1].clip_rect);
        let clip = shapes[0].clip_rect;
        for s in [in_top, in_side] {
            assert!(clip.contains_rect(s.visual_bounding_rect().expand(1.0)));
        }
        // A shape cut by its clip rect fixes its run's clip rect.
        let cut = rect_shape(pos2(150.0, 40.0), vec2(100.0, 20.0));
        let mut shapes = vec![
            clipped(side, cut),
            clipped(top, rect_shape(pos2(5.0, 5.0), vec2(50.0, 20.0))),
        ];
        assert_eq!(merge_clips(&mut shapes, 1.0), 0);
        assert_eq!(shapes[0].clip_rect, side);
        assert_eq!(shapes[1].clip_rect, top);
    }

    #[test]
    fn strokes_count_in_the_bounds() {
        // A 20 x 10 rect well inside the field, but an outside stroke of 8
        // reaches past the field's clip.
        let stroked = Shape::rect_stroke(
            Rect::from_min_size(pos2(14.0, 14.0), vec2(20.0, 10.0)),
            CornerRadius::ZERO,
            Stroke::new(8.0, Color32::BLUE),
            StrokeKind::Outside,
        );
        let mut shapes = vec![
            clipped(panel(), rect_shape(pos2(0.0, 0.0), vec2(100.0, 100.0))),
            clipped(field(), stroked),
        ];
        assert_eq!(merge_clips(&mut shapes, 1.0), 0);
    }
}
