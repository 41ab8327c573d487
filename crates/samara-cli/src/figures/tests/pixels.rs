//! Pixel diffs: lines and bands drawn from the points this module keeps against plotters' own
//! drawing of all of them.

use std::borrow::Cow;

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::stream;
use crate::figures::frame::Frame;
use crate::figures::outline::{Ink, Outline, Unclamped};
use crate::figures::pixels::Pixel;
use crate::figures::style::colour;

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
