//! Figures with plotters, as PNG and SVG, with an embedded font (no system fonts needed).

use std::borrow::Cow;
use std::cell::RefCell;
use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::coord::{CoordTranslate, Shift};
use plotters::drawing::Rect;
use plotters::element::{CoordMapper, Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};

/// One curve: a label and its (x, y) points.
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// One 3-D path: a label and (x, y, z) points.
#[derive(Debug, Clone)]
pub struct Path3 {
    /// Legend text (the overhead panel carries the legend; the report's views use it).
    pub label: String,
    /// Points (x, y, z) in metres.
    pub points: Vec<(f64, f64, f64)>,
}

/// A panel: a title, axis labels with units, curves, and optional marker points.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Curves.
    pub curves: Vec<Curve>,
    /// Keep equal scales on both axes (overhead views).
    pub equal_aspect: bool,
    /// Circles to draw: (x, y, radius) in data units (obstacles).
    pub circles: Vec<(f64, f64, f64)>,
    /// Point clouds drawn as dots (landing scatter); cloud i takes colour i, the colour of
    /// the curves drawn for it (see `curves_per_colour`).
    pub scatter: Vec<Curve>,
    /// Curves drawn in one colour: curve i takes colour `i / curves_per_colour` (2: a
    /// vehicle's 50 % and 95 % ellipses in the colour of its landing points); 1 by default.
    pub curves_per_colour: usize,
    /// A density map drawn under everything: a grid of counts over a box.
    pub heatmap: Option<samara::footprint::Histogram2d>,
    /// Envelopes `(x, low, high)` drawn as faint bands; band i takes the colour of curve i.
    pub envelopes: Vec<Vec<(f64, f64, f64)>>,
    /// The y-range is set on the points with x at or after this (a start transient before it
    /// is drawn, clipped, but does not set the range).
    pub y_from_x: Option<f64>,
    /// A logarithmic y-axis (points with y <= 0 are not drawn).
    pub log_y: bool,
    /// Mark each point with a dot (a value per cycle).
    pub markers: bool,
}

impl Panel {
    /// A panel with curves and no extras.
    pub fn new(title: &str, x_label: &str, y_label: &str, curves: Vec<Curve>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            curves,
            equal_aspect: false,
            circles: vec![],
            scatter: vec![],
            curves_per_colour: 1,
            heatmap: None,
            envelopes: vec![],
            y_from_x: None,
            log_y: false,
            markers: false,
        }
    }
}

/// Registers the embedded DejaVu Sans font once; call before drawing.
pub fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Run colours, distinguishable and print-safe.
pub fn colour(i: usize) -> RGBColor {
    const C: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    C[i % C.len()]
}

/// Thins a series to at most `n` points for drawing.
pub fn thin<T: Copy>(v: &[T], n: usize) -> Vec<T> {
    if v.len() <= n {
        return v.to_vec();
    }
    let step = v.len().div_ceil(n);
    let mut out: Vec<T> = v.iter().step_by(step).copied().collect();
    out.push(*v.last().unwrap());
    out
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        let pad = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        return (lo - pad, hi + pad);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

type AnyErr = Box<dyn std::error::Error>;

/// A compact tick label: at most four significant figures, no trailing zeros.
fn tick(v: &f64) -> String {
    if *v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    // a tick a rounding error below zero
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// A tick label on a log10 axis: the value 10^v.
fn log_tick(v: &f64) -> String {
    let x = 10f64.powf(*v);
    if (-2.0..=3.0).contains(v) {
        tick(&x)
    } else {
        format!("{x:.0e}")
    }
}

/// A tick label on a log10 axis that spans whole decades: 10^v at a whole v, nothing between
/// (a half-decade tick would read 0.3162).
fn decade_tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        log_tick(&v.round())
    } else {
        String::new()
    }
}

/// Whole decades inside the log10 range [y0, y1] (as counted on the axis: 10^-2 to 10^0 is 3).
fn whole_decades(y0: f64, y1: f64) -> f64 {
    y1.floor() - y0.ceil() + 1.0
}

/// The y-value a panel draws for `y` (its log10 on a log axis; `None`: not drawn).
fn panel_y(p: &Panel, y: f64) -> Option<f64> {
    if p.log_y {
        (y > 0.0).then(|| y.log10())
    } else {
        Some(y)
    }
}

/// A pixel of the drawing backend (plotters rounds every point to one before drawing).
type Pixel = (i32, i32);

/// Which points of a 1-pixel-wide polyline draw its pixels (their indices, in order): of each
/// run of consecutive points in one pixel column, its first, lowest, highest and last point.
/// The segments inside a column are vertical and opaque, so together they cover the column from
/// the run's lowest to its highest point whatever the order; the segments between columns (the
/// anti-aliased ones) are the same as before. A column drawn as 6000 samples thinned over a
/// 400-pixel panel keeps at most 4 points, 2 where the curve is smooth.
pub fn column_extremes(points: &[Pixel]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut run = [0usize; 4]; // first, lowest, highest, last
    for (i, p) in points.iter().enumerate() {
        if i > 0 && points[run[0]].0 == p.0 {
            if p.1 < points[run[1]].1 {
                run[1] = i;
            }
            if p.1 > points[run[2]].1 {
                run[2] = i;
            }
            run[3] = i;
        } else {
            if i > 0 {
                push_run(run, &mut out);
            }
            run = [i; 4];
        }
    }
    if !points.is_empty() {
        push_run(run, &mut out);
    }
    out
}

/// Appends the indices of a column run in their order, each once.
fn push_run(mut run: [usize; 4], out: &mut Vec<usize>) {
    run.sort_unstable();
    for (k, &i) in run.iter().enumerate() {
        if k == 0 || run[k - 1] != i {
            out.push(i);
        }
    }
}

/// Which vertices of a filled polygon fill its pixels (their indices, in order), for plotters'
/// scan-line fill: when it sweeps column by column (the polygon wider than tall in pixels) it
/// skips vertical edges, so of each run of consecutive vertices in one pixel column only the
/// first and the last (the ends of the edges to the neighbouring columns) count. A taller
/// polygon is kept whole (that sweep goes row by row).
pub fn column_ends(points: &[Pixel]) -> Vec<usize> {
    let span = |k: fn(&Pixel) -> i32, v: &mut dyn Iterator<Item = &Pixel>| {
        let (lo, hi) = v
            .map(k)
            .fold((i32::MAX, i32::MIN), |(a, b), c| (a.min(c), b.max(c)));
        hi.saturating_sub(lo)
    };
    let all: Vec<usize> = (0..points.len()).collect();
    if points.len() < 3 || span(|p| p.0, &mut points.iter()) <= span(|p| p.1, &mut points.iter()) {
        return all;
    }
    let kept: Vec<usize> = all
        .into_iter()
        .filter(|&i| {
            let starts = i == 0 || points[i - 1].0 != points[i].0;
            let ends = i + 1 == points.len() || points[i + 1].0 != points[i].0;
            starts || ends
        })
        .collect();
    // all the non-vertical edges at one height: plotters would draw a line, not a fill
    if span(|p| p.1, &mut kept.iter().map(|&i| &points[i])) == 0 {
        return (0..points.len()).collect();
    }
    kept
}

/// The pixels of a plotting area, both edges included (plotters clamps a point beyond them
/// onto them).
#[derive(Clone, Copy, Debug)]
struct Frame {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl Frame {
    fn of<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>) -> Self {
        let (x, y) = area.get_pixel_range();
        Self {
            x0: x.start,
            y0: y.start,
            x1: x.end,
            y1: y.end,
        }
    }

    /// `p` moved onto the frame, as plotters draws a point beyond it.
    fn clamp(&self, p: Pixel) -> Pixel {
        (p.0.clamp(self.x0, self.x1), p.1.clamp(self.y0, self.y1))
    }

    /// The sides of the frame `p` lies beyond, one bit each (0: inside).
    fn beyond(&self, p: Pixel) -> u8 {
        u8::from(p.0 < self.x0)
            | u8::from(p.0 > self.x1) << 1
            | u8::from(p.1 < self.y0) << 2
            | u8::from(p.1 > self.y1) << 3
    }

    /// The part of the segment from `a` to `b` inside the frame (Liang-Barsky), its ends
    /// rounded to pixels: an end inside is kept as it is.
    fn clip(&self, a: Pixel, b: Pixel) -> Option<(Pixel, Pixel)> {
        let (ax, ay) = (f64::from(a.0), f64::from(a.1));
        let (dx, dy) = (f64::from(b.0) - ax, f64::from(b.1) - ay);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, ax - f64::from(self.x0)),
            (dx, f64::from(self.x1) - ax),
            (-dy, ay - f64::from(self.y0)),
            (dy, f64::from(self.y1) - ay),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        let at = |t: f64| ((ax + t * dx).round() as i32, (ay + t * dy).round() as i32);
        (t0 <= t1).then(|| {
            (
                if t0 > 0.0 { at(t0) } else { a },
                if t1 < 1.0 { at(t1) } else { b },
            )
        })
    }

    /// The pieces of a path inside the frame: it is split where it leaves the frame, each
    /// piece ending on the frame where the path crosses it.
    fn pieces(&self, path: &[Pixel]) -> Vec<Vec<Pixel>> {
        let mut out = Vec::new();
        let mut piece: Vec<Pixel> = Vec::new();
        for w in path.windows(2) {
            let Some((from, to)) = self.clip(w[0], w[1]) else {
                out.push(std::mem::take(&mut piece));
                continue;
            };
            // a piece is open only while the path is inside, so one starting beyond the frame
            // starts a piece
            if piece.is_empty() {
                piece.push(from);
            }
            if piece.last() != Some(&to) {
                piece.push(to);
            }
            if to != w[1] {
                out.push(std::mem::take(&mut piece));
            }
        }
        out.push(piece);
        out.retain(|p| p.len() >= 2);
        out
    }
}

/// A bitmap backend that paints only the pixels inside a frame, each as the backend would.
/// Plotters fills a wide line's polygons column by column or row by row, with
/// [`DrawingBackend::draw_line`] and [`DrawingBackend::draw_pixel`]; a line reaching the edge
/// of its panel would paint half its width beyond it.
struct Clipped<'a, DB> {
    inner: &'a mut DB,
    frame: Frame,
}

impl<DB: DrawingBackend> DrawingBackend for Clipped<'_, DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        p: BackendCoord,
        colour: BackendColor,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        if self.frame.beyond(p) != 0 {
            return Ok(());
        }
        self.inner.draw_pixel(p, colour)
    }

    /// A row or column: the pixels `BitMapBackend` fills for it (an opaque column from one
    /// end to the other in either order; otherwise from the first end up to the pixel before
    /// one past the second, as a rectangle), those in the frame filled by the backend as one
    /// line; any other line pixel by pixel (as the backend does).
    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        if (from.0 != to.0 && from.1 != to.1) || style.stroke_width() != 1 {
            return plotters_backend::rasterizer::draw_line(self, from, to, style);
        }
        let rect_span = |a: i32, b: i32| (a.min(b + 1), a.max(b + 1) - 1);
        let ((x0, x1), (y0, y1)) = if style.color().alpha >= 1.0 && from.1 != to.1 {
            ((from.0, from.0), (from.1.min(to.1), from.1.max(to.1)))
        } else {
            (rect_span(from.0, to.0), rect_span(from.1, to.1))
        };
        let f = &self.frame;
        let (x0, x1, y0, y1) = (x0.max(f.x0), x1.min(f.x1), y0.max(f.y0), y1.min(f.y1));
        if x0 > x1 || y0 > y1 {
            return Ok(());
        }
        self.inner.draw_line((x0, y0), (x1, y1), style)
    }
}

/// A backend that draws a line wider than a pixel without painting outside a frame.
trait FramedPath: DrawingBackend {
    fn draw_path_in(
        &mut self,
        path: Vec<Pixel>,
        style: &ShapeStyle,
        frame: Frame,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>>;
}

impl FramedPath for BitMapBackend<'_> {
    fn draw_path_in(
        &mut self,
        path: Vec<Pixel>,
        style: &ShapeStyle,
        frame: Frame,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        // each segment a filled quadrilateral of its own (plotters' `draw_line` of a wide line):
        // plotters' `draw_path` fills one mitred outline of the whole path by pairing its edges,
        // which leaves holes where a jagged line folds over itself
        let mut clipped = Clipped { inner: self, frame };
        path.windows(2)
            .try_for_each(|w| clipped.draw_line(w[0], w[1], style))
    }
}

/// An SVG viewer strokes the line itself (its mitres limited to 4 times the width); a path
/// inside the frame stays within a few pixels of it.
impl FramedPath for SVGBackend<'_> {
    fn draw_path_in(
        &mut self,
        path: Vec<Pixel>,
        style: &ShapeStyle,
        _: Frame,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.draw_path(path, style)
    }
}

/// Maps a point to its pixel unclamped (plotters' `BackendCoordOnly` clamps it onto the
/// plotting area, which a line wider than a pixel cannot be drawn through: see [`Outline`]).
struct Unclamped;

impl CoordMapper for Unclamped {
    type Output = BackendCoord;
    fn map<CT: CoordTranslate>(coord: &CT, from: &CT::From, _: &Rect) -> BackendCoord {
        coord.translate(from)
    }
}

/// How an [`Outline`] is drawn.
#[derive(Clone, Copy)]
enum Ink {
    /// As a line (plotters' `LineSeries`).
    Line(ShapeStyle),
    /// Filled (plotters' `Polygon`).
    Fill(BackendColor),
}

/// A polyline or a filled polygon that hands the backend only the points that change the
/// drawing, the indices of the points drawn left in `kept`:
/// - a 1-pixel line, points beyond the plotting area clamped onto it (as plotters draws
///   them): [`column_extremes`];
/// - a wider line: the points but repeats and those beyond one side of the area between
///   neighbours beyond the same side, drawn as the pieces inside the area ([`Frame::pieces`])
///   with [`FramedPath`]. Plotters would clamp the points beyond onto the edge, and the
///   mitred outline of the sharp turns there shoots out of the panel;
/// - a polygon, clamped: [`column_ends`].
struct Outline<'a, C: Clone> {
    points: Cow<'a, [C]>,
    ink: Ink,
    frame: Frame,
    kept: RefCell<Vec<usize>>,
}

impl<'a, C: Clone> Outline<'a, C> {
    fn new(points: Cow<'a, [C]>, ink: Ink, frame: Frame) -> Self {
        Self {
            points,
            ink,
            frame,
            kept: RefCell::new(Vec::new()),
        }
    }

    /// The points drawn (none before it is drawn).
    fn drawn(self) -> Vec<C> {
        let kept = self.kept.into_inner();
        kept.iter().map(|&i| self.points[i].clone()).collect()
    }
}

impl<'b, C: Clone> PointCollection<'b, C, Unclamped> for &'b Outline<'_, C> {
    type Point = &'b C;
    type IntoIter = &'b [C];
    fn point_iter(self) -> &'b [C] {
        &self.points
    }
}

/// The points of a line wider than a pixel that change its pieces in `frame` (indices): the
/// first, and after it each one that neither repeats the last one kept nor lies beyond a side
/// of the frame with both its neighbours (the segments to it and past it would be beyond
/// that side, as is the one that replaces them).
fn wide_line_points(pixels: &[Pixel], frame: &Frame) -> Vec<usize> {
    let mut kept: Vec<usize> = Vec::with_capacity(pixels.len());
    for (i, &p) in pixels.iter().enumerate() {
        let Some(&k) = kept.last() else {
            kept.push(i);
            continue;
        };
        let outside = |q: Option<&Pixel>| q.map_or(0, |&q| frame.beyond(q));
        let hidden = frame.beyond(pixels[k]) & frame.beyond(p) & outside(pixels.get(i + 1));
        if pixels[k] != p && hidden == 0 {
            kept.push(i);
        }
    }
    kept
}

impl<C: Clone, DB: FramedPath> Drawable<DB, Unclamped> for Outline<'_, C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let frame = &self.frame;
        let mut pixels: Vec<Pixel> = points.collect();
        let wide = matches!(self.ink, Ink::Line(s) if s.stroke_width > 1);
        if !wide {
            pixels.iter_mut().for_each(|p| *p = frame.clamp(*p));
        }
        let kept = match self.ink {
            Ink::Fill(_) => column_ends(&pixels),
            Ink::Line(_) if wide => wide_line_points(&pixels, frame),
            Ink::Line(_) => column_extremes(&pixels),
        };
        let path: Vec<Pixel> = kept.iter().map(|&i| pixels[i]).collect();
        *self.kept.borrow_mut() = kept;
        match self.ink {
            Ink::Fill(colour) => backend.fill_polygon(path, &colour),
            Ink::Line(style) if wide => {
                if path.iter().all(|&p| frame.beyond(p) == 0) {
                    return backend.draw_path_in(path, &style, *frame);
                }
                frame
                    .pieces(&path)
                    .into_iter()
                    .try_for_each(|piece| backend.draw_path_in(piece, &style, *frame))
            }
            Ink::Line(style) => backend.draw_path(path, &style),
        }
    }
}

/// What the first drawing of a figure (the PNG) leaves for the second (the SVG, of the same
/// size and layout): each panel's axis ranges and the points of its lines and bands that were
/// drawn, so the second drawing neither scans nor maps the points the first one dropped.
#[derive(Default)]
struct Memo {
    panels: Vec<PanelMemo>,
    paths3d: Vec<Vec<(f64, f64, f64)>>,
}

/// A panel's part of a [`Memo`].
#[derive(Default)]
struct PanelMemo {
    range: (f64, f64, f64, f64),
    curves: Vec<Vec<(f64, f64)>>,
    bands: Vec<Vec<(f64, f64)>>,
}

/// A drawing of a figure: the first, which fills the memo, or one after it, which reads it.
enum Pass<'a, T> {
    First(&'a mut T),
    Again(&'a T),
}

/// The axis ranges of a panel drawn in `area`: over its data, its heat map and circles, and
/// equal scales if asked.
fn panel_range<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> (f64, f64, f64, f64) {
    let all = || {
        p.curves
            .iter()
            .chain(&p.scatter)
            .flat_map(|c| c.points.iter().copied())
            .chain(
                p.envelopes
                    .iter()
                    .flatten()
                    .flat_map(|&(x, lo, hi)| [(x, lo), (x, hi)]),
            )
    };
    let (mut x0, mut x1) = range(all().map(|q| q.0));
    let from = p.y_from_x.unwrap_or(f64::NEG_INFINITY);
    let (mut y0, mut y1) = range(
        all()
            .filter(|q| q.0 >= from)
            .filter_map(|q| panel_y(p, q.1)),
    );
    if let Some(h) = &p.heatmap {
        (x0, x1, y0, y1) = (x0.min(h.x0), x1.max(h.x1), y0.min(h.y0), y1.max(h.y1));
    }
    for &(cx, cy, r) in &p.circles {
        x0 = x0.min(cx - r);
        x1 = x1.max(cx + r);
        y0 = y0.min(cy - r);
        y1 = y1.max(cy + r);
    }
    if p.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (w.max(1) as f64 * 0.85, h.max(1) as f64 * 0.8);
        let sx = (x1 - x0) / w;
        let sy = (y1 - y0) / h;
        if sx > sy {
            let m = 0.5 * (y0 + y1);
            let half = 0.5 * sx * h;
            y0 = m - half;
            y1 = m + half;
        } else {
            let m = 0.5 * (x0 + x1);
            let half = 0.5 * sy * w;
            x0 = m - half;
            x1 = m + half;
        }
    }
    (x0, x1, y0, y1)
}

fn draw_panel<DB: FramedPath>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    mut memo: Pass<PanelMemo>,
) -> Result<(), AnyErr>
where
    DB::ErrorType: 'static,
{
    let (x0, x1, y0, y1) = match &mut memo {
        Pass::First(m) => {
            m.range = panel_range(area, p);
            m.range
        }
        Pass::Again(m) => m.range,
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 17))
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    // a log axis over two decades or more is ticked at whole decades only
    let decades = whole_decades(y0, y1);
    let decade_axis = p.log_y && decades >= 2.0;
    let y_ticks: &dyn Fn(&f64) -> String = if decade_axis {
        &decade_tick
    } else if p.log_y {
        &log_tick
    } else {
        &tick
    };
    let y_labels = if decade_axis { decades as usize } else { 6 };
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .x_labels(6)
        .y_labels(y_labels)
        .x_label_formatter(&tick)
        .y_label_formatter(&y_ticks)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let frame = Frame::of(chart.plotting_area());
    if let Some(h) = &p.heatmap {
        let max = h.counts.iter().copied().max().unwrap_or(0).max(1) as f64;
        let [dx, dy] = h.bin_size();
        chart.draw_series(
            (0..h.ny)
                .flat_map(|iy| (0..h.nx).map(move |ix| (ix, iy)))
                .filter_map(|(ix, iy)| {
                    let c = h.count(ix, iy);
                    (c > 0).then(|| {
                        let f = (c as f64 / max).sqrt();
                        let shade = (235.0 - 200.0 * f) as u8;
                        let (x, y) = (h.x0 + ix as f64 * dx, h.y0 + iy as f64 * dy);
                        Rectangle::new(
                            [(x, y), (x + dx, y + dy)],
                            RGBColor(shade, shade, 255).filled(),
                        )
                    })
                }),
        )?;
    }
    // each band fainter as more overlap, so five stacked bands stay see-through (the mean
    // lines on top carry the comparison between runs)
    let band_alpha = 0.16 / (p.envelopes.len() as f64 / 2.0).max(1.0);
    for (i, e) in p.envelopes.iter().enumerate() {
        if e.len() < 2 {
            if let Pass::First(m) = &mut memo {
                m.bands.push(Vec::new());
            }
            continue;
        }
        // the band between the running minimum and maximum, as one polygon
        let points = match &memo {
            Pass::First(_) => Cow::Owned(
                e.iter()
                    .map(|&(x, _, hi)| (x, hi))
                    .chain(e.iter().rev().map(|&(x, lo, _)| (x, lo)))
                    .collect(),
            ),
            Pass::Again(m) => Cow::Borrowed(m.bands[i].as_slice()),
        };
        let ink = Ink::Fill(colour(i).mix(band_alpha).to_backend_color());
        let band = Outline::new(points, ink, frame);
        chart.draw_series::<Unclamped, Outline<_>, _, _>(std::iter::once(&band))?;
        if let Pass::First(m) = &mut memo {
            m.bands.push(band.drawn());
        }
    }
    for (i, c) in p.scatter.iter().enumerate() {
        let col = colour(i);
        chart.draw_series(
            c.points
                .iter()
                .map(|&q| Circle::new(q, 2, col.mix(0.55).filled())),
        )?;
    }
    for (i, c) in p.curves.iter().enumerate() {
        let col = colour(i / p.curves_per_colour.max(1));
        let pts = || {
            c.points
                .iter()
                .filter_map(|&(x, y)| panel_y(p, y).map(|y| (x, y)))
        };
        let width = if p.envelopes.is_empty() { 1 } else { 2 };
        let points = match &memo {
            Pass::First(_) => Cow::Owned(pts().collect()),
            Pass::Again(m) => Cow::Borrowed(m.curves[i].as_slice()),
        };
        let line = Outline::new(points, Ink::Line(col.stroke_width(width)), frame);
        chart.draw_series::<Unclamped, Outline<_>, _, _>(std::iter::once(&line))?;
        if let Pass::First(m) = &mut memo {
            m.curves.push(line.drawn());
        }
        if p.markers {
            chart.draw_series(pts().map(|q| Circle::new(q, 3, col.filled())))?;
        }
    }
    for &(cx, cy, r) in &p.circles {
        let pts: Vec<(f64, f64)> = (0..=48)
            .map(|k| {
                let a = k as f64 / 48.0 * std::f64::consts::TAU;
                (cx + r * a.cos(), cy + r * a.sin())
            })
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            pts,
            RGBColor(120, 120, 120).mix(0.35).filled(),
        )))?;
    }
    Ok(())
}

/// One legend entry: text, colour index, and whether it is a dot (a point cloud) or a line.
struct LegendEntry {
    label: String,
    colour: usize,
    dot: bool,
}

/// The legend of a figure: the labelled curves and clouds of its first labelled panel (the
/// panels of a figure share their runs), or nothing.
fn legend_entries(fig: &Figure) -> Vec<LegendEntry> {
    let Some(p) = fig.panels.iter().find(|p| {
        p.curves
            .iter()
            .chain(&p.scatter)
            .any(|c| !c.label.is_empty())
    }) else {
        return Vec::new();
    };
    let clouds = p.scatter.iter().enumerate().map(|(i, c)| LegendEntry {
        label: c.label.clone(),
        colour: i,
        dot: true,
    });
    let lines = p.curves.iter().enumerate().map(|(i, c)| LegendEntry {
        label: c.label.clone(),
        colour: i / p.curves_per_colour.max(1),
        dot: false,
    });
    clouds
        .chain(lines)
        .filter(|e| !e.label.is_empty())
        .collect()
}

const LEGEND_ROW: i32 = 20;

/// Lays legend entries out in rows across `width` pixels: `(x, row)` of each.
fn legend_layout(entries: &[LegendEntry], width: i32) -> Vec<(i32, i32)> {
    let (mut x, mut row) = (12, 0);
    entries
        .iter()
        .map(|e| {
            let w = 40 + 7 * e.label.chars().count() as i32;
            if x + w > width - 12 && x > 12 {
                (x, row) = (12, row + 1);
            }
            let at = (x, row);
            x += w;
            at
        })
        .collect()
}

/// The legend as a strip of its own under the title, so it hides no data.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> Result<(), AnyErr>
where
    DB::ErrorType: 'static,
{
    let style = TextStyle::from(("sans-serif", 13).into_font()).color(&BLACK);
    let width = area.dim_in_pixel().0 as i32;
    for (e, (x, row)) in entries.iter().zip(legend_layout(entries, width)) {
        let y = row * LEGEND_ROW + LEGEND_ROW / 2;
        let col = colour(e.colour);
        if e.dot {
            area.draw(&Circle::new((x + 10, y), 4, col.filled()))?;
        } else {
            area.draw(&PathElement::new(
                vec![(x, y), (x + 24, y)],
                col.stroke_width(3),
            ))?;
        }
        area.draw(&Text::new(e.label.as_str(), (x + 30, y - 7), style.clone()))?;
    }
    Ok(())
}

/// How many labels to ask of plotters for an axis over `range`: `n`, or more if plotters would
/// then tick fewer than three values (over -41 to 48 with 4 asked it ticks 0 alone, steps of
/// 20 giving 5).
fn labels_for(range: std::ops::Range<f64>, n: usize) -> usize {
    use plotters::coord::ranged1d::Ranged;
    let axis = plotters::coord::types::RangedCoordf64::from(range);
    (n..=3 * n)
        .find(|&k| axis.key_points(k).len() >= 3)
        .unwrap_or(n)
}

fn draw_3d<DB: FramedPath>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    paths: &[Path3],
    mut memo: Pass<Vec<Vec<(f64, f64, f64)>>>,
) -> Result<(), AnyErr>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = range(paths.iter().flat_map(|p| p.points.iter().map(|q| q.0)));
    let (y0, y1) = range(paths.iter().flat_map(|p| p.points.iter().map(|q| q.1)));
    let (z0, z1) = range(paths.iter().flat_map(|p| p.points.iter().map(|q| q.2)));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(10)
        .build_cartesian_3d(x0..x1, z0..z1, y0..y1)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.6;
        pb.pitch = 0.35;
        pb.scale = 0.78;
        pb.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 11))
        .light_grid_style(RGBColor(230, 230, 230))
        .max_light_lines(3)
        .x_labels(labels_for(x0..x1, 4))
        .y_labels(labels_for(z0..z1, 5))
        .z_labels(labels_for(y0..y1, 4))
        .x_formatter(&tick)
        .y_formatter(&tick)
        .z_formatter(&tick)
        .draw()?;
    let frame = Frame::of(chart.plotting_area());
    for (i, p) in paths.iter().enumerate() {
        let points = match &memo {
            Pass::First(_) => Cow::Owned(p.points.iter().map(|&(x, y, z)| (x, z, y)).collect()),
            Pass::Again(m) => Cow::Borrowed(m[i].as_slice()),
        };
        let ink = Ink::Line(colour(i).stroke_width(1));
        let line = Outline::new(points, ink, frame);
        chart.draw_series::<Unclamped, Outline<_>, _, _>(std::iter::once(&line))?;
        if let Pass::First(m) = &mut memo {
            m.push(line.drawn());
        }
    }
    // axis titles beside the tick labels of each axis (plotters' 3-D axes carry none):
    // x along the front-left bottom edge, y along the front-right one, z up the left side
    let style = TextStyle::from(("sans-serif", 14).into_font()).color(&BLACK);
    let (dx, dy, dz) = (x1 - x0, y1 - y0, z1 - z0);
    let titles = [
        ("x (m)", (0.5 * (x0 + x1), z0, y1 + 0.32 * dy)),
        ("y (m)", (x1 + 0.3 * dx, z0, 0.5 * (y0 + y1))),
        ("z (m)", (x0, z1 + 0.1 * dz, y1)),
    ];
    chart.draw_series(
        titles
            .into_iter()
            .map(|(t, at)| Text::new(t, at, style.clone())),
    )?;
    Ok(())
}

/// What a figure contains: an optional 3-D panel followed by 2-D panels on a grid.
pub struct Figure {
    /// Figure title (e.g. "Figure 4-2. Baseline case trajectory").
    pub title: String,
    /// Optional 3-D view drawn first.
    pub view3d: Option<Vec<Path3>>,
    /// 2-D panels.
    pub panels: Vec<Panel>,
    /// Grid columns.
    pub columns: usize,
    /// Pixel size.
    pub size: (u32, u32),
}

impl Figure {
    /// A figure of one 2-D panel, `size` pixels.
    pub fn single(title: impl Into<String>, panel: Panel, size: (u32, u32)) -> Self {
        Self {
            title: title.into(),
            view3d: None,
            panels: vec![panel],
            columns: 1,
            size,
        }
    }
}

fn draw_figure<DB: FramedPath>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    mut memo: Pass<Memo>,
) -> Result<(), AnyErr>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (top, rest) = root.split_vertically(34);
    top.titled(&fig.title, ("sans-serif", 20).into_font())?;
    let legend = legend_entries(fig);
    let rows = legend_layout(&legend, fig.size.0 as i32)
        .last()
        .map_or(0, |&(_, r)| r + 1);
    let (strip, body) = rest.split_vertically(rows * LEGEND_ROW + 4);
    draw_legend(&strip, &legend)?;
    let n = fig.panels.len() + usize::from(fig.view3d.is_some());
    let cols = fig.columns.max(1).min(n.max(1));
    let rows = n.div_ceil(cols);
    let areas = body.split_evenly((rows, cols));
    let mut k = 0;
    if let Some(paths) = &fig.view3d {
        let pass = match &mut memo {
            Pass::First(m) => Pass::First(&mut m.paths3d),
            Pass::Again(m) => Pass::Again(&m.paths3d),
        };
        draw_3d(&areas[0], "(a) 3-D view", paths, pass)?;
        k = 1;
    }
    for (j, p) in fig.panels.iter().enumerate() {
        match &mut memo {
            Pass::First(m) => {
                m.panels.push(PanelMemo::default());
                draw_panel(&areas[k + j], p, Pass::First(&mut m.panels[j]))?;
            }
            Pass::Again(m) => draw_panel(&areas[k + j], p, Pass::Again(&m.panels[j]))?,
        }
    }
    root.present()?;
    Ok(())
}

/// The figure drawn into an RGB buffer (8 bits a channel, row by row), as the PNG holds it,
/// and what that drawing leaves for the SVG's.
fn rgb(fig: &Figure) -> Result<(Vec<u8>, Memo)> {
    let (w, h) = fig.size;
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    let mut memo = Memo::default();
    draw_figure(
        BitMapBackend::with_buffer(&mut buf, fig.size).into_drawing_area(),
        fig,
        Pass::First(&mut memo),
    )
    .map_err(|e| anyhow!("{e}"))?;
    Ok((buf, memo))
}

/// An RGB buffer as PNG: fast deflate, the filter chosen row by row (the `image` crate's
/// default, which plotters used). Measured on the reproduction's 58 figures: one filter for
/// every row ("up") costs 0.6 times as much for files 2.6 times larger (36 MB, not 14);
/// no filter and zlib level 1 cost the same for 8.8 MB.
fn png_bytes(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = enc.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(out)
}

/// Writes `stem.png` and `stem.svg` in `dir`.
pub fn save(dir: &Path, stem: &str, fig: &Figure) -> Result<()> {
    register_fonts();
    std::fs::create_dir_all(dir)?;
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let tmp_png = dir.join(format!(".{stem}.tmp.png"));
    let tmp_svg = dir.join(format!(".{stem}.tmp.svg"));
    let (image, memo) = rgb(fig)
        .and_then(|(buf, memo)| Ok((png_bytes(&buf, fig.size)?, memo)))
        .map_err(|e| anyhow!("drawing {stem}.png: {e}"))?;
    std::fs::write(&tmp_png, image)?;
    let svg_area = SVGBackend::new(&tmp_svg, fig.size).into_drawing_area();
    draw_figure(svg_area, fig, Pass::Again(&memo))
        .map_err(|e| anyhow!("drawing {stem}.svg: {e}"))?;
    std::fs::rename(&tmp_png, &png)?;
    std::fs::rename(&tmp_svg, &svg)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_compact() {
        assert_eq!(tick(&-20000.0), "-20000");
        assert_eq!(tick(&0.05), "0.05");
        assert_eq!(tick(&2.5), "2.5");
        assert_eq!(tick(&0.0), "0");
        assert_eq!(tick(&1234.5678), "1235");
        // a tick a rounding error below zero reads 0, never -0
        assert_eq!(tick(&-1.0e-17), "0");
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&-0.00004), "-0.00004");
        assert_eq!(log_tick(&-2.0), "0.01");
        assert_eq!(log_tick(&-4.0), "1e-4");
        // a log axis over whole decades labels 10^k only, never a half decade
        assert_eq!(decade_tick(&-1.0), "0.1");
        assert_eq!(decade_tick(&(-2.0 + 1e-12)), "0.01");
        assert_eq!(decade_tick(&-0.5), "");
        assert_eq!(decade_tick(&-1.5), "");
        assert_eq!(whole_decades(-2.3, 0.4), 3.0);
        assert_eq!(whole_decades(-0.9, -0.2), 0.0);
    }

    /// A xorshift stream of `n` values in `0..m`.
    fn stream(n: usize, m: u64, seed: u64) -> Vec<i32> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x % m) as i32
            })
            .collect()
    }

    /// The maximal runs of consecutive points in one pixel column.
    fn runs(v: &[Pixel]) -> Vec<&[Pixel]> {
        v.chunk_by(|a, b| a.0 == b.0).collect()
    }

    #[test]
    fn column_extremes_keep_each_columns_ends_and_extremes_in_order() {
        // a noisy curve of 5000 points over 300 columns, some of them revisited
        let ys = stream(5000, 400, 2);
        let pts: Vec<Pixel> = (0..5000_i32)
            .map(|i| {
                let x = i * 300 / 5000 - i32::from(i % 97 < 3);
                (x, ys[i as usize] - 100)
            })
            .collect();
        let kept: Vec<Pixel> = column_extremes(&pts).iter().map(|&i| pts[i]).collect();
        assert!(
            kept.len() < pts.len() / 2,
            "{} of {}",
            kept.len(),
            pts.len()
        );
        let (before, after) = (runs(&pts), runs(&kept));
        assert_eq!(before.len(), after.len());
        for (a, b) in before.iter().zip(&after) {
            let ys = |r: &[Pixel]| r.iter().map(|p| p.1).collect::<Vec<_>>();
            assert_eq!((a[0], a[a.len() - 1]), (b[0], b[b.len() - 1]));
            assert_eq!(ys(a).iter().min(), ys(b).iter().min());
            assert_eq!(ys(a).iter().max(), ys(b).iter().max());
            assert!(b.len() <= 4 && b.len() <= a.len());
            // a run of several points keeps at least two: the segment that draws its column
            assert!(a.len() == 1 || b.len() >= 2);
            // in their order: b is a subsequence of a
            let mut it = a.iter();
            assert!(b.iter().all(|q| it.any(|p| p == q)), "{a:?} -> {b:?}");
        }
        assert!(column_extremes(&[]).is_empty());
        assert_eq!(column_extremes(&[(3, 4)]), [0]);
        assert_eq!(column_extremes(&[(3, 4), (3, 4)]), [0, 1]);
        // kept again, the points kept are all kept: the SVG, drawn from the PNG's points, draws
        // what the PNG drew
        assert_eq!(column_extremes(&kept), (0..kept.len()).collect::<Vec<_>>());
    }

    #[test]
    fn column_ends_keep_every_edge_between_columns() {
        let edges_across = |v: &[Pixel]| -> Vec<(Pixel, Pixel)> {
            let closing = [(v[v.len() - 1], v[0])];
            v.windows(2)
                .map(|w| (w[0], w[1]))
                .chain(closing)
                .filter(|(a, b)| a.0 != b.0)
                .collect()
        };
        // a band 400 pixels wide and 60 high: upper edge forward, lower edge back
        let n = 1500;
        let hi = stream(n, 30, 3);
        let lo = stream(n, 30, 4);
        let band: Vec<Pixel> = (0..n)
            .map(|i| (i as i32 * 400 / n as i32, 10 + hi[i]))
            .chain(
                (0..n)
                    .rev()
                    .map(|i| (i as i32 * 400 / n as i32, 40 + lo[i])),
            )
            .collect();
        let kept: Vec<Pixel> = column_ends(&band).iter().map(|&i| band[i]).collect();
        assert!(kept.len() < band.len() * 2 / 3, "{}", kept.len());
        assert_eq!(edges_across(&kept), edges_across(&band));
        // a polygon taller than wide is kept whole
        let tall: Vec<Pixel> = band.iter().map(|&(x, y)| (y, x)).collect();
        assert_eq!(column_ends(&tall), (0..tall.len()).collect::<Vec<_>>());
        assert_eq!(column_ends(&kept), (0..kept.len()).collect::<Vec<_>>());
    }

    /// A line to draw: its points, colour index and width.
    type TestLine<'a> = (&'a [(f64, f64)], usize, u32);

    /// How [`drawn`] draws.
    #[derive(Clone, Copy, PartialEq)]
    enum Way {
        /// As this module does.
        Ours,
        /// As plotters' own `LineSeries` and `Polygon`.
        Plotters,
        /// As plotters' own elements, a line wider than a pixel segment by segment
        /// ([`Segments`]).
        BySegment,
    }

    /// A polyline drawn as plotters' own line of each of its segments (every point, clamped
    /// onto the plotting area as plotters' elements are).
    struct Segments(Vec<(f64, f64)>, ShapeStyle);

    impl<'a> PointCollection<'a, (f64, f64)> for &'a Segments {
        type Point = &'a (f64, f64);
        type IntoIter = &'a [(f64, f64)];
        fn point_iter(self) -> &'a [(f64, f64)] {
            &self.0
        }
    }

    impl<DB: DrawingBackend> Drawable<DB> for Segments {
        fn draw<I: Iterator<Item = BackendCoord>>(
            &self,
            points: I,
            backend: &mut DB,
            _: (u32, u32),
        ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
            let pixels: Vec<Pixel> = points.collect();
            pixels
                .windows(2)
                .try_for_each(|w| backend.draw_line(w[0], w[1], &self.1))
        }
    }

    /// Draws `lines` and a band one of the [`Way`]s into a white RGB buffer, and gives the
    /// plotting area's frame.
    fn drawn(lines: &[TestLine], band: &[(f64, f64)], way: Way) -> (Vec<u8>, Frame) {
        let (w, h) = (420u32, 300u32);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        let frame;
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            // a y-range narrower than the data: points beyond it are clamped to the edge
            let mut chart = ChartBuilder::on(&root)
                .margin(8)
                .x_label_area_size(20)
                .y_label_area_size(30)
                .build_cartesian_2d(0.0..10.0, -1.2..1.2)
                .unwrap();
            frame = Frame::of(chart.plotting_area());
            let fill = colour(1).mix(0.16).filled();
            for &(pts, k, width) in lines {
                let style = colour(k).stroke_width(width);
                if way == Way::Ours {
                    let line = Outline::new(Cow::Borrowed(pts), Ink::Line(style), frame);
                    chart
                        .draw_series::<Unclamped, Outline<_>, _, _>(std::iter::once(&line))
                        .unwrap();
                } else if way == Way::BySegment && width > 1 {
                    let line = Segments(pts.to_vec(), style);
                    chart.draw_series(std::iter::once(line)).unwrap();
                } else {
                    chart
                        .draw_series(LineSeries::new(pts.to_vec(), style))
                        .unwrap();
                }
            }
            if !band.is_empty() && way == Way::Ours {
                let ink = Ink::Fill(fill.color.to_backend_color());
                let band = Outline::new(Cow::Borrowed(band), ink, frame);
                chart
                    .draw_series::<Unclamped, Outline<_>, _, _>(std::iter::once(&band))
                    .unwrap();
            } else if !band.is_empty() {
                chart
                    .draw_series(std::iter::once(Polygon::new(band.to_vec(), fill)))
                    .unwrap();
            }
            root.present().unwrap();
        }
        (buf, frame)
    }

    /// Pixels (indices) that differ between two drawings.
    fn differing(a: &[u8], b: &[u8]) -> Vec<usize> {
        (0..a.len() / 3)
            .filter(|k| a[k * 3..][..3] != b[k * 3..][..3])
            .collect()
    }

    /// 6000 points over 10 s of a sine of amplitude 0.6 with noise, `burst` times larger in
    /// the first `until` seconds.
    fn noisy(seed: u64, burst: f64, until: f64) -> Vec<(f64, f64)> {
        let noise = stream(6000, 1000, seed);
        (0..6000)
            .map(|i| {
                let x = i as f64 * 10.0 / 6000.0;
                let a = if x < until { burst } else { 0.2 };
                (
                    x,
                    (3.0 * x).sin() * 0.6 + a * (noise[i] as f64 / 1000.0 - 0.5),
                )
            })
            .collect()
    }

    /// The pixel diff: a noisy signal of 6000 points over 380 pixel columns as a 1-pixel line
    /// (beyond the y-range at its start), a 2-pixel line (inside it) and a band (beyond it),
    /// draws the same pixels with the points this module hands plotters as with all of them
    /// (the 2-pixel line segment by segment).
    #[test]
    fn fewer_points_draw_the_same_pixels() {
        let pts = noisy(5, 3.0, 0.5);
        // (away from the panel's sides too: half its width would be outside)
        let inside: Vec<(f64, f64)> = pts
            .iter()
            .filter(|p| (0.1..9.9).contains(&p.0))
            .map(|&(x, y)| (x, 0.4 * y + 0.2))
            .collect();
        assert!(inside.iter().all(|p| p.1.abs() < 1.1));
        let band: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(x, y)| (x, y + 0.3))
            .chain(pts.iter().rev().map(|&(x, y)| (x, y - 0.3)))
            .collect();
        let lines = [(pts.as_slice(), 0, 1), (inside.as_slice(), 2, 2)];
        let (theirs, _) = drawn(&lines, &band, Way::BySegment);
        let (ours, _) = drawn(&lines, &band, Way::Ours);
        let coloured = theirs.chunks(3).filter(|p| p != &[255, 255, 255]).count();
        assert!(coloured > 20_000, "{coloured}");
        let differ = differing(&theirs, &ours).len();
        assert_eq!(differ, 0, "{differ} of {} pixels differ", theirs.len() / 3);
    }

    /// Plotters' own 2-pixel line fills one outline of the whole path, pairing its edges, and
    /// leaves holes where a jagged line folds over itself: pixels that its own segments cover
    /// are left white. Drawn segment by segment (as this module does), none is.
    #[test]
    fn a_jagged_wide_line_has_no_holes() {
        // (away from the panel's sides: half its width there would be clipped)
        let pts: Vec<(f64, f64)> = noisy(9, 0.2, 0.0)
            .into_iter()
            .filter(|p| (0.1..9.9).contains(&p.0))
            .collect();
        let lines = [(pts.as_slice(), 0, 2)];
        let (whole, _) = drawn(&lines, &[], Way::Plotters);
        let (segments, _) = drawn(&lines, &[], Way::BySegment);
        let (ours, _) = drawn(&lines, &[], Way::Ours);
        let white = |b: &[u8], k: usize| b[k * 3..][..3] == [255, 255, 255];
        let holes = differing(&whole, &segments)
            .into_iter()
            .filter(|&k| white(&whole, k))
            .count();
        assert!(holes > 100, "{holes}");
        assert_eq!(differing(&ours, &segments).len(), 0);
    }

    /// A 2-pixel line whose first second swings far beyond the y-range paints no pixel
    /// outside the plotting area (plotters' own line, its points clamped onto the edge, mitres
    /// spikes out of it), reaches both edges where it leaves, and where the data stay in
    /// range is plotters' segments of those data to the pixel.
    #[test]
    fn wide_lines_beyond_the_range_stay_in_the_panel() {
        let outside = |buf: &[u8], f: &Frame| {
            buf.chunks(3)
                .enumerate()
                .filter(|&(k, p)| {
                    let at = ((k % 420) as i32, (k / 420) as i32);
                    p != [255, 255, 255] && f.beyond(at) != 0
                })
                .count()
        };
        for seed in [11, 12, 13] {
            let pts = noisy(seed, 8.0, 1.0);
            let lines = [(pts.as_slice(), 3, 2)];
            let (theirs, frame) = drawn(&lines, &[], Way::Plotters);
            let (ours, _) = drawn(&lines, &[], Way::Ours);
            assert!(
                outside(&theirs, &frame) > 50,
                "{}",
                outside(&theirs, &frame)
            );
            assert_eq!(outside(&ours, &frame), 0, "seed {seed}, {frame:?}");
            let row = |buf: &[u8], y: i32| {
                (frame.x0..=frame.x1)
                    .filter(|&x| buf[(y * 420 + x) as usize * 3..][..3] != [255, 255, 255])
                    .count()
            };
            assert!(row(&ours, frame.y0) > 0 && row(&ours, frame.y1) > 0);
            // from 1.3 s on the same pixels as plotters' segments from 1 s (in range from there)
            let tail: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= 1.0).collect();
            let (theirs, _) = drawn(&[(tail.as_slice(), 3, 2)], &[], Way::BySegment);
            let from = frame.x0 + (frame.x1 - frame.x0) * 13 / 100;
            let differ = differing(&theirs, &ours)
                .into_iter()
                .filter(|k| k % 420 >= from as usize)
                .count();
            assert_eq!(differ, 0, "seed {seed}");
        }
    }

    #[test]
    fn a_path_is_split_where_it_leaves_the_frame() {
        let f = Frame {
            x0: 10,
            y0: 10,
            x1: 20,
            y1: 20,
        };
        // in, out through the top, back in, across a corner region, and a pass straight
        // through with both ends outside
        let path = [
            (12, 12),
            (14, 0),
            (16, 14),
            (18, 16),
            (30, 16),
            (40, 40),
            (15, 0),
            (15, 30),
        ];
        assert_eq!(
            f.pieces(&path),
            [
                vec![(12, 12), (12, 10)],
                vec![(15, 10), (16, 14), (18, 16), (20, 16)],
                vec![(15, 10), (15, 20)],
            ]
        );
        assert!(f.pieces(&[(0, 0), (5, 30), (0, 40)]).is_empty());
        assert_eq!(f.pieces(&[(11, 11), (19, 19)]), [vec![(11, 11), (19, 19)]]);
        // the points kept: repeats and points beyond one side between neighbours beyond it go,
        // and the pieces of what is kept are the pieces of the whole
        let path = [
            (12, 12),
            (12, 12),
            (14, 0),
            (16, -5),
            (18, -3),
            (19, 5),
            (19, 15),
            (30, 15),
            (40, 16),
            (50, 50),
        ];
        let kept = wide_line_points(&path, &f);
        assert_eq!(kept, [0, 2, 5, 6, 7, 9]);
        let kept: Vec<Pixel> = kept.iter().map(|&i| path[i]).collect();
        assert_eq!(f.pieces(&kept), f.pieces(&path));
        assert_eq!(
            wide_line_points(&kept, &f),
            (0..kept.len()).collect::<Vec<_>>()
        );
    }

    /// The SVG is drawn from what the PNG's drawing kept (axis ranges, the points of lines and
    /// bands): drawn that way into a bitmap, it is the PNG to the pixel, from fewer points,
    /// also where a line leaves its panel.
    #[test]
    fn the_second_drawing_from_the_memo_is_the_first() {
        let noise = stream(8000, 1000, 7);
        let wobbly = |k: usize| -> Vec<(f64, f64)> {
            (0..8000)
                .map(|i| {
                    (
                        i as f64 * 1e-3,
                        (i as f64 * 3e-3).sin() + (noise[i] - 500 + k as i32) as f64 * 1e-3,
                    )
                })
                .collect()
        };
        let curve = |k: usize| Curve {
            label: format!("run {k}"),
            points: wobbly(k),
        };
        // its 2-pixel lines swing far beyond the y-range (set from 1 s) in the first second
        let swinging = |k: usize| Curve {
            label: format!("run {k}"),
            points: wobbly(k)
                .into_iter()
                .zip(&noise)
                .enumerate()
                .map(|(i, ((x, y), &n))| {
                    (
                        x,
                        y + f64::from(u8::from(i < 1000)) * (n - 500) as f64 * 1e-2,
                    )
                })
                .collect(),
        };
        let mut banded = Panel::new("(c) banded", "t (s)", "y", vec![swinging(0), swinging(1)]);
        banded.envelopes = (0..2)
            .map(|k| {
                wobbly(k)
                    .iter()
                    .map(|&(x, y)| (x, y - 0.2, y + 0.3))
                    .collect()
            })
            .collect();
        banded.y_from_x = Some(1.0);
        let mut dots = Panel::new("(d) dots", "t (s)", "y", vec![curve(2)]);
        dots.markers = true;
        dots.log_y = true;
        let fig = Figure {
            title: "Figure T-2. Memo".into(),
            view3d: Some(vec![helix(6000, 0.01)]),
            panels: vec![
                Panel::new("(b) lines", "t (s)", "y", vec![curve(0), curve(1)]),
                banded,
                dots,
            ],
            columns: 2,
            size: (900, 700),
        };
        register_fonts();
        let (first, memo) = rgb(&fig).unwrap();
        let mut again = vec![0u8; first.len()];
        let area = BitMapBackend::with_buffer(&mut again, fig.size).into_drawing_area();
        draw_figure(area, &fig, Pass::Again(&memo)).unwrap();
        let differ = first
            .chunks(3)
            .zip(again.chunks(3))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differ, 0, "{differ} pixels differ");
        let kept: usize = memo
            .panels
            .iter()
            .flat_map(|p| p.curves.iter().chain(&p.bands))
            .map(Vec::len)
            .sum();
        assert!(kept > 1000 && kept < 5 * 8000, "{kept}");
        assert!(memo.paths3d[0].len() < 6000, "{}", memo.paths3d[0].len());
    }

    #[test]
    fn a_3d_axis_asks_for_enough_labels_for_three_ticks() {
        use plotters::coord::ranged1d::Ranged;
        let ticks = |r: std::ops::Range<f64>, n: usize| {
            plotters::coord::types::RangedCoordf64::from(r)
                .key_points(n)
                .len()
        };
        // four asked over -41 to 48 tick 0 alone
        assert!(ticks(-41.0..48.0, 4) < 3);
        let n = labels_for(-41.0..48.0, 4);
        assert!(n > 4 && ticks(-41.0..48.0, n) >= 3, "{n}");
        // enough already: as asked
        assert_eq!(labels_for(-0.1..0.12, 4), 4);
        assert!(ticks(-0.1..0.12, 4) >= 3);
    }

    #[test]
    fn legend_entries_wrap_within_the_figure_width() {
        let e = |l: &str| LegendEntry {
            label: l.into(),
            colour: 0,
            dot: false,
        };
        let entries: Vec<LegendEntry> = (0..8)
            .map(|k| e(&format!("run {k}: m_m = 0.{k}m")))
            .collect();
        let one_row = legend_layout(&entries, 2000);
        assert!(one_row.iter().all(|&(_, r)| r == 0));
        assert!(one_row.windows(2).all(|w| w[1].0 > w[0].0));
        let wrapped = legend_layout(&entries, 600);
        assert!(wrapped.last().unwrap().1 >= 2, "{wrapped:?}");
        for (k, &(x, _)) in wrapped.iter().enumerate() {
            let w = 40 + 7 * entries[k].label.chars().count() as i32;
            assert!(x + w <= 600 - 12 || x == 12, "entry {k} at {x} overflows");
        }
    }

    /// A descending helix of `n` points, `step` rad apart: a 3-D path for the test figures.
    fn helix(n: usize, step: f64) -> Path3 {
        Path3 {
            label: "helix".into(),
            points: (0..n)
                .map(|i| {
                    let a = i as f64 * step;
                    (a.cos(), a.sin(), -0.05 * a)
                })
                .collect(),
        }
    }

    #[test]
    fn figure_files_are_valid_png_and_svg_with_the_title() {
        let dir = std::env::temp_dir().join(format!("samara-fig-test-{}", std::process::id()));
        let pts: Vec<(f64, f64)> = (0..200)
            .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
            .collect();
        let fig = Figure {
            title: "Figure T-1. A test figure".into(),
            view3d: Some(vec![helix(300, 0.1)]),
            panels: vec![Panel::new(
                "(b) sine",
                "time t (s)",
                "y (m)",
                vec![Curve {
                    label: "run 1".into(),
                    points: pts,
                }],
            )],
            columns: 2,
            size: (900, 400),
        };
        save(&dir, "fig-test", &fig).unwrap();
        let png = std::fs::read(dir.join("fig-test.png")).unwrap();
        assert!(png.len() > 5_000);
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg = std::fs::read_to_string(dir.join("fig-test.svg")).unwrap();
        assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
        assert!(svg.contains("Figure T-1. A test figure"));
        assert!(svg.contains("time t (s)"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
