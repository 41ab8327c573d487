//! Axis ranges: of a series of values, and of a panel over its data, heat map and circles.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::content::Panel;

pub(super) fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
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

/// The y-value a panel draws for `y` (its log10 on a log axis; `None`: not drawn).
pub(super) fn panel_y(p: &Panel, y: f64) -> Option<f64> {
    if p.log_y {
        (y > 0.0).then(|| y.log10())
    } else {
        Some(y)
    }
}

/// The axis ranges of a panel drawn in `area`: over its data, its heat map and circles, and
/// equal scales if asked.
pub(super) fn panel_range<DB: DrawingBackend>(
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
