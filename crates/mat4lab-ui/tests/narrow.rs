//! The narrow layout (a phone, a narrow column of a course page): below
//! [`NARROW_WIDTH`] the 3D view goes above the panel at the full width, the
//! panel scrolls under it, and the lesson text starts folded.

mod common;

use common::{harness, lesson};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use mat4lab_core::options::Lesson;
use mat4lab_ui::{Mat4LabApp, NARROW_WIDTH};
use serde_json::json;

/// A phone in portrait, in logical pixels.
const PHONE: [f32; 2] = [360.0, 740.0];

/// The 3D view's rect and the lesson text header's, with whether the text is open.
fn layout(h: &Harness<'_, Mat4LabApp>) -> (egui::Rect, egui::Rect, Option<bool>) {
    let view = h.get_by_label_contains("3D view").rect();
    let header = h.get_by_label("What to look at");
    let open = header.accesskit_node().data().is_expanded();
    (view, header.rect(), open)
}

/// Asserts the narrow layout at `size`: the view above the panel at (almost:
/// the panel's frame margin) the full width, large, the lesson text folded.
fn assert_narrow(id: &str, size: [f32; 2]) -> Harness<'static, Mat4LabApp> {
    let mut h = harness(lesson(id, json!({})), size);
    h.run();
    let (view, header, open) = layout(&h);
    let [w, ht] = size;
    assert!(
        view.max.y <= header.min.y,
        "{id} at {size:?}: the view {view:?} is not above the panel (its first header at {header:?})"
    );
    assert!(
        view.width() >= w - 20.0,
        "{id} at {size:?}: the view is {} wide, not the widget's {w}",
        view.width()
    );
    assert!(
        view.height() >= 0.4 * ht && view.height() <= 0.5 * ht,
        "{id} at {size:?}: the view is {} high, not about 45 % of {ht}",
        view.height()
    );
    assert!(view.min.y < 80.0, "{id}: the view starts at {}", view.min.y);
    assert_eq!(open, Some(false), "{id}: the lesson text is not folded");
    let text = Lesson::ALL
        .into_iter()
        .find(|l| l.id() == id)
        .map(|l| l.spec().info().text)
        .unwrap_or_default();
    let start: String = text.chars().take(24).collect();
    assert!(
        h.query_by_label_contains(&start).is_none(),
        "{id}: the lesson text {start:?} is shown"
    );
    h
}

#[test]
fn inverse_at_360x740_puts_the_view_above_the_folded_text() {
    let mut h = assert_narrow("inverse", PHONE);
    h.snapshot("narrow_inverse_360x740");
}

#[test]
fn axis_angle_at_360x740_puts_the_view_above_the_folded_text() {
    let mut h = assert_narrow("axis-angle", PHONE);
    h.snapshot("narrow_axis_angle_360x740");
}

/// Every lesson, on phones and just under the threshold, with no error.
#[test]
fn every_lesson_is_narrow_below_the_threshold() {
    for l in Lesson::ALL {
        for size in [PHONE, [390.0, 844.0], [NARROW_WIDTH - 1.0, 740.0]] {
            let h = assert_narrow(l.id(), size);
            assert!(h.query_by_label_contains("⚠").is_none(), "{}", l.id());
        }
    }
}

/// At the threshold the layout is side by side, as before, with the text open
/// when the widget is tall.
#[test]
fn at_the_threshold_the_view_is_beside_the_open_text() {
    let mut h = harness(lesson("inverse", json!({})), [NARROW_WIDTH, 740.0]);
    h.run();
    let (view, header, open) = layout(&h);
    assert!(
        view.min.x >= header.max.x,
        "{view:?} is not right of {header:?}"
    );
    assert_eq!(open, Some(true));
}

/// The handle under the view gives the panel more room: dragged up, the view
/// gets shorter and the panel starts higher.
#[test]
fn dragging_the_handle_up_gives_the_panel_room() {
    let mut h = harness(lesson("inverse", json!({})), PHONE);
    h.run();
    let (before, header_before, _) = layout(&h);
    let x = before.center().x;
    let edge = before.max.y + 4.0;
    h.hover_at(egui::pos2(x, edge));
    h.run();
    h.drag_at(egui::pos2(x, edge));
    h.run();
    h.hover_at(egui::pos2(x, edge - 120.0));
    h.run();
    h.drop_at(egui::pos2(x, edge - 120.0));
    h.run();
    let (after, header_after, _) = layout(&h);
    assert!(
        after.height() < before.height() - 60.0,
        "the view stayed {before:?} → {after:?}"
    );
    assert!(header_after.min.y < header_before.min.y - 60.0);
}
