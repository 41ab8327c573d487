//! A plotting area's frame of pixels, and the clipping of segments and paths to it.

use plotters::coord::CoordTranslate;
use plotters::prelude::*;

use super::pixels::Pixel;

/// The pixels of a plotting area, both edges included (plotters clamps a point beyond them
/// onto them).
#[derive(Clone, Copy, Debug)]
pub(super) struct Frame {
    pub(super) x0: i32,
    pub(super) y0: i32,
    pub(super) x1: i32,
    pub(super) y1: i32,
}

impl Frame {
    pub(super) fn of<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>) -> Self {
        let (x, y) = area.get_pixel_range();
        Self {
            x0: x.start,
            y0: y.start,
            x1: x.end,
            y1: y.end,
        }
    }

    /// `p` moved onto the frame, as plotters draws a point beyond it.
    pub(super) fn clamp(&self, p: Pixel) -> Pixel {
        (p.0.clamp(self.x0, self.x1), p.1.clamp(self.y0, self.y1))
    }

    /// The sides of the frame `p` lies beyond, one bit each (0: inside).
    pub(super) fn beyond(&self, p: Pixel) -> u8 {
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
    pub(super) fn pieces(&self, path: &[Pixel]) -> Vec<Vec<Pixel>> {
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
