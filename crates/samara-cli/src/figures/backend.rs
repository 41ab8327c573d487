//! Backends that draw a line wider than a pixel without painting outside its frame: the
//! bitmap segment by segment, clipped pixel by pixel; the SVG as a path.

use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};

use super::frame::Frame;
use super::pixels::Pixel;

/// The error of a drawing: plotters' errors, boxed.
pub(super) type AnyErr = Box<dyn std::error::Error>;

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
pub(super) trait FramedPath: DrawingBackend {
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
