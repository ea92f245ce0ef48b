//! Matrices drawn as grids of entries, row by row as in the tutorial.

use egui::{Color32, RichText, Sense, Ui};
use mat4lab_core::export::{
    ExportFormat, any_shape, export, export_rounded, export_rows, export_rows_rounded,
};

use crate::fields::ParsedField;

/// The decimals an entry is shown with (and a rounded copy keeps).
pub const SHOWN_DECIMALS: usize = 3;

/// Formats one entry for display: 3 decimals, no negative zero.
///
/// ```
/// assert_eq!(mat4lab_ui::format_entry(-0.0000001), "0.000");
/// assert_eq!(mat4lab_ui::format_entry(0.8660254), "0.866");
/// assert_eq!(mat4lab_ui::format_entry(-1.0), "-1.000");
/// ```
pub fn format_entry(v: f64) -> String {
    let s = format!("{v:.SHOWN_DECIMALS$}");
    if s == "-0.000" { "0.000".to_owned() } else { s }
}

/// The accessible name of entry `(i, j)` of the matrix called `name`, for screen
/// readers and UI tests: `"M row 0 column 2"`.
pub fn entry_label(name: &str, i: usize, j: usize) -> String {
    format!("{name} row {i} column {j}")
}

/// Which entries of a grid are marked: a whole row, a whole column, or both
/// (their crossing is where the hovered product's factors meet).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Marks {
    /// The marked row, if any.
    pub row: Option<usize>,
    /// The marked column, if any.
    pub col: Option<usize>,
}

impl Marks {
    /// Marks row `i`.
    pub fn row(i: usize) -> Self {
        Self {
            row: Some(i),
            col: None,
        }
    }

    /// Marks column `j`.
    pub fn col(j: usize) -> Self {
        Self {
            row: None,
            col: Some(j),
        }
    }

    /// Marks the single entry `(i, j)`.
    pub fn cell(i: usize, j: usize) -> Self {
        Self {
            row: Some(i),
            col: Some(j),
        }
    }

    fn marks(&self, i: usize, j: usize) -> bool {
        match (self.row, self.col) {
            (Some(r), Some(c)) => r == i && c == j,
            (Some(r), None) => r == i,
            (None, Some(c)) => c == j,
            (None, None) => false,
        }
    }
}

/// The fill behind a marked entry.
pub fn mark_color(ui: &Ui) -> Color32 {
    if ui.visuals().dark_mode {
        Color32::from_rgba_unmultiplied(255, 200, 60, 70)
    } else {
        Color32::from_rgba_unmultiplied(255, 190, 40, 110)
    }
}

/// Shows a read-only matrix given by rows, with a caption, as a grid.
///
/// Each entry's accessible label is `"<name> row i column j: <value>"`.
pub fn matrix_grid<const R: usize, const C: usize>(
    ui: &mut Ui,
    name: &str,
    caption: &str,
    rows: &[[f64; C]; R],
    highlight: Option<Color32>,
) {
    matrix_grid_marked(ui, name, caption, rows, highlight, Marks::default());
}

/// Like [`matrix_grid`], with `marks` filled in, and every entry sensing the
/// pointer: returns the entry `(i, j)` the pointer is over, if any.
pub fn matrix_grid_marked<const R: usize, const C: usize>(
    ui: &mut Ui,
    name: &str,
    caption: &str,
    rows: &[[f64; C]; R],
    highlight: Option<Color32>,
    marks: Marks,
) -> Option<(usize, usize)> {
    let mut hovered = None;
    let fill = mark_color(ui);
    ui.vertical(|ui| {
        caption_ui(ui, name, caption, rows);
        let stroke = match highlight {
            Some(c) => egui::Stroke::new(2.0, c),
            None => bracket_stroke(ui),
        };
        bracketed(ui, stroke, |ui| {
            hovered = numbers_block(ui, name, &numbers_text(ui, rows), marks, fill);
        });
    });
    hovered
}

/// The brackets' stroke: as thin as egui's frames, in the color of the
/// labels, so the brackets read as part of the matrix.
fn bracket_stroke(ui: &Ui) -> egui::Stroke {
    egui::Stroke::new(1.0, ui.visuals().widgets.noninteractive.fg_stroke.color)
}

/// How far a bracket's top and bottom arms reach in (points).
const BRACKET_ARM: f32 = 4.0;

/// Shows `add_contents` between square brackets, the way the tutorial writes a
/// matrix (`bmatrix`), in `stroke`.
///
/// This replaced egui's group frame, a rounded rectangle: each such frame was
/// 80 vertices (5 points a corner, 4 vertices a point for a thin anti-aliased
/// stroke), 3,040 bytes tessellated and uploaded every frame, and the two
/// brackets are 32 vertices. The margin is the frame's plus its 1-point stroke,
/// so a grid takes the room it took in a frame, highlighted or not.
fn bracketed(ui: &mut Ui, stroke: egui::Stroke, add_contents: impl FnOnce(&mut Ui)) {
    let rect = egui::Frame::new()
        .inner_margin(egui::Margin::symmetric(7, 5))
        .show(ui, add_contents)
        .response
        .rect;
    if !ui.is_rect_visible(rect) {
        return;
    }
    let painter = ui.painter();
    let top = painter.round_to_pixel_center(rect.top());
    let bottom = painter.round_to_pixel_center(rect.bottom());
    for (x, inward) in [(rect.left(), BRACKET_ARM), (rect.right(), -BRACKET_ARM)] {
        let x = painter.round_to_pixel_center(x);
        painter.add(egui::Shape::line(
            vec![
                egui::pos2(x + inward, top),
                egui::pos2(x, top),
                egui::pos2(x, bottom),
                egui::pos2(x + inward, bottom),
            ],
            stroke,
        ));
    }
}

/// Space between the columns and between the rows of a read-only grid (points).
const NUMBER_SPACING: egui::Vec2 = egui::vec2(10.0, 2.0);

/// The entries of a read-only grid, laid out as [`fixed_rows`] would lay out
/// one cell per entry (each column as wide as its widest number, at least 44
/// points; each number right-aligned and centred in a button-high row), but as
/// one widget painting one galley.
///
/// A widget per entry, each in a row of its own, was a third of an animating
/// frame's UI time in the browser (a child `Ui` and a copy of the style per
/// row, a widget per entry): one allocation does the layout, the pointer's
/// entry is found from its position, and the entries get widgets of their own
/// only when an accessibility tree is being built (each is a node there, with
/// its accessible label `"<name> row i column j: <value>"`). Returns the entry
/// `(i, j)` the pointer is over, if any.
fn numbers_block(
    ui: &mut Ui,
    name: &str,
    numbers: &[Vec<JoinedText>],
    marks: Marks,
    fill: Color32,
) -> Option<(usize, usize)> {
    let columns = numbers.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<f32> = (0..columns)
        .map(|j| {
            numbers.iter().fold(44.0_f32, |w, row| {
                row.get(j).map_or(w, |number| w.max(number.size.x))
            })
        })
        .collect();
    let row_height = numbers
        .iter()
        .flatten()
        .fold(ui.spacing().interact_size.y, |h, number| {
            h.max(number.size.y)
        });
    let count = |n: usize| n as f32;
    let size = egui::vec2(
        widths.iter().sum::<f32>() + NUMBER_SPACING.x * count(columns.saturating_sub(1)),
        row_height * count(numbers.len())
            + NUMBER_SPACING.y * count(numbers.len().saturating_sub(1)),
    );
    let (rect, response) = ui.allocate_exact_size(size, Sense::hover());
    // Where each entry's text is, row by row.
    let mut lefts = Vec::with_capacity(columns);
    let mut x = rect.left();
    for w in &widths {
        lefts.push(x);
        x += w + NUMBER_SPACING.x;
    }
    let text_rect = |i: usize, j: usize, number: &JoinedText| {
        let top = rect.top() + count(i) * (row_height + NUMBER_SPACING.y);
        let right =
            lefts.get(j).copied().unwrap_or(rect.left()) + widths.get(j).copied().unwrap_or(0.0);
        egui::Rect::from_min_size(
            egui::pos2(
                right - number.size.x,
                top + (row_height - number.size.y) / 2.0,
            ),
            number.size,
        )
    };
    // An entry's cell: its column's width, its text's height.
    let cell_rect = |i: usize, j: usize, number: &JoinedText| {
        let text = text_rect(i, j, number);
        egui::Rect::from_x_y_ranges(
            lefts.get(j).copied().unwrap_or(rect.left())..=text.right(),
            text.y_range(),
        )
    };
    let hovered = response.hover_pos().and_then(|pos| {
        numbers.iter().enumerate().find_map(|(i, row)| {
            row.iter()
                .enumerate()
                .find_map(|(j, number)| cell_rect(i, j, number).contains(pos).then_some((i, j)))
        })
    });
    if ui.is_rect_visible(rect) {
        let painter = ui.painter();
        for (i, row) in numbers.iter().enumerate() {
            for (j, number) in row.iter().enumerate() {
                if marks.marks(i, j) {
                    painter.rect_filled(
                        text_rect(i, j, number).expand2(egui::vec2(4.0, 1.0)),
                        2.0,
                        fill,
                    );
                }
            }
        }
        let placed = numbers.iter().enumerate().flat_map(|(i, row)| {
            row.iter()
                .enumerate()
                .map(move |(j, number)| (number, text_rect(i, j, number).left_top()))
        });
        if let Some(galley) = placed_galley(placed, rect.left_top(), ui.pixels_per_point()) {
            painter.galley(rect.left_top(), galley, ui.visuals().text_color());
        }
    }
    // Only a listening accessibility tree gets a node per entry: when the first
    // entry's widget got none, no tree is being built this pass.
    'entries: for (i, row) in numbers.iter().enumerate() {
        for (j, number) in row.iter().enumerate() {
            let cell = ui.interact(
                cell_rect(i, j, number),
                response.id.with((i, j)),
                Sense::hover(),
            );
            cell.widget_info(|| {
                egui::WidgetInfo::labeled(
                    egui::Role::Label,
                    true,
                    format!("{}: {}", entry_label(name, i, j), number.text),
                )
            });
            if !ui.ctx().has_accesskit_node(cell.id) {
                break 'entries;
            }
        }
    }
    hovered
}

/// Lays out `rows`, each left to right, with `spacing` between cells and
/// between rows, calling `row_ui` with each row's index and items. Rows are as
/// tall as a button at least, and cells are centred in them, as in an
/// [`egui::Grid`]; the callers know their cells' widths beforehand, so no
/// `Grid` is needed: a new `Grid` sizes itself in an invisible pass and asks
/// egui to run the frame's whole UI again, which doubled the first frame of
/// every lesson.
fn fixed_rows<T>(
    ui: &mut Ui,
    spacing: egui::Vec2,
    rows: impl IntoIterator<Item = T>,
    mut row_ui: impl FnMut(&mut Ui, usize, T),
) {
    ui.vertical(|ui| {
        ui.spacing_mut().item_spacing.y = spacing.y;
        for (i, row) in rows.into_iter().enumerate() {
            ui.horizontal(|ui| {
                ui.spacing_mut().item_spacing.x = spacing.x;
                row_ui(ui, i, row);
            });
        }
    });
}

/// Text ready to paint as one galley (see [`joined_galley`]): the text, the
/// galleys of its pieces, left to right, and its size.
struct JoinedText {
    text: String,
    pieces: Vec<std::sync::Arc<egui::Galley>>,
    size: egui::Vec2,
}

impl JoinedText {
    fn new(text: String, pieces: Vec<std::sync::Arc<egui::Galley>>) -> Self {
        let size = pieces.iter().fold(egui::Vec2::ZERO, |size, g| {
            egui::vec2(size.x + g.size().x, size.y.max(g.size().y))
        });
        Self { text, pieces, size }
    }
}

/// Lays out the entries of `rows` in the monospace font, one character at a time
/// (each number is then painted as one galley joined from them, see
/// [`joined_galley`]).
///
/// A galley laid out from the whole number would be shaped again whenever the
/// number changes, which is every frame while a lesson animates: with a dozen
/// grids that was the largest part of a frame's UI time in the browser. The
/// font is monospace, so placing the characters side by side is what shaping
/// would do. The characters' galleys come from the pass's [`CharGalleys`].
fn numbers_text<const R: usize, const C: usize>(
    ui: &Ui,
    rows: &[[f64; C]; R],
) -> Vec<Vec<JoinedText>> {
    let format = egui::TextFormat::simple(
        egui::TextStyle::Monospace.resolve(ui.style()),
        ui.visuals().text_color(),
    );
    with_char_galleys(ui.ctx(), |chars, fonts| {
        rows.iter()
            .map(|row| {
                row.iter()
                    .map(|v| {
                        let text = format_entry(*v);
                        let glyphs = text.chars().map(|c| chars.get(fonts, c, &format)).collect();
                        JoinedText::new(text, glyphs)
                    })
                    .collect()
            })
            .collect()
    })
}

/// Galleys of single characters (digits, signs, points), shared by every grid
/// and live label of a pass, and kept from pass to pass.
///
/// Each is asked of egui's galley cache once a pass, not once per grid or label:
/// a cache lookup hashes the whole text format, and the entries and live numbers
/// of an animating axis-angle frame would ask it for each grid's distinct
/// characters and each live digit: many lookups for a dozen characters.
///
/// The table also keeps egui's cache from forgetting a character. egui drops a
/// galley that a pass did not ask for, and while a lesson animates a digit often
/// leaves every number for a frame or two and comes back: it would then be
/// shaped again. So at the start of each pass the table asks egui's cache again
/// for every character it used in the last [`CharGalleys::KEEP_PASSES`] passes. The galleys stay egui's: when egui lays
/// its fonts out anew (a new atlas, another scale), that lookup lays them out
/// anew too, and a table carried over is never used in a pass before it has been
/// asked again.
#[derive(Clone, Default)]
struct CharGalleys {
    /// The pass, and its pixels per point, the galleys were last asked for.
    pass: (u64, f32),
    entries: Vec<CharGalley>,
}

/// One character of a [`CharGalleys`] table.
#[derive(Clone)]
struct CharGalley {
    c: char,
    format: egui::TextFormat,
    galley: std::sync::Arc<egui::Galley>,
    /// The last pass that drew it.
    used: u64,
}

impl CharGalleys {
    /// How many passes a character not drawn is kept (1 s of animation at 60
    /// frames a second, about 6 s at SwiftShader's 10): long enough to span a
    /// digit's absence, short enough that a theme's old text color does not stay.
    const KEEP_PASSES: u64 = 60;

    /// Makes the table this pass's: drops the characters not drawn for
    /// [`Self::KEEP_PASSES`] passes and asks egui's cache again for the others.
    fn begin_pass(&mut self, fonts: &mut egui::epaint::text::FontsView<'_>, pass: (u64, f32)) {
        if self.pass == pass {
            return;
        }
        self.pass = pass;
        self.entries
            .retain(|e| pass.0.saturating_sub(e.used) <= Self::KEEP_PASSES);
        for e in &mut self.entries {
            e.galley = char_galley(fonts, e.c, &e.format);
        }
    }

    /// The galley of `c` in `format`.
    fn get(
        &mut self,
        fonts: &mut egui::epaint::text::FontsView<'_>,
        c: char,
        format: &egui::TextFormat,
    ) -> std::sync::Arc<egui::Galley> {
        let pass = self.pass.0;
        if let Some(e) = self
            .entries
            .iter_mut()
            .find(|e| e.c == c && e.format == *format)
        {
            e.used = pass;
            return e.galley.clone();
        }
        let galley = char_galley(fonts, c, format);
        self.entries.push(CharGalley {
            c,
            format: format.clone(),
            galley: galley.clone(),
            used: pass,
        });
        galley
    }
}

/// The galley of `c` in `format`, from egui's galley cache.
fn char_galley(
    fonts: &mut egui::epaint::text::FontsView<'_>,
    c: char,
    format: &egui::TextFormat,
) -> std::sync::Arc<egui::Galley> {
    fonts.layout_job(egui::text::LayoutJob::single_section(
        c.to_string(),
        format.clone(),
    ))
}

/// Calls `f` with this pass's [`CharGalleys`] and egui's fonts.
fn with_char_galleys<R>(
    ctx: &egui::Context,
    f: impl FnOnce(&mut CharGalleys, &mut egui::epaint::text::FontsView<'_>) -> R,
) -> R {
    let id = egui::Id::unique("mat4lab_char_galleys");
    let pass = (ctx.cumulative_pass_nr(), ctx.pixels_per_point());
    let mut table = ctx
        .data_mut(|d| d.remove_temp::<CharGalleys>(id))
        .unwrap_or_default();
    let out = ctx.fonts_mut(|fonts| {
        table.begin_pass(fonts, pass);
        f(&mut table, fonts)
    });
    ctx.data_mut(|d| d.insert_temp(id, table));
    out
}

/// The pieces of `text` as one galley to paint at x = `left`: one shape
/// instead of one per piece, each of which egui tessellates, counts and clips
/// on its own.
fn joined_galley(text: &JoinedText, left: f32, ppp: f32) -> Option<std::sync::Arc<egui::Galley>> {
    if let [only] = text.pieces.as_slice() {
        return Some(only.clone());
    }
    let at = egui::pos2(left, 0.0);
    placed_galley(std::iter::once((text, at)), at, ppp)
}

/// Texts, each at its own place, as one galley to paint at `origin`.
///
/// Each piece lands where painting its own galley at its place would put it:
/// epaint rounds a galley's position to a pixel, so each piece's offset is its
/// rounded position minus the rounded `origin`. `Galley` has a field private to
/// epaint, so the joined galley starts as a copy of the first piece's; its text
/// (the first piece) is only used to say whether it is empty.
fn placed_galley<'a>(
    placed: impl IntoIterator<Item = (&'a JoinedText, egui::Pos2)>,
    origin: egui::Pos2,
    ppp: f32,
) -> Option<std::sync::Arc<egui::Galley>> {
    let round = |v: f32| (v * ppp).round() / ppp;
    let mut joined: Option<egui::Galley> = None;
    let mut mesh_bounds = egui::Rect::NOTHING;
    let mut extent = egui::Rect::NOTHING;
    for (text, at) in placed {
        let mut x = at.x;
        for piece in &text.pieces {
            let galley = joined.get_or_insert_with(|| {
                let mut g = egui::Galley::clone(piece);
                g.rows.clear();
                g.num_vertices = 0;
                g.num_indices = 0;
                g
            });
            let offset = egui::vec2(round(x) - round(origin.x), round(at.y) - round(origin.y));
            galley
                .rows
                .extend(piece.rows.iter().map(|row| egui::epaint::text::PlacedRow {
                    pos: row.pos + offset,
                    row: row.row.clone(),
                    ends_with_newline: false,
                }));
            mesh_bounds = mesh_bounds.union(piece.mesh_bounds.translate(offset));
            extent = extent.union(piece.rect.translate(offset));
            galley.num_vertices += piece.num_vertices;
            galley.num_indices += piece.num_indices;
            x += piece.size().x;
        }
    }
    let mut joined = joined?;
    joined.rect = extent;
    joined.mesh_bounds = mesh_bounds;
    Some(std::sync::Arc::new(joined))
}

/// The pieces [`live_label`] lays out `text` in: each ASCII digit and point
/// alone, every run of other characters whole.
fn live_pieces(text: &str) -> Vec<&str> {
    let mut pieces = Vec::new();
    let mut run_start = 0;
    for (i, c) in text.char_indices() {
        if c.is_ascii_digit() || c == '.' {
            if run_start < i {
                pieces.extend(text.get(run_start..i));
            }
            pieces.extend(text.get(i..i + 1));
            run_start = i + 1;
        }
    }
    if run_start < text.len() {
        pieces.extend(text.get(run_start..));
    }
    pieces
}

/// A one-line label for text whose numbers change every frame while a lesson
/// animates (the angle, its sine, a check's residual), drawn like
/// [`egui::Label`] with the same style, without wrapping.
///
/// A label is shaped anew whenever its text changes: for these that was the
/// largest part of the text layout in an animating frame. This one is laid out
/// from pieces (each digit and point alone, the words between them whole) that
/// egui's galley cache keeps across frames, joined side by side: digits have
/// one width in the fonts shipped, and no pair across a piece's edge is kerned
/// in them. Its accessible label is the whole text, as a `Label`'s.
pub fn live_label(ui: &mut Ui, text: impl Into<RichText>) -> egui::Response {
    let text: RichText = text.into();
    let plain = text.text().to_owned();
    let mut job = egui::text::LayoutJob::default();
    text.append_to(
        &mut job,
        ui.style(),
        egui::FontSelection::Default,
        egui::Align::Center,
    );
    let format = job
        .sections
        .first()
        .map(|section| section.format.clone())
        .unwrap_or_default();
    let pieces = with_char_galleys(ui.ctx(), |chars, fonts| {
        live_pieces(&plain)
            .into_iter()
            .map(|piece| {
                let mut it = piece.chars();
                match (it.next(), it.next()) {
                    // A digit or point: shared by the pass's grids and labels.
                    (Some(c), None) => chars.get(fonts, c, &format),
                    _ => fonts.layout_job(egui::text::LayoutJob::single_section(
                        piece.to_owned(),
                        format.clone(),
                    )),
                }
            })
            .collect()
    });
    let joined = JoinedText::new(plain, pieces);
    let (rect, response) = ui.allocate_exact_size(joined.size, Sense::hover());
    if ui.is_rect_visible(rect)
        && let Some(galley) = joined_galley(&joined, rect.left(), ui.pixels_per_point())
    {
        // A text without a color of its own takes the label color, as a `Label`'s does.
        ui.painter()
            .galley(rect.left_top(), galley, ui.visuals().text_color());
    }
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, &joined.text));
    response
}

/// Shows an editable matrix: one [`ParsedField`] per entry, each with the
/// accessible label `"<name> row i column j"`. When an entry's text changed and
/// `parse` accepts it, returns `(i, j, value)`. Rejected texts are listed under
/// the grid with their reasons; `marks` are outlined.
///
/// `values` are the entries in use (the last good ones), which the copy menu
/// of a 4 × 4 grid exports.
#[allow(clippy::too_many_arguments)] // One grid, described in full; a struct would only rename them.
pub fn editable_grid<const R: usize, const C: usize>(
    ui: &mut Ui,
    name: &str,
    caption: &str,
    fields: &mut [[ParsedField; C]; R],
    values: &[[f64; C]; R],
    enabled: bool,
    marks: Marks,
    parse: impl Fn(&str) -> Result<f64, String>,
) -> Option<(usize, usize, f64)> {
    let mut out = None;
    let stroke = egui::Stroke::new(2.0, Color32::from_rgb(230, 160, 20));
    ui.vertical(|ui| {
        caption_ui(ui, name, caption, values);
        bracketed(ui, bracket_stroke(ui), |ui| {
            fixed_rows(ui, egui::vec2(4.0, 2.0), fields.iter_mut(), |ui, i, row| {
                for (j, field) in row.iter_mut().enumerate() {
                    let label = entry_label(name, i, j);
                    let response = field.cell_ui(ui, &label, 40.0, enabled);
                    if marks.marks(i, j) {
                        ui.painter().rect_stroke(
                            response.rect.expand(1.0),
                            2.0,
                            stroke,
                            egui::StrokeKind::Outside,
                        );
                    }
                    if response.changed() {
                        match parse(&field.text) {
                            Ok(v) => {
                                field.error = None;
                                out = Some((i, j, v));
                            }
                            Err(e) => field.error = Some(e),
                        }
                    }
                }
            });
        });
        for (i, row) in fields.iter().enumerate() {
            for (j, field) in row.iter().enumerate() {
                if let Some(e) = &field.error {
                    ui.label(
                        RichText::new(format!("⚠ {}: {e}", entry_label(name, i, j)))
                            .color(ui.visuals().error_fg_color)
                            .small(),
                    );
                }
            }
        }
    });
    out
}

/// Subscript digits for indices in formulas: `sub(12)` is `"₁₂"`.
pub fn sub(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| match c.to_digit(10) {
            Some(d) => char::from_u32(0x2080 + d).unwrap_or(c),
            None => c,
        })
        .collect()
}

/// A grid's caption, and its copy menu beside it.
fn caption_ui<const R: usize, const C: usize>(
    ui: &mut Ui,
    name: &str,
    caption: &str,
    rows: &[[f64; C]; R],
) {
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(caption).strong());
        copy_menu_ui(ui, name, rows);
    });
}

/// The rows of a 4 × 4 grid as a matrix; `None` for any other shape.
fn matrix4<const R: usize, const C: usize>(rows: &[[f64; C]; R]) -> Option<glam::DMat4> {
    if R != 4 || C != 4 {
        return None;
    }
    let mut out = [[0.0; 4]; 4];
    for (out_row, row) in out.iter_mut().zip(rows) {
        for (o, v) in out_row.iter_mut().zip(row) {
            *o = *v;
        }
    }
    Some(mat4lab_core::from_rows(out))
}

/// The name of an export format in a "Copied M as …" message.
pub fn format_name(format: ExportFormat) -> &'static str {
    match format {
        ExportFormat::Latex => "LaTeX",
        ExportFormat::NumPy => "NumPy",
        ExportFormat::Glam => "glam",
        ExportFormat::Glsl => "GLSL",
        ExportFormat::Wgsl => "WGSL",
        ExportFormat::ThreeSet => "three.js (set)",
        ExportFormat::ThreeElements => "three.js (elements)",
        ExportFormat::Csv => "CSV",
        ExportFormat::Rows => "Mat4 Lab rows",
    }
}

/// The accessible name of the copy menu of the matrix called `name`: `"Copy M"`.
pub fn copy_menu_label(name: &str) -> String {
    format!("Copy {name}")
}

/// A small "Copy ▾" menu with one entry per export format of the core (for a
/// grid that is not 4 × 4, the formats of any shape: LaTeX, NumPy, CSV, rows);
/// the chosen one puts the matrix on the clipboard (through eframe, so on the
/// web too) and flashes "Copied M as LaTeX" in the top bar.
fn copy_menu_ui<const R: usize, const C: usize>(ui: &mut Ui, name: &str, rows: &[[f64; C]; R]) {
    let m = matrix4(rows);
    let response = ui
        .menu_button(RichText::new("Copy ▾").small(), |ui| {
            // One choice for every grid, kept while the app runs.
            let rounded_id = egui::Id::unique("mat4lab_copy_rounded");
            let mut rounded = ui
                .ctx()
                .data(|d| d.get_temp::<bool>(rounded_id))
                .unwrap_or(false);
            if ui
                .checkbox(
                    &mut rounded,
                    format!("Rounded to {SHOWN_DECIMALS} decimals, as shown"),
                )
                .changed()
            {
                ui.ctx().data_mut(|d| d.insert_temp(rounded_id, rounded));
            }
            ui.label(RichText::new(format!("Copy {name} as")).weak());
            for format in ExportFormat::ALL {
                let text = match m {
                    Some(m) if rounded => {
                        export_rounded(&m, format, SHOWN_DECIMALS).map_err(|e| e.to_string())
                    }
                    Some(m) => export(&m, format).map_err(|e| e.to_string()),
                    None if any_shape(format) => {
                        let rows: Vec<Vec<f64>> = rows.iter().map(|r| r.to_vec()).collect();
                        if rounded {
                            export_rows_rounded(&rows, format, SHOWN_DECIMALS)
                        } else {
                            export_rows(&rows, format)
                        }
                        .map_err(|e| e.to_string())
                    }
                    None => continue,
                };
                if ui.button(format.label()).clicked() {
                    match text {
                        Ok(text) => {
                            ui.ctx().copy_text(text);
                            crate::flash::show(
                                ui.ctx(),
                                format!("Copied {name} as {}", format_name(format)),
                            );
                        }
                        Err(e) => crate::flash::show(ui.ctx(), format!("⚠ {name}: {e}")),
                    }
                    ui.close();
                }
            }
        })
        .response
        .on_hover_text(format!("Copy {name} as LaTeX, NumPy, CSV, or code"));
    let label = copy_menu_label(name);
    ui.ctx()
        .accesskit_node_builder(response.id, move |node| node.set_label(label));
}

#[cfg(test)]
#[allow(clippy::expect_used)] // A test's failure message.
mod tests {
    use super::{CharGalleys, char_galley, live_pieces, with_char_galleys};
    use std::sync::Arc;

    /// The text format the glyph-table tests draw in.
    fn format() -> egui::TextFormat {
        egui::TextFormat::simple(egui::FontId::monospace(13.0), egui::Color32::WHITE)
    }

    /// Runs one pass that asks the glyph table for each character of `text`.
    fn pass(ctx: &egui::Context, text: &str) -> Vec<Arc<egui::Galley>> {
        let format = format();
        let mut galleys = Vec::new();
        let mut output = ctx.run_ui(egui::RawInput::default(), |ui| {
            galleys = with_char_galleys(ui.ctx(), |table, fonts| {
                text.chars().map(|c| table.get(fonts, c, &format)).collect()
            });
        });
        // No painter takes the font atlas's updates here.
        output.textures_delta.clear();
        galleys
    }

    #[test]
    fn a_digit_that_leaves_the_numbers_for_a_while_is_not_laid_out_again() {
        // egui's cache drops a galley a pass did not ask for; the table asks
        // for its characters every pass, so '1' comes back as the same galley.
        let ctx = egui::Context::default();
        let first = pass(&ctx, "15");
        for _ in 0..10 {
            pass(&ctx, "20");
        }
        let back = pass(&ctx, "15");
        assert!(Arc::ptr_eq(&first[0], &back[0]), "'1' was laid out again");
        assert!(Arc::ptr_eq(&first[1], &back[1]), "'5' was laid out again");
        // And egui's own cache still holds it (the table did not just keep an
        // old galley of its own).
        let mut cached = None;
        let mut output = ctx.run_ui(egui::RawInput::default(), |ui| {
            cached = Some(
                ui.ctx()
                    .fonts_mut(|fonts| char_galley(fonts, '1', &format())),
            );
        });
        output.textures_delta.clear();
        let cached = cached.expect("the pass ran");
        assert!(
            Arc::ptr_eq(&first[0], &cached),
            "egui's cache laid '1' out again"
        );
    }

    #[test]
    fn a_character_not_drawn_for_long_leaves_the_table() {
        let ctx = egui::Context::default();
        pass(&ctx, "15");
        for _ in 0..=CharGalleys::KEEP_PASSES {
            pass(&ctx, "2");
        }
        let id = egui::Id::unique("mat4lab_char_galleys");
        let table = ctx
            .data_mut(|d| d.get_temp::<CharGalleys>(id))
            .expect("the table is kept between passes");
        let kept: String = table.entries.iter().map(|e| e.c).collect();
        assert_eq!(kept, "2");
    }

    #[test]
    fn a_new_scale_lays_the_characters_out_at_that_scale() {
        let ctx = egui::Context::default();
        mat4lab_core::assert_approx_eq!(f64::from(pass(&ctx, "1")[0].pixels_per_point), 1.0);
        ctx.set_pixels_per_point(2.0);
        pass(&ctx, "1"); // egui takes the new scale at the start of a pass.
        mat4lab_core::assert_approx_eq!(f64::from(pass(&ctx, "1")[0].pixels_per_point), 2.0);
    }

    #[test]
    fn live_pieces_split_digits_and_points_alone_and_keep_the_words_whole() {
        assert_eq!(
            live_pieces("residual 2.2e-16 (≤ 1e-9: passed)"),
            [
                "residual ",
                "2",
                ".",
                "2",
                "e-",
                "1",
                "6",
                " (≤ ",
                "1",
                "e-",
                "9",
                ": passed)"
            ]
        );
        assert_eq!(
            live_pieces("α = 30.0° (0.5236 rad):"),
            [
                "α = ", "3", "0", ".", "0", "° (", "0", ".", "5", "2", "3", "6", " rad):"
            ]
        );
        assert_eq!(live_pieces("12"), ["1", "2"]);
        assert!(live_pieces("").is_empty());
    }

    #[test]
    fn live_pieces_join_back_to_the_text() {
        for text in [
            "sin α = -0.5000,",
            "1 − cos α = 0.1340",
            "U²",
            "∞ 1.5e+30 ≤",
        ] {
            assert_eq!(live_pieces(text).concat(), text);
        }
    }
}
