//! What the first drawing of a figure leaves for the second, and which of the two a drawing
//! is.

/// What the first drawing of a figure (the PNG) leaves for the second (the SVG, of the same
/// size and layout): each panel's axis ranges and the points of its lines and bands that were
/// drawn, so the second drawing neither scans nor maps the points the first one dropped.
#[derive(Default)]
pub(super) struct Memo {
    pub(super) panels: Vec<PanelMemo>,
    pub(super) paths3d: Vec<Vec<(f64, f64, f64)>>,
}

/// A panel's part of a [`Memo`].
#[derive(Default)]
pub(super) struct PanelMemo {
    pub(super) range: (f64, f64, f64, f64),
    pub(super) curves: Vec<Vec<(f64, f64)>>,
    pub(super) bands: Vec<Vec<(f64, f64)>>,
}

/// A drawing of a figure: the first, which fills the memo, or one after it, which reads it.
pub(super) enum Pass<'a, T> {
    First(&'a mut T),
    Again(&'a T),
}
