//! The points that draw a line's or a band's pixels: plotters maps every point to a whole
//! pixel, so of each pixel column only a few points change the drawing.

/// A pixel of the drawing backend (plotters rounds every point to one before drawing).
pub(super) type Pixel = (i32, i32);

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
