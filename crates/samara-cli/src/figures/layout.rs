//! A figure's layout: title, legend strip, the 3-D view and the 2-D panels on a grid.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::backend::{AnyErr, FramedPath};
use super::content::Figure;
use super::legend::{draw_legend, legend_entries, legend_layout, LEGEND_ROW};
use super::memo::{Memo, PanelMemo, Pass};
use super::panel::draw_panel;
use super::view3d::draw_3d;

pub(super) fn draw_figure<DB: FramedPath>(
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
