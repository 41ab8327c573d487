//! A 2-D panel: axes and mesh, heat map, bands, clouds, curves and circles.

use std::borrow::Cow;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{panel_range, panel_y};
use super::backend::{AnyErr, FramedPath};
use super::content::Panel;
use super::frame::Frame;
use super::memo::{PanelMemo, Pass};
use super::outline::{Ink, Outline, Unclamped};
use super::style::colour;
use super::ticks::{decade_tick, log_tick, tick, whole_decades};

pub(super) fn draw_panel<DB: FramedPath>(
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
