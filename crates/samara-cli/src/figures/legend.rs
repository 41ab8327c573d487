//! The legend: its entries, their layout in rows, and its strip under the title.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::backend::AnyErr;
use super::content::Figure;
use super::style::colour;

/// One legend entry: text, colour index, and whether it is a dot (a point cloud) or a line.
pub(super) struct LegendEntry {
    pub(super) label: String,
    pub(super) colour: usize,
    pub(super) dot: bool,
}

/// The legend of a figure: the labelled curves and clouds of its first labelled panel (the
/// panels of a figure share their runs), or nothing.
pub(super) fn legend_entries(fig: &Figure) -> Vec<LegendEntry> {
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

pub(super) const LEGEND_ROW: i32 = 20;

/// Lays legend entries out in rows across `width` pixels: `(x, row)` of each.
pub(super) fn legend_layout(entries: &[LegendEntry], width: i32) -> Vec<(i32, i32)> {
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
pub(super) fn draw_legend<DB: DrawingBackend>(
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
