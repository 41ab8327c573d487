//! The 3-D view: a projected chart of the paths, with axis titles beside its tick labels.

use std::borrow::Cow;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::range;
use super::backend::{AnyErr, FramedPath};
use super::content::Path3;
use super::frame::Frame;
use super::memo::Pass;
use super::outline::{Ink, Outline, Unclamped};
use super::style::colour;
use super::ticks::tick;

/// How many labels to ask of plotters for an axis over `range`: `n`, or more if plotters would
/// then tick fewer than three values (over -41 to 48 with 4 asked it ticks 0 alone, steps of
/// 20 giving 5).
pub(super) fn labels_for(range: std::ops::Range<f64>, n: usize) -> usize {
    use plotters::coord::ranged1d::Ranged;
    let axis = plotters::coord::types::RangedCoordf64::from(range);
    (n..=3 * n)
        .find(|&k| axis.key_points(k).len() >= 3)
        .unwrap_or(n)
}

pub(super) fn draw_3d<DB: FramedPath>(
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
