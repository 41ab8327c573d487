//! What a figure contains: curves, 3-D paths, panels on a grid, and the thinning of a series
//! for drawing.

/// One curve: a label and its (x, y) points.
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// One 3-D path: a label and (x, y, z) points.
#[derive(Debug, Clone)]
pub struct Path3 {
    /// Legend text (the overhead panel carries the legend; the report's views use it).
    pub label: String,
    /// Points (x, y, z) in metres.
    pub points: Vec<(f64, f64, f64)>,
}

/// A panel: a title, axis labels with units, curves, and optional marker points.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Curves.
    pub curves: Vec<Curve>,
    /// Keep equal scales on both axes (overhead views).
    pub equal_aspect: bool,
    /// Circles to draw: (x, y, radius) in data units (obstacles).
    pub circles: Vec<(f64, f64, f64)>,
    /// Point clouds drawn as dots (landing scatter); cloud i takes colour i, the colour of
    /// the curves drawn for it (see `curves_per_colour`).
    pub scatter: Vec<Curve>,
    /// Curves drawn in one colour: curve i takes colour `i / curves_per_colour` (2: a
    /// vehicle's 50 % and 95 % ellipses in the colour of its landing points); 1 by default.
    pub curves_per_colour: usize,
    /// A density map drawn under everything: a grid of counts over a box.
    pub heatmap: Option<samara::footprint::Histogram2d>,
    /// Envelopes `(x, low, high)` drawn as faint bands; band i takes the colour of curve i.
    pub envelopes: Vec<Vec<(f64, f64, f64)>>,
    /// The y-range is set on the points with x at or after this (a start transient before it
    /// is drawn, clipped, but does not set the range).
    pub y_from_x: Option<f64>,
    /// A logarithmic y-axis (points with y <= 0 are not drawn).
    pub log_y: bool,
    /// Mark each point with a dot (a value per cycle).
    pub markers: bool,
}

impl Panel {
    /// A panel with curves and no extras.
    pub fn new(title: &str, x_label: &str, y_label: &str, curves: Vec<Curve>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            curves,
            equal_aspect: false,
            circles: vec![],
            scatter: vec![],
            curves_per_colour: 1,
            heatmap: None,
            envelopes: vec![],
            y_from_x: None,
            log_y: false,
            markers: false,
        }
    }
}

/// What a figure contains: an optional 3-D panel followed by 2-D panels on a grid.
pub struct Figure {
    /// Figure title (e.g. "Figure 4-2. Baseline case trajectory").
    pub title: String,
    /// Optional 3-D view drawn first.
    pub view3d: Option<Vec<Path3>>,
    /// 2-D panels.
    pub panels: Vec<Panel>,
    /// Grid columns.
    pub columns: usize,
    /// Pixel size.
    pub size: (u32, u32),
}

impl Figure {
    /// A figure of one 2-D panel, `size` pixels.
    pub fn single(title: impl Into<String>, panel: Panel, size: (u32, u32)) -> Self {
        Self {
            title: title.into(),
            view3d: None,
            panels: vec![panel],
            columns: 1,
            size,
        }
    }
}

/// Thins a series to at most `n` points for drawing.
pub fn thin<T: Copy>(v: &[T], n: usize) -> Vec<T> {
    if v.len() <= n {
        return v.to_vec();
    }
    let step = v.len().div_ceil(n);
    let mut out: Vec<T> = v.iter().step_by(step).copied().collect();
    out.push(*v.last().unwrap());
    out
}
