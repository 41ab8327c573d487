//! The thesis's statements as values, each with the thesis's words, samara's number, the
//! criterion with its tolerance and window, and a verdict. [`claims`] computes them all from
//! the runs; it does no I/O. Every `thesis_says` is quoted verbatim from the thesis text
//! (fragments joined by " ... "), with the section it comes from in `source`.

mod baseline;
mod cases;
mod chapter5;
mod measure;

use super::published;
use super::studies::BaselineAnalysis;
use super::Run;
use crate::analysis;
use crate::column::{Column, MissingColumn};
use crate::trajectory::Trajectory;

/// How samara's number compares with the thesis's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Within the claim's criterion.
    Agrees,
    /// Outside the claim's criterion.
    Disagrees,
    /// The thesis states it without a number or criterion to test against.
    NotQuantified,
    /// Agrees by construction: the built-in planform was scaled to match this value. Not an
    /// agreement; the claims with [`Claim::rests_on_calibration`] depend on it.
    Calibration,
    /// The thesis contradicts itself here; samara's value is set against both statements.
    ThesisInconsistent,
}

/// One statement of the thesis and samara's verdict on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable id, e.g. "phi-table-4-5-t3.4467".
    pub id: &'static str,
    /// What is claimed, in samara's words.
    pub statement: String,
    /// The thesis's words, verbatim (fragments joined by " ... "), or the number it prints.
    pub thesis_says: String,
    /// Where: section, figure or table.
    pub source: &'static str,
    /// samara's number, in `unit`.
    pub samara_value: Option<f64>,
    /// Unit of `samara_value`, `target` and `tolerance`.
    pub unit: &'static str,
    /// samara's result as text.
    pub samara_text: String,
    /// The criterion the verdict applies, in words.
    pub criterion: String,
    /// The thesis's number the criterion compares with, in `unit` (None: no number).
    pub target: Option<f64>,
    /// The allowed distance from `target` (or the bound of the criterion), in `unit`
    /// (None: no tolerance applies).
    pub tolerance: Option<f64>,
    /// The runs and the time window samara's value is measured over.
    pub window: String,
    /// Whether the verdict depends on the planform calibration (the absolute numbers of the
    /// calibrated built-in planform; see the calibration row).
    pub rests_on_calibration: bool,
    /// Context for a reader (may be empty).
    pub note: String,
    /// The verdict.
    pub verdict: Verdict,
}

impl Claim {
    pub(super) fn new(
        id: &'static str,
        source: &'static str,
        statement: &str,
        quote: &str,
    ) -> Self {
        Claim {
            id,
            statement: statement.into(),
            thesis_says: quote.into(),
            source,
            samara_value: None,
            unit: "",
            samara_text: String::new(),
            criterion: "none (no number published)".into(),
            target: None,
            tolerance: None,
            window: String::new(),
            rests_on_calibration: false,
            note: String::new(),
            verdict: Verdict::NotQuantified,
        }
    }

    pub(super) fn value(mut self, v: f64, unit: &'static str, text: String) -> Self {
        self.samara_value = Some(v);
        self.unit = unit;
        self.samara_text = text;
        self
    }

    pub(super) fn window(mut self, w: &str) -> Self {
        self.window = w.into();
        self
    }

    /// The criterion in words, its target and tolerance, and whether samara meets it.
    pub(super) fn test(
        mut self,
        criterion: String,
        target: Option<f64>,
        tolerance: Option<f64>,
        agrees: bool,
    ) -> Self {
        self.criterion = criterion;
        self.target = target;
        self.tolerance = tolerance;
        self.verdict = if agrees {
            Verdict::Agrees
        } else {
            Verdict::Disagrees
        };
        self
    }

    /// |value - target| < tolerance (criterion "within TOLERANCE of TARGET").
    pub(super) fn near(self, target: f64, tolerance: f64) -> Self {
        let v = self.samara_value.unwrap_or(f64::NAN);
        let unit = self.unit;
        self.test(
            format!("within {tolerance} {unit} of {target} {unit}"),
            Some(target),
            Some(tolerance),
            (v - target).abs() < tolerance,
        )
    }

    pub(super) fn note(mut self, n: &str) -> Self {
        self.note = n.into();
        self
    }

    pub(super) fn calibrated(mut self) -> Self {
        self.rests_on_calibration = true;
        self
    }
}

/// The runs the claims are computed from; every one is a run `samara reproduce` makes anyway.
#[derive(Debug, Clone, Copy)]
pub struct ClaimInputs<'a> {
    /// The baseline held 60 s ([`super::studies::baseline_60s`]).
    pub baseline_60s: &'a Run,
    /// Its analysis ([`super::studies::analyse_baseline`]).
    pub baseline: &'a BaselineAnalysis,
    /// The reduced-order model ([`super::studies::reduced_model`]).
    pub reduced: &'a Run,
    /// The baseline's mass sweep ([`super::studies::baseline_mass_sweep`]).
    pub baseline_mass_sweep: &'a [Run],
    /// Each case's mass sweep ([`super::studies::case_mass_sweep`]), cases 1 to 4.
    pub case_mass_sweeps: [&'a [Run]; 4],
    /// Case 4's T_phi sweep ([`super::studies::case_tphi_sweep`]).
    pub case4_tphi_sweep: &'a [Run],
    /// Case 4's T_P sweep ([`super::studies::case_tp_sweep`]).
    pub case4_tp_sweep: &'a [Run],
    /// Case 2 held six times longer (the first run of [`super::studies::chapter5`]).
    pub case2_long: &'a Run,
}

/// Net horizontal displacement of a run (m), 0 if it has no samples.
///
/// # Errors
/// A run of a formulation without lateral motion (the reduced model).
pub fn horizontal(r: &Run) -> Result<f64, MissingColumn> {
    Ok(measure::direction(r)?.0)
}

/// Net horizontal displacement over altitude lost (NaN if no altitude was lost).
///
/// # Errors
/// A run of a formulation without lateral motion (the reduced model).
pub fn glide(r: &Run) -> Result<f64, MissingColumn> {
    let t = r.trajectory();
    Ok(analysis::glide_ratio(
        t.column(Column::X)?,
        t.column(Column::Y)?,
        t.column(Column::Z)?,
    )
    .unwrap_or(f64::NAN))
}

/// Mean radius (m) of the per-revolution ripple of Q's horizontal path over `from <= t`: the
/// distance of (x, y) from its moving average over one revolution `t_phi` (s). If Q circles
/// the centre of mass C at the offset rho_x, it is rho_x cos(theta).
///
/// # Errors
/// A trajectory without lateral motion (the reduced model).
pub fn ripple_radius(tr: &Trajectory, t_phi: f64, from: f64) -> Result<f64, MissingColumn> {
    let (t, x, y) = (
        tr.column(Column::T)?,
        tr.column(Column::X)?,
        tr.column(Column::Y)?,
    );
    let sx = analysis::moving_average(t, x, t_phi);
    let sy = analysis::moving_average(t, y, t_phi);
    let (i0, i1) = (t.partition_point(|&s| s < from), t.len());
    Ok((i0..i1)
        .map(|i| (x[i] - sx[i]).hypot(y[i] - sy[i]))
        .sum::<f64>()
        / (i1 - i0).max(1) as f64)
}

/// Case 2's "lightest moving mass that still achieves the optimal displacement": the lightest
/// fraction whose displacement is within this share of the largest.
pub const CASE2_NEAR_OPTIMAL: f64 = 0.1;

/// Why samara's Case 4 sizing disagrees, from the experiment in `docs/model.md` ("Case 4
/// sizing: why samara disagrees").
pub const CASE4_SIZING_CAUSE: &str = "samara reads 'optimal displacement' as the largest net displacement at 20 s. Why it grows with the moving mass, by experiment (docs/model.md, 'Case 4 sizing: why samara disagrees'): at Table 4-9's fixed stroke the forcing m_m R_ub grows with m_m (holding m_m R_ub fixed flattens the sweep to 42.8-47.7 m); planform scale and shape, the singularity guard, tolerance and trigger time leave the best at 0.8m; the printed atan flattens it (45-50 m) and slows the fall; only the rigid-body formulation reshapes the curve";

/// Every statement of the thesis that samara checks, in report order.
///
/// # Errors
/// Runs of a formulation that lacks a column a claim reads (the inputs must be the 6-DoF
/// thesis runs of [`super::studies`]).
pub fn claims(inp: &ClaimInputs) -> Result<Vec<Claim>, MissingColumn> {
    let mut out = Vec::new();
    baseline::verification(inp, &mut out)?;
    baseline::baseline(inp, &mut out)?;
    for p in published::phi_values() {
        out.push(baseline::phi_claim(inp.baseline_60s.trajectory(), p)?);
    }
    if let Some(first) = out.iter_mut().find(|c| c.id == published::TABLE_4_5[0].id) {
        first.verdict = Verdict::Calibration;
        first.criterion = "none: made to match".into();
        first.rests_on_calibration = false;
        first.note = "calibration, not a test: the built-in planform is a stand-in shape scaled by one factor (0.64616) so that the baseline gives this value; every claim marked as resting on the calibration (the other phi rows, T_P, trajectory speed, falls, coning ripple, Case 4's speed and distance) is a prediction of the model with that one factor".into();
    }
    cases::cases(inp, &mut out)?;
    chapter5::chapter5(inp, &mut out)?;
    Ok(out)
}
