//! The lines and bands handed to plotters: only the points that change the drawing, wide
//! lines as their pieces inside the frame.

use std::borrow::Cow;
use std::cell::RefCell;

use plotters::coord::CoordTranslate;
use plotters::drawing::Rect;
use plotters::element::{CoordMapper, Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};

use super::backend::FramedPath;
use super::frame::Frame;
use super::pixels::{column_ends, column_extremes, Pixel};

/// Maps a point to its pixel unclamped (plotters' `BackendCoordOnly` clamps it onto the
/// plotting area, which a line wider than a pixel cannot be drawn through: see [`Outline`]).
pub(super) struct Unclamped;

impl CoordMapper for Unclamped {
    type Output = BackendCoord;
    fn map<CT: CoordTranslate>(coord: &CT, from: &CT::From, _: &Rect) -> BackendCoord {
        coord.translate(from)
    }
}

/// How an [`Outline`] is drawn.
#[derive(Clone, Copy)]
pub(super) enum Ink {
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
pub(super) struct Outline<'a, C: Clone> {
    points: Cow<'a, [C]>,
    ink: Ink,
    frame: Frame,
    kept: RefCell<Vec<usize>>,
}

impl<'a, C: Clone> Outline<'a, C> {
    pub(super) fn new(points: Cow<'a, [C]>, ink: Ink, frame: Frame) -> Self {
        Self {
            points,
            ink,
            frame,
            kept: RefCell::new(Vec::new()),
        }
    }

    /// The points drawn (none before it is drawn).
    pub(super) fn drawn(self) -> Vec<C> {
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
pub(super) fn wide_line_points(pixels: &[Pixel], frame: &Frame) -> Vec<usize> {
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
