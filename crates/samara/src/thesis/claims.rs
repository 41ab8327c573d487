//! The thesis's statements as values, each with the thesis's words, samara's number, the
//! criterion with its tolerance and window, and a verdict. [`claims`] computes them all from
//! the runs; it does no I/O. Every `thesis_says` is quoted verbatim from the thesis text
//! (fragments joined by " ... "), with the section it comes from in `source`.

use std::f64::consts::TAU;

use crate::actuator::MovingMassProfile;
use crate::analysis;
use crate::trajectory::Trajectory;

use super::published::{self, PhiAtTrigger};
use super::studies::{chosen_run, trigger_phases, BaselineAnalysis, CASES};
use super::Run;
use crate::column::{Column, MissingColumn};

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
    fn new(id: &'static str, source: &'static str, statement: &str, quote: &str) -> Self {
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

    fn value(mut self, v: f64, unit: &'static str, text: String) -> Self {
        self.samara_value = Some(v);
        self.unit = unit;
        self.samara_text = text;
        self
    }

    fn window(mut self, w: &str) -> Self {
        self.window = w.into();
        self
    }

    /// The criterion in words, its target and tolerance, and whether samara meets it.
    fn test(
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

    /// |value - target| < tolerance.
    fn near(self, target: f64, tolerance: f64) -> Self {
        let v = self.samara_value.unwrap_or(f64::NAN);
        let unit = self.unit;
        self.test(
            format!("|samara - {target} {unit}| < {tolerance} {unit}"),
            Some(target),
            Some(tolerance),
            (v - target).abs() < tolerance,
        )
    }

    fn note(mut self, n: &str) -> Self {
        self.note = n.into();
        self
    }

    fn calibrated(mut self) -> Self {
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
    Ok(direction(r)?.0)
}

/// Net horizontal displacement (m) and its direction (rad from +x towards +y).
fn direction(r: &Run) -> Result<(f64, f64), MissingColumn> {
    let t = r.trajectory();
    Ok(
        analysis::lateral_displacement(t.column(Column::X)?, t.column(Column::Y)?)
            .unwrap_or((0.0, 0.0)),
    )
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

/// Altitude lost by time `at` (m).
fn fall_at(tr: &Trajectory, at: f64) -> Result<f64, MissingColumn> {
    Ok(-analysis::value_at(tr.column(Column::T)?, tr.column(Column::Z)?, at).unwrap_or(f64::NAN))
}

/// Peak-to-peak of `y` over `from <= t < to`.
fn peak_to_peak(t: &[f64], y: &[f64], from: f64, to: f64) -> f64 {
    let (i0, i1) = (
        t.partition_point(|&s| s < from),
        t.partition_point(|&s| s < to),
    );
    let (lo, hi) = y[i0..i1]
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    hi - lo
}

/// Horizontal velocity smoothed over `window` seconds: (t, vx, vy).
fn smooth_velocity(
    tr: &Trajectory,
    window: f64,
) -> Result<(&[f64], Vec<f64>, Vec<f64>), MissingColumn> {
    let t = tr.column(Column::T)?;
    Ok((
        t,
        analysis::moving_average(t, tr.column(Column::Vx)?, window),
        analysis::moving_average(t, tr.column(Column::Vy)?, window),
    ))
}

/// Smoothed horizontal speed (m/s) at `at`.
fn lateral_speed_at(t: &[f64], vx: &[f64], vy: &[f64], at: f64) -> f64 {
    let i = t
        .partition_point(|&s| s < at)
        .min(t.len().saturating_sub(1));
    vx[i].hypot(vy[i])
}

/// Straightness of the horizontal path over `from <= t`: net distance over path length of the
/// position smoothed over `window` seconds (1 = a straight line).
fn straightness(tr: &Trajectory, window: f64, from: f64) -> Result<f64, MissingColumn> {
    let t = tr.column(Column::T)?;
    let x = analysis::moving_average(t, tr.column(Column::X)?, window);
    let y = analysis::moving_average(t, tr.column(Column::Y)?, window);
    let i0 = t.partition_point(|&s| s < from);
    let n = t.len();
    if n < i0 + 2 {
        return Ok(f64::NAN);
    }
    let path: f64 = (i0..n - 1)
        .map(|i| (x[i + 1] - x[i]).hypot(y[i + 1] - y[i]))
        .sum();
    Ok((x[n - 1] - x[i0]).hypot(y[n - 1] - y[i0]) / path)
}

/// Spearman rank correlation of two equally long samples without ties.
fn rank_correlation(a: &[f64], b: &[f64]) -> f64 {
    let ranks = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        for (rank, i) in idx.into_iter().enumerate() {
            r[i] = rank as f64;
        }
        r
    };
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let d2: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - y).powi(2)).sum();
    1.0 - 6.0 * d2 / (n * (n * n - 1.0))
}

/// An angle wrapped to (-180, 180] degrees.
fn wrap_deg(a: f64) -> f64 {
    let w = (a + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 {
        180.0
    } else {
        w
    }
}

fn fractions(runs: &[Run]) -> Vec<f64> {
    runs.iter()
        .map(|r| r.scenario.vehicle.moving_mass_fraction)
        .collect()
}

fn round2(v: &[f64]) -> Vec<f64> {
    v.iter().map(|v| (v * 100.0).round() / 100.0).collect()
}

fn phi_claim(tr: &Trajectory, p: &PhiAtTrigger) -> Result<Claim, MissingColumn> {
    let v = analysis::value_at(tr.column(Column::T)?, tr.column(Column::Phi)?, p.t1_s)
        .map_or(f64::NAN, |v| v / TAU);
    let source = if p.t1_s == published::TABLE_4_6[0].t1_s {
        "Tables 4-5 and 4-6"
    } else if p.table == "4-5" {
        "Table 4-5"
    } else {
        "Table 4-6"
    };
    Ok(Claim::new(
        p.id,
        source,
        &format!("phi at t1 = {} s of the baseline", p.t1_s),
        &format!("{} rev", p.phi_rev),
    )
    .value(v, "rev", format!("{v:.5} rev ({:+.5})", v - p.phi_rev))
    .window(&format!("baseline, t = {} s", p.t1_s))
    .near(p.phi_rev, 0.01)
    .calibrated())
}

/// The thesis's words on each case's choice of mass, and its criterion (sections 4.3.x.1).
const MASS_CHOICE: [(&str, &str, &str); 4] = [
    (
        "case1-mass-split",
        "section 4.3.1.1, Figure 4-10",
        "Run 3 shows the optimal displacement of the samara from its initial position, where the curlicue launches the samara back in the same direction it was previously going. As such, m_m = 0.6m and m_s = 0.25m are used for the subsequent Case 1 assessments.",
    ),
    (
        "case2-mass-split",
        "section 4.3.2.1, Figure 4-19",
        "Selecting the run that has the lightest moving mass that still achieves the optimal displacement objective, m_m = 0.4m and m_s = 0.45m are used for the subsequent Case 2 assessments.",
    ),
    (
        "case3-mass-split",
        "section 4.3.3.1, Figure 4-28",
        "Since none of the runs meet the goal of terminating the flight, the run that optimizes displacement was used. Thus, m_m = 0.8m and m_s = 0.05m are used for the subsequent Case 3 assessments.",
    ),
    (
        "case4-mass-split",
        "section 4.3.4.1, Figure 4-37",
        "Run 5 shows the optimal displacement of the samara from its initial position. As such, m_m = 0.4m and m_s = 0.45m are used for the subsequent Case 4 assessments.",
    ),
];

/// Case 2's "lightest moving mass that still achieves the optimal displacement": the lightest
/// fraction whose displacement is within this share of the largest.
pub const CASE2_NEAR_OPTIMAL: f64 = 0.1;

/// The fraction samara picks by the thesis's criterion for case `index` (0-3): the largest
/// 20-s displacement (cases 1, 3, 4), or the lightest within [`CASE2_NEAR_OPTIMAL`] of it
/// (case 2).
fn pick(index: usize, fracs: &[f64], disp: &[f64]) -> f64 {
    let best = disp.iter().copied().fold(f64::MIN, f64::max);
    let candidates = fracs.iter().zip(disp).filter(|(_, d)| {
        if index == 1 {
            **d >= (1.0 - CASE2_NEAR_OPTIMAL) * best
        } else {
            **d == best
        }
    });
    candidates
        .map(|(f, _)| *f)
        .fold(f64::NAN, |a: f64, f| if a.is_nan() { f } else { a.min(f) })
}

/// Phase boundaries of the Case 3 profile: (mass at R_ub, ramp-down start, mass at R_final).
fn case3_phases(r: &Run) -> Option<(f64, f64, f64, f64)> {
    match r.scenario.actuator {
        MovingMassProfile::Case3 {
            t1_s,
            ramp_up_s,
            ramp_down_s,
            t2_after_t1_s,
            ..
        } => Some((
            t1_s,
            t1_s + ramp_up_s,
            t1_s + t2_after_t1_s,
            t1_s + t2_after_t1_s + ramp_down_s,
        )),
        _ => None,
    }
}

/// Every statement of the thesis that samara checks, in report order.
///
/// # Errors
/// Runs of a formulation that lacks a column a claim reads (the inputs must be the 6-DoF
/// thesis runs of [`super::studies`]).
pub fn claims(inp: &ClaimInputs) -> Result<Vec<Claim>, MissingColumn> {
    let mut out = Vec::new();
    verification(inp, &mut out)?;
    baseline(inp, &mut out)?;
    for p in published::phi_values() {
        out.push(phi_claim(inp.baseline_60s.trajectory(), p)?);
    }
    if let Some(first) = out.iter_mut().find(|c| c.id == published::TABLE_4_5[0].id) {
        first.verdict = Verdict::Calibration;
        first.criterion = "none: made to match".into();
        first.rests_on_calibration = false;
        first.note = "calibration, not a test: the built-in planform is a stand-in shape scaled by one factor (0.64616) so that the baseline gives this value; every claim marked as resting on the calibration (the other phi rows, T_P, trajectory speed, falls, coning ripple, Case 4's speed and distance) is a prediction of the model with that one factor".into();
    }
    cases(inp, &mut out)?;
    chapter5(inp, &mut out)?;
    Ok(out)
}

/// Section 4.1, Figure 4-1: the first 20 s of the 6-DoF model against the reduced model.
fn verification(inp: &ClaimInputs, out: &mut Vec<Claim>) -> Result<(), MissingColumn> {
    let rs = inp.reduced.run.summary();
    let b_sum = inp
        .baseline_60s
        .first_seconds("6-DoF thesis model", 20.0)
        .run
        .summary();
    let rate = b_sum.mean_rotation_rate_rev_s.unwrap_or(f64::NAN);
    let rate_r = rs.mean_rotation_rate_rev_s.unwrap_or(f64::NAN);
    out.push(
        Claim::new(
            "verification-rotation-rate",
            "section 4.1, Figure 4-1c",
            "The 6-DoF model complements the reduced-order model (rotation rate)",
            "Generally, the outputs from the model presented in this paper complement the reduced order model as well as the empirical data.",
        )
        .value(
            rate,
            "rev/s",
            format!(
                "{rate:.2} rev/s (6-DoF) vs {rate_r:.2} rev/s (reduced), {:+.1} %",
                100.0 * (rate / rate_r - 1.0)
            ),
        )
        .window("mean over 10-20 s of each model")
        .note("a comparison of shapes; the thesis gives no number"),
    );
    let coning = b_sum.mean_coning_angle_deg.unwrap_or(f64::NAN);
    let coning_r = rs.mean_coning_angle_deg.unwrap_or(f64::NAN);
    out.push(
        Claim::new(
            "verification-coning-norberg",
            "section 4.1, Figure 4-1a",
            "The 6-DoF coning angle deviates a little from Norberg's measured value, which the reduced model achieves",
            "A small deviation in the coning angle exists between what was generated by the simulation and what was observed by Norberg. Seeing that the McConnell and Das reduced order model achieved the expected coning angle, the error is likely inherent to the extended model presented in this report.",
        )
        .value(
            coning - coning_r,
            "deg",
            format!(
                "6-DoF {coning:.2} deg vs reduced {coning_r:.2} deg: deviation {:+.2} deg",
                coning - coning_r
            ),
        )
        .window("mean over 10-20 s of each model")
        .note("Norberg's single measured value appears only in Figure 4-1a, not in the text; the thesis says the reduced model achieves it, so samara measures the deviation against its reduced model. That model uses I_yy of eq 3-3 with m_m = 0 (erratum 10), not McConnell & Das's tuned value, so it stands in for Norberg only as far as it reproduces their model; 'small' is not quantified"),
    );
    let bt = inp.baseline_60s.trajectory();
    let t = bt.column(Column::T)?;
    let theta_deg: Vec<f64> = bt
        .column(Column::Theta)?
        .iter()
        .map(|v| v.to_degrees())
        .collect();
    let (early, late) = (
        peak_to_peak(t, &theta_deg, 2.0, 5.0),
        peak_to_peak(t, &theta_deg, 15.0, 20.0),
    );
    out.push(
        Claim::new(
            "coning-ripple",
            "section 4.1, Figure 4-1a",
            "Peak-to-peak ripple of the coning angle in steady descent",
            "The numerical study in [53] specifically looks at the temporal behavior of the coning angle in steady state descent, which shows agreement with the peak-to-peak amplitude of the perturbations being roughly 4 degrees.",
        )
        .value(late, "deg", format!("{late:.2} deg (15-20 s); {early:.2} deg (2-5 s)"))
        .window("baseline, 15-20 s (steady descent; the thesis names no interval)")
        .near(published::CONING_RIPPLE_DEG, 1.5)
        .calibrated()
        .note("the ripple rides on the precession and decays with it (Figure 4-4a): about 4 deg just after the start transient, under 2 deg in steady descent, which the thesis's sentence is about"),
    );
    Ok(())
}

/// Sections 4.2 to 4.2.2: the baseline's precession, speed and mass sweep.
fn baseline(inp: &ClaimInputs, out: &mut Vec<Claim>) -> Result<(), MissingColumn> {
    let bt = inp.baseline_60s.trajectory();
    let base = inp.baseline;
    let t = bt.column(Column::T)?;
    let (x, y) = (bt.column(Column::X)?, bt.column(Column::Y)?);

    let radius =
        |from, to| analysis::precession_radius(t, x, y, base.t_phi, from, to).unwrap_or(f64::NAN);
    let (r0, r1) = (radius(0.0, 10.0), radius(50.0, 60.0));
    out.push(
        Claim::new(
            "precession-converges",
            "section 4.2, Figure 4-2",
            "The precession cycle converges over time",
            "First, there exists a macroscopic tornado-like precession cycle that appears to converge over time.",
        )
        .value(
            r1 / r0,
            "x",
            format!("precession radius {:.3} m (0-10 s) -> {:.3} m (50-60 s), ratio {:.2}", r0, r1, r1 / r0),
        )
        .window("baseline, 0-10 s against 50-60 s")
        .test(
            "radius over 50-60 s below half the radius over 0-10 s".into(),
            None,
            Some(0.5),
            r1 / r0 < 0.5,
        ),
    );

    // The per-revolution ripple of Q's path against the offset of Q from C.
    // eq C-1 with s = 0
    let rho_x = inp.baseline_60s.scenario.vehicle.centre_of_mass(0.0, 0.0).0;
    let theta = analysis::window_mean(t, bt.column(Column::Theta)?, 50.0, 60.0).unwrap_or(0.0);
    let sx = analysis::moving_average(t, x, base.t_phi);
    let sy = analysis::moving_average(t, y, base.t_phi);
    let (i0, i1) = (t.partition_point(|&s| s < 50.0), t.len());
    let ripple = (i0..i1)
        .map(|i| (x[i] - sx[i]).hypot(y[i] - sy[i]))
        .sum::<f64>()
        / (i1 - i0).max(1) as f64;
    let expected = rho_x * theta.cos();
    out.push(
        Claim::new(
            "q-c-ripple",
            "section 4.2, Figure 4-2",
            "The small ripple of the trajectory comes from the offset of the seed centre Q from the centre of mass C",
            "In terms of the other notable characteristic, small ripples in the trajectory are evident. ... Because there is a displacement between the seed center of mass and the overall samara center of mass (which serves as the axis of rotation), this small ripple is reasonable behavior.",
        )
        .value(
            ripple / expected,
            "x",
            format!(
                "ripple radius of Q about its revolution-averaged path {:.2} mm; Q-C offset rho_x cos(theta) = {:.2} mm; ratio {:.2}",
                ripple * 1e3,
                expected * 1e3,
                ripple / expected
            ),
        )
        .window("baseline, 50-60 s")
        .test(
            "ripple radius within a factor 2 of rho_x cos(theta) (ratio 0.5-2)".into(),
            Some(1.0),
            None,
            (0.5..=2.0).contains(&(ripple / expected)),
        )
        .note("if Q circled a C that moves straight, its path would ripple with radius rho_x cos(theta) once per revolution; the thesis's model applies Newton's law at Q (erratum 2), so the ripple it computes comes from the loads that rotate with the wing, not from this geometry"),
    );

    let tp = base.t_p;
    out.push(
        Claim::new(
            "precession-period",
            "section 4.3.1.3, Table 4-6",
            "Precession period T_P (four quarter steps of 0.589 s)",
            "Trigger times staggered by approximately a quarter of a precession cycle per run.",
        )
        .value(tp, "s", format!("{tp:.3} s"))
        .window("baseline, straight-line fit of the cycle count over 30-60 s")
        .near(published::PRECESSION_PERIOD_S, 0.15)
        .calibrated(),
    );

    let periods: Vec<f64> = base
        .precession
        .cycle_ends
        .windows(2)
        .map(|w| w[1] - w[0])
        .collect();
    let n = periods.len().max(1) as f64;
    let mean = periods.iter().sum::<f64>() / n;
    let sd = (periods.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / n).sqrt();
    out.push(
        Claim::new(
            "precession-rate-constant",
            "section 4.2.1, Figure 4-5a",
            "The rate of completing precession cycles is constant",
            "Figure 4-5(a) shows that the rate of completing a precession cycle is remarkably constant.",
        )
        .value(
            sd / mean,
            "",
            format!(
                "{} cycle periods, {mean:.3} s mean, relative spread (sd / mean) {:.3}",
                periods.len(),
                sd / mean
            ),
        )
        .window("baseline, every whole cycle of 0-60 s")
        .test(
            "relative spread of the cycle periods below 0.05".into(),
            None,
            Some(0.05),
            sd / mean < 0.05,
        ),
    );

    let speed = |from, to| analysis::window_mean(t, &base.speed, from, to).unwrap_or(f64::NAN);
    let (s_early, s20, s_late) = (speed(2.0, 5.0), speed(15.0, 20.0), speed(40.0, 60.0));
    out.push(
        Claim::new(
            "trajectory-speed",
            "section 4.2.1, Figure 4-5b",
            "The trajectory speed stabilises near 0.8 m/s",
            "Figure 4-5(b) shows the trajectory speed is relatively constant but does gradually decrease over the first 20 seconds before stabilizing at approximately 0.8 m/s.",
        )
        .value(s_late, "m/s", format!("{s_late:.3} m/s"))
        .window("baseline, mean over 40-60 s, speed smoothed over one revolution")
        .near(published::TRAJECTORY_SPEED_M_S, 0.1)
        .calibrated(),
    );
    out.push(
        Claim::new(
            "trajectory-speed-decreases",
            "section 4.2.1, Figure 4-5b",
            "The trajectory speed decreases over the first 20 s, then stays",
            "Figure 4-5(b) shows the trajectory speed is relatively constant but does gradually decrease over the first 20 seconds before stabilizing",
        )
        .value(
            s_early - s20,
            "m/s",
            format!("{s_early:.3} m/s (2-5 s) -> {s20:.3} m/s (15-20 s) -> {s_late:.3} m/s (40-60 s)"),
        )
        .window("baseline, means over 2-5, 15-20 and 40-60 s")
        .test(
            "the speed falls from 2-5 s to 15-20 s, and changes less from then to 40-60 s".into(),
            None,
            None,
            s_early > s20 && (s20 - s_late).abs() < s_early - s20,
        ),
    );

    // Section 4.2.2: the baseline's mass sweep.
    let fr = fractions(inp.baseline_mass_sweep);
    let radii: Vec<f64> = inp
        .baseline_mass_sweep
        .iter()
        .map(|r| {
            let tr = r.trajectory();
            Ok(analysis::precession_radius(
                tr.column(Column::T)?,
                tr.column(Column::X)?,
                tr.column(Column::Y)?,
                base.t_phi,
                10.0,
                20.0,
            )
            .unwrap_or(f64::NAN))
        })
        .collect::<Result<_, MissingColumn>>()?;
    let rho = rank_correlation(&fr, &radii);
    out.push(
        Claim::new(
            "baseline-mass-precession-radius",
            "section 4.2.2, Figure 4-6",
            "A heavier moving mass (at the seed centre) gives a smaller precession radius",
            "This effect is the inverse of what was studied in [40]; as the moving mass increases in size, the precession cycle reduces in radius, which creates a phasing of the trajectory.",
        )
        .value(
            rho,
            "",
            format!(
                "radius {:?} mm at m_m/m = {fr:?}; rank correlation {rho:.2}",
                round2(&radii.iter().map(|r| r * 1e3).collect::<Vec<_>>())
            ),
        )
        .window("the 8 runs of the baseline mass sweep, 10-20 s")
        .test(
            "rank correlation of radius with moving mass at most -0.8".into(),
            Some(-1.0),
            Some(0.2),
            rho <= -0.8,
        ),
    );
    Ok(())
}

/// Section 4.3: the four cases.
fn cases(inp: &ClaimInputs, out: &mut Vec<Claim>) -> Result<(), MissingColumn> {
    let t_phi = inp.baseline.t_phi;
    let mut glides = Vec::new();
    let mut picks = Vec::new();
    let mut chosen_disp = Vec::new();
    for (case, runs) in CASES.iter().zip(inp.case_mass_sweeps) {
        let choice = case.chosen_mass_fraction();
        let fr = fractions(runs);
        let disp: Vec<f64> = runs.iter().map(horizontal).collect::<Result<_, _>>()?;
        let picked = pick(case.index, &fr, &disp);
        picks.push(picked);
        let chosen = chosen_run(case, runs);
        let cd = chosen.map(horizontal).transpose()?.unwrap_or(f64::NAN);
        chosen_disp.push(cd);
        let (id, source, quote) = MASS_CHOICE[case.index];
        let (criterion, tolerance) = if case.index == 1 {
            (
                format!(
                    "the lightest fraction within {:.0} % of the largest 20-s displacement is the thesis's",
                    100.0 * CASE2_NEAR_OPTIMAL
                ),
                Some(CASE2_NEAR_OPTIMAL),
            )
        } else {
            (
                "the largest 20-s displacement is at the thesis's fraction".to_string(),
                None,
            )
        };
        out.push(
            Claim::new(
                id,
                source,
                &format!("{}: the mass split by the thesis's criterion", case.name),
                quote,
            )
            .value(
                picked,
                "m_m/m",
                format!(
                    "samara picks {picked}m; displacements {:?} m at m_m/m = {fr:?}; {cd:.2} m at {choice}m",
                    round2(&disp)
                ),
            )
            .window(&format!("the 8 runs of the {} mass sweep, net displacement at 20 s", case.name))
            .test(criterion, Some(choice), tolerance, (picked - choice).abs() < 1e-9)
            .note(if case.index == 3 {
                CASE4_SIZING_CAUSE
            } else {
                "the thesis judged 'optimal displacement' from the trajectory plots; samara reads it as the largest net horizontal displacement at 20 s"
            }),
        );
        glides.push(chosen.map(glide).transpose()?.unwrap_or(f64::NAN));
        match case.index {
            0 => case1(runs, out)?,
            1 => case2(inp, &fr, &disp, out)?,
            2 => case3(inp, runs, &fr, t_phi, out)?,
            _ => {}
        }
    }
    case4(inp, &glides, out)?;
    out.push(
        Claim::new(
            "mass-budget",
            "chapter 5",
            "Mass budget of the four cases: 60, 40, 80 and 40 % of m",
            "Case 3 required moving mass to have the largest percentage of the overall mass of the samara out of the four cases with 80% of the mass allocated to the moving mass. Case 1 needed less with 60% of the total samara mass being allocated to the moving mass. Case 2 and Case 4 required the least with 40% of the total samara mass being allocated to the moving mass.",
        )
        .value(
            picks
                .iter()
                .zip(published::CHOSEN_MASS_FRACTION)
                .filter(|(p, c)| (*p - c).abs() < 1e-9)
                .count() as f64,
            "of 4",
            format!("samara's picks by the thesis's criteria: {picks:?} (thesis {:?})", published::CHOSEN_MASS_FRACTION),
        )
        .window("the four case mass sweeps, net displacement at 20 s")
        .test(
            "samara's pick equals the thesis's for every case".into(),
            Some(4.0),
            None,
            picks
                .iter()
                .zip(published::CHOSEN_MASS_FRACTION)
                .all(|(p, c)| (p - c).abs() < 1e-9),
        )
        .note("the budget follows from the four mass splits above"),
    );
    let [d1, d2, d3, _] = [
        chosen_disp[0],
        chosen_disp[1],
        chosen_disp[2],
        chosen_disp[3],
    ];
    out.push(
        Claim::new(
            "lateral-ranking",
            "chapter 5",
            "Lateral displacement: Case 3 the greatest, then Case 1, Case 2 the least",
            "Case 3 showed the greatest lateral displacement ... Case 1 made the next largest lateral displacement ... Case 2 showed the smoothest displacement function, but it also traveled the least amount of distance",
        )
        .value(
            d3,
            "m",
            format!("Case 3 {d3:.2} m, Case 1 {d1:.2} m, Case 2 {d2:.2} m"),
        )
        .window("each case at the thesis's chosen mass, net displacement at 20 s")
        .test("Case 3 > Case 1 > Case 2".into(), None, None, d3 > d1 && d1 > d2),
    );
    Ok(())
}

fn case1(runs: &[Run], out: &mut Vec<Claim>) -> Result<(), MissingColumn> {
    let Some(c1) = chosen_run(&CASES[0], runs) else {
        return Ok(());
    };
    let tr = c1.trajectory();
    let (t, s) = (tr.column(Column::T)?, tr.column(Column::S)?);
    // maxima of s(t): the crests of eq 4-1
    let crests: Vec<f64> = (1..s.len().saturating_sub(1))
        .filter(|&i| s[i] > s[i - 1] && s[i] >= s[i + 1] && s[i] > 0.0)
        .map(|i| t[i])
        .collect();
    let period = match (crests.first(), crests.last()) {
        (Some(a), Some(b)) if crests.len() > 1 => (b - a) / (crests.len() - 1) as f64,
        _ => f64::NAN,
    };
    out.push(
        Claim::new(
            "case1-cycle-6s",
            "section 4.3.1, Figure 4-9a",
            "Case 1: one cycle of the moving mass takes about 6 s",
            "As can be observed from Figure 4-9(a), once the function is triggered, one cycle takes approximately 6 seconds to complete.",
        )
        .value(period, "s", format!("{period:.3} s between crests of s(t) (eq 4-1: 2 pi s)"))
        .window("Case 1 at 0.6m, crests of s over 3.4-20 s")
        .near(6.0, 0.5),
    );
    Ok(())
}

fn case2(
    inp: &ClaimInputs,
    fr: &[f64],
    disp: &[f64],
    out: &mut Vec<Claim>,
) -> Result<(), MissingColumn> {
    let bt = inp.baseline_60s.trajectory();
    let (t, x, y) = (
        bt.column(Column::T)?,
        bt.column(Column::X)?,
        bt.column(Column::Y)?,
    );
    let i20 = t.partition_point(|&s| s <= 20.0);
    let excursion = (0..i20).map(|i| x[i].hypot(y[i])).fold(0.0, f64::max);
    let breaks: Vec<bool> = disp.iter().map(|d| *d > 2.0 * excursion).collect();
    let expected: Vec<bool> = fr.iter().map(|f| *f >= 0.4 - 1e-9).collect();
    let broke: Vec<f64> = fr
        .iter()
        .zip(&breaks)
        .filter(|(_, b)| **b)
        .map(|(f, _)| *f)
        .collect();
    out.push(
        Claim::new(
            "case2-breaks-from-40",
            "section 4.3.2.1, Figure 4-19",
            "Case 2: from m_m = 0.4m on, the vehicle breaks out of the precession cycle",
            "Once the moving mass is at least 40% of the total mass of the samara, the samara appears to not have any issue breaking the precession cycle.",
        )
        .value(
            broke.iter().copied().fold(f64::NAN, f64::min),
            "m_m/m",
            format!(
                "breaks out at m_m/m = {broke:?}; displacements {:?} m against twice the baseline's largest excursion in 20 s, {:.2} m",
                round2(disp),
                2.0 * excursion
            ),
        )
        .window("the 8 runs of the Case 2 mass sweep, net displacement at 20 s")
        .test(
            "the runs ending beyond twice the baseline's largest excursion from the start are exactly those with m_m >= 0.4m".into(),
            Some(0.4),
            None,
            breaks == expected,
        )
        .note("the baseline never leaves its precession cycle, so a run that ends more than twice the baseline's largest distance from the start has broken out of it"),
    );
    Ok(())
}

fn case3(
    inp: &ClaimInputs,
    runs: &[Run],
    fr: &[f64],
    t_phi: f64,
    out: &mut Vec<Claim>,
) -> Result<(), MissingColumn> {
    // Every run of cases 1 to 3 falls about 16 m in 20 s.
    let mut falls = Vec::new();
    for sweep in &inp.case_mass_sweeps[..3] {
        for r in *sweep {
            falls.push(fall_at(r.trajectory(), 20.0)?);
        }
    }
    let (lo, hi) = falls
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let worst = if (lo - 16.0).abs() > (hi - 16.0).abs() {
        lo
    } else {
        hi
    };
    let base_fall = fall_at(inp.baseline_60s.trajectory(), 20.0)?;
    out.push(
        Claim::new(
            "fall-20s",
            "section 4.3.3.1, Figure 4-28",
            "Every run of the Case 1 to 3 mass sweeps falls about 16 m in 20 s",
            "None of the runs seem to terminate, since all scenarios end with the vertical displacement consistent with the previous two case studies (roughly 16m in the z direction).",
        )
        .value(
            worst,
            "m",
            format!(
                "{lo:.2} to {hi:.2} m over the {} runs (baseline {base_fall:.2} m)",
                falls.len()
            ),
        )
        .window("the 24 runs of the Case 1-3 mass sweeps, altitude lost at t = 20 s")
        .near(published::FALL_20_S_M, 1.0)
        .calibrated()
        .note("samara's value is the run furthest from 16 m"),
    );

    let straight: Vec<f64> = runs
        .iter()
        .map(|r| {
            let from = case3_phases(r).map_or(0.0, |p| p.0);
            straightness(r.trajectory(), t_phi, from)
        })
        .collect::<Result<_, _>>()?;
    let best = fr
        .iter()
        .zip(&straight)
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(f64::NAN, |(f, _)| *f);
    out.push(
        Claim::new(
            "case3-straightest-heaviest",
            "section 4.3.3.1, Figure 4-28",
            "Case 3: the heaviest moving mass flies the straightest path",
            "The trajectory continues to straighten out with the heavier moving masses, where the straightest trajectory is with the heaviest moving mass (80% of the samara overall mass).",
        )
        .value(
            best,
            "m_m/m",
            format!(
                "straightest at {best}m; straightness (net / path length after t1) {:?} at m_m/m = {fr:?}",
                round2(&straight)
            ),
        )
        .window("the 8 runs of the Case 3 mass sweep, t1-20 s, path smoothed over one revolution")
        .test("the straightest path is at m_m = 0.8m".into(), Some(0.8), None, (best - 0.8).abs() < 1e-9),
    );

    // Lateral speed gained in each phase of the profile, for the heavier runs.
    let mut final_most = Vec::new();
    let mut texts = Vec::new();
    for r in runs
        .iter()
        .filter(|r| r.scenario.vehicle.moving_mass_fraction >= 0.6 - 1e-9)
    {
        let Some((a, b, c, d)) = case3_phases(r) else {
            continue;
        };
        let (t, vx, vy) = smooth_velocity(r.trajectory(), t_phi)?;
        let end = t.last().copied().unwrap_or(20.0) - t_phi / 2.0;
        let at = |s| lateral_speed_at(t, &vx, &vy, s);
        let gains = [at(b) - at(a), at(c) - at(b), at(d) - at(c), at(end) - at(d)];
        let max_other = gains[..3].iter().copied().fold(f64::MIN, f64::max);
        final_most.push(gains[3] > max_other);
        texts.push(format!(
            "{}m: {:?}",
            r.scenario.vehicle.moving_mass_fraction,
            round2(&gains.map(|g| g * 100.0))
        ));
    }
    out.push(
        Claim::new(
            "case3-lateral-speed-final",
            "section 4.3.3.1, Figure 4-29",
            "Case 3: the lateral speed grows most while the mass sits at R_final",
            "Particularly for the heavier cases, the lateral velocity increases the most during the final partially extended position of the moving mass.",
        )
        .value(
            final_most.iter().filter(|b| **b).count() as f64,
            "runs",
            format!(
                "gain of lateral speed (cm/s) in ramp-up, hold, ramp-down, final: {}",
                texts.join("; ")
            ),
        )
        .window("Case 3 runs with m_m >= 0.6m, lateral speed smoothed over one revolution, at the phase boundaries of eq 4-3 and 20 s")
        .test(
            "for every heavier run the final phase gains the most lateral speed".into(),
            None,
            None,
            !final_most.is_empty() && final_most.iter().all(|b| *b),
        ),
    );

    let roll: Vec<f64> = runs
        .iter()
        .map(|r| {
            let tr = r.trajectory();
            let from = case3_phases(r).map_or(0.0, |p| p.3);
            Ok(peak_to_peak(
                tr.column(Column::T)?,
                tr.column(Column::Psi)?,
                from,
                f64::MAX,
            )
            .to_degrees())
        })
        .collect::<Result<_, MissingColumn>>()?;
    let rho = rank_correlation(fr, &roll);
    out.push(
        Claim::new(
            "case3-roll-differential",
            "section 4.3.3.1, Figure 4-30",
            "Case 3: the roll-angle swing grows with the moving mass once the mass sits at R_final",
            "It is also interesting that the roll angle differential increases with the heavier moving masses during the phase of flight after the moving mass reaches its final position at the center of geometry.",
        )
        .value(
            rho,
            "",
            format!(
                "roll peak to peak {:?} deg at m_m/m = {fr:?}; rank correlation {rho:.2}",
                round2(&roll)
            ),
        )
        .window("the 8 runs of the Case 3 mass sweep, from the mass reaching R_final to 20 s")
        .test(
            "rank correlation of the roll swing with moving mass at least 0.8".into(),
            Some(1.0),
            Some(0.2),
            rho >= 0.8,
        )
        .note("samara reads 'roll angle differential' as the peak-to-peak swing of psi"),
    );

    if let Some(c3) = chosen_run(&CASES[2], runs) {
        let from = case3_phases(c3).map_or(10.0, |p| p.3);
        let descent = |tr: &Trajectory| -> Result<f64, MissingColumn> {
            Ok(
                -analysis::window_mean(tr.column(Column::T)?, tr.column(Column::Vz)?, from, 20.0)
                    .unwrap_or(f64::NAN),
            )
        };
        let (d3, d0) = (
            descent(c3.trajectory())?,
            descent(inp.baseline_60s.trajectory())?,
        );
        out.push(
            Claim::new(
                "case3-no-faster-descent",
                "chapter 5",
                "Case 3 does not raise the rate of descent",
                "Although failing to achieve an increased rate of descent, Case 3 would be an ideal candidate to explore the mass distribution sweet spot for a falling mode.",
            )
            .value(
                d3 / d0,
                "x",
                format!("{d3:.3} m/s against the baseline's {d0:.3} m/s ({:.2}x)", d3 / d0),
            )
            .window(&format!("Case 3 at 0.8m and the baseline, mean descent rate over {from:.2}-20 s (mass at R_final)"))
            .test("descent rate below 1.1 x the baseline's".into(), Some(1.0), Some(0.1), d3 / d0 < 1.1),
        );
    }
    Ok(())
}

fn case4(inp: &ClaimInputs, glides: &[f64], out: &mut Vec<Claim>) -> Result<(), MissingColumn> {
    let runs = inp.case_mass_sweeps[3];
    let Some(c4) = chosen_run(&CASES[3], runs) else {
        return Ok(());
    };
    let vterm_of = |r: &Run| -> Result<f64, MissingColumn> {
        let tr = r.trajectory();
        Ok(
            -analysis::window_mean(tr.column(Column::T)?, tr.column(Column::Vz)?, 15.0, 20.0)
                .unwrap_or(f64::NAN),
        )
    };
    let vterm = vterm_of(c4)?;
    let all: Vec<f64> = runs.iter().map(vterm_of).collect::<Result<_, _>>()?;
    let vmax = all.iter().copied().fold(f64::MIN, f64::max);
    out.push(
        Claim::new(
            "case4-terminal-velocity",
            "section 4.3.4.1, Figure 4-38",
            "Case 4: terminal vertical velocity near 7 m/s",
            "The vertical velocity v_z reaches a terminal velocity of near 7m/s.",
        )
        .value(
            vterm,
            "m/s",
            format!("{vterm:.2} m/s at 0.4m; the fastest of the 8 runs {vmax:.2} m/s"),
        )
        .window("Case 4 at 0.4m, mean -v_z over 15-20 s")
        .near(published::CASE4_TERMINAL_VZ_M_S, 0.5)
        .calibrated()
        .note("no run of the Case 4 mass sweep reaches 7 m/s; see case4-sizing"),
    );
    let falls: Vec<f64> = runs
        .iter()
        .map(|r| fall_at(r.trajectory(), 20.0))
        .collect::<Result<_, _>>()?;
    let fr = fractions(runs);
    let fastest = fr
        .iter()
        .zip(&falls)
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(f64::NAN, |(f, _)| *f);
    out.push(
        Claim::new(
            "case4-medium-masses-fall-fastest",
            "section 4.3.4.1, Figure 4-37",
            "Case 4: the medium moving masses fall the quickest",
            "The different runs did show some moderate difference in the vertical displacement, where the medium sized moving masses seemed to fall the quickest.",
        )
        .value(
            fastest,
            "m_m/m",
            format!("fall in 20 s {:?} m at m_m/m = {fr:?}; fastest at {fastest}m", round2(&falls)),
        )
        .window("the 8 runs of the Case 4 mass sweep, altitude lost at t = 20 s")
        .test(
            "the largest fall is at a medium fraction (0.3m to 0.6m)".into(),
            None,
            None,
            (0.3 - 1e-9..=0.6 + 1e-9).contains(&fastest),
        )
        .note("samara's fall shrinks as the moving mass grows; see case4-sizing"),
    );
    let lateral = horizontal(c4)?;
    out.push(
        Claim::new(
            "case4-lateral-displacement",
            "section 4.3.4.1, Figure 4-37",
            "Case 4: lateral displacement upwards of 40 m",
            "There is also significant lateral displacement (upwards of 40m from the initial position).",
        )
        .value(lateral, "m", format!("{lateral:.1} m"))
        .window("Case 4 at 0.4m, net displacement at 20 s")
        .test(
            format!("displacement >= {} m", published::CASE4_LATERAL_M),
            Some(published::CASE4_LATERAL_M),
            Some(0.0),
            lateral >= published::CASE4_LATERAL_M,
        )
        .calibrated(),
    );
    let other_max = glides[..3].iter().copied().fold(0.0, f64::max);
    let ratio = glides[3] / other_max;
    out.push(
        Claim::new(
            "case4-glide-ratio",
            "section 4.3.4.1",
            "Case 4: glide ratio at least twice that of any other case",
            "The glide ratio for Case 4 was calculated to be at least twice as great as any of the other cases explored, which likely also indicative of lateral propulsion.",
        )
        .value(
            ratio,
            "x",
            format!("{:.3} vs {other_max:.3}, the largest of cases 1-3 ({ratio:.2}x)", glides[3]),
        )
        .window("each case at the thesis's chosen mass, net displacement over altitude lost in 20 s")
        .test(
            format!("ratio >= {}", published::CASE4_GLIDE_FACTOR),
            Some(published::CASE4_GLIDE_FACTOR),
            Some(0.0),
            ratio >= published::CASE4_GLIDE_FACTOR,
        )
        .note("the thesis does not define the glide ratio; Case 3's long straight glide (the largest of cases 1-3) sets the comparison"),
    );
    // Section 4.3.4.2: each quarter revolution of the trigger turns the displacement by 90 deg.
    let dirs: Vec<f64> = inp
        .case4_tphi_sweep
        .iter()
        .map(|r| Ok(direction(r)?.1.to_degrees()))
        .collect::<Result<_, MissingColumn>>()?;
    let steps: Vec<f64> = dirs.windows(2).map(|w| wrap_deg(w[1] - w[0])).collect();
    let sense = steps.iter().sum::<f64>().signum();
    let worst = steps
        .iter()
        .map(|s| (s * sense - 90.0).abs())
        .fold(0.0, f64::max);
    out.push(
        Claim::new(
            "case4-quarter-turn",
            "section 4.3.4.2, Figure 4-40",
            "Case 4: each quarter revolution of the trigger turns the displacement by a quarter turn",
            "It appears that the lateral propulsion can be biased by the orientation of the autorotational revolution. ... This observation is in line with the trajectory plot that shows the samara being propelled in directions consistent with the quarter autorotational cycle.",
        )
        .value(
            worst,
            "deg",
            format!("directions {:?} deg; steps {:?} deg", round2(&dirs).iter().map(|d| d.round()).collect::<Vec<_>>(), steps.iter().map(|d| d.round()).collect::<Vec<_>>()),
        )
        .window("the 5 runs of the Case 4 T_phi sweep (Table 4-5 triggers), net displacement at 20 s")
        .test(
            "every step within 30 deg of a quarter turn in one sense".into(),
            Some(0.0),
            Some(30.0),
            worst < 30.0 && !steps.is_empty(),
        ),
    );

    // Section 4.3.4.3: with Table 4-6's triggers, the direction follows phi1 mod 1.
    let t1: Vec<f64> = published::TABLE_4_6.iter().map(|p| p.t1_s).collect();
    let phases = trigger_phases(inp.baseline_60s.trajectory(), &t1)?;
    let tp_dirs: Vec<f64> = inp
        .case4_tp_sweep
        .iter()
        .map(|r| Ok(direction(r)?.1.to_degrees()))
        .collect::<Result<_, MissingColumn>>()?;
    let residuals: Vec<f64> = tp_dirs
        .iter()
        .zip(&phases)
        .map(|(d, p)| wrap_deg(d - tp_dirs[0] - sense * 360.0 * (p - phases[0])))
        .collect();
    let worst_tp = residuals.iter().map(|r| r.abs()).fold(0.0, f64::max);
    out.push(
        Claim::new(
            "case4-tp-follows-phi1",
            "section 4.3.4.3, Figure 4-43",
            "Case 4, T_P sweep: the direction of displacement follows phi1 mod 1",
            "It is possible that because the phasing of T_ϕ is the dominating factor in determining the direction of lateral displacement, the difference in ϕ_1 values used for the different runs as depicted in Table 4-6 could be driving the direction of lateral displacement.",
        )
        .value(
            worst_tp,
            "deg",
            format!(
                "phi1 mod 1 = {:?} rev; directions {:?} deg; off the direction phi1 predicts (run 1 + 360 deg x phase change, in the sense of the T_phi sweep) by {:?} deg",
                round2(&phases),
                tp_dirs.iter().map(|d| d.round()).collect::<Vec<_>>(),
                residuals.iter().map(|d| d.round()).collect::<Vec<_>>()
            ),
        )
        .window("the 5 runs of the Case 4 T_P sweep (Table 4-6 triggers), net displacement at 20 s")
        .test(
            "every direction within 45 deg of the one phi1 predicts".into(),
            Some(0.0),
            Some(45.0),
            worst_tp < 45.0,
        )
        .note("the thesis offers this as a possibility ('It is possible'); a secondary effect of the shrinking precession is also named"),
    );
    Ok(())
}

/// Why samara's Case 4 sizing disagrees, from the experiment in `docs/model.md` ("Case 4
/// sizing: why samara disagrees").
pub const CASE4_SIZING_CAUSE: &str = "samara reads 'optimal displacement' as the largest net horizontal displacement at 20 s; why samara's displacement grows with the moving mass is in docs/model.md, 'Case 4 sizing: why samara disagrees'";

/// Chapter 5: the terminal velocity restated, and how long the mass may stay extended.
fn chapter5(inp: &ClaimInputs, out: &mut Vec<Claim>) -> Result<(), MissingColumn> {
    if let Some(c4) = chosen_run(&CASES[3], inp.case_mass_sweeps[3]) {
        let tr = c4.trajectory();
        let t = tr.column(Column::T)?;
        let vz = tr.column(Column::Vz)?;
        let v = -analysis::window_mean(t, vz, 15.0, 20.0).unwrap_or(f64::NAN);
        let accel = analysis::window_slope(t, vz, 15.0, 20.0).unwrap_or(f64::NAN);
        let g = inp.baseline_60s.scenario.environment.gravity_m_s2;
        out.push(
            Claim::new(
                "case4-terminal-1g",
                "chapter 5",
                "Case 4: terminal velocity 'nearly 1g' (against section 4.3.4.1's 'near 7 m/s')",
                "The Case 4 simulation indicated that the extremely rapid oscillation of the moving mass likely caused the samara to tumble, reaching a terminal velocity that was nearly 1g.",
            )
            .value(
                v,
                "m/s",
                format!("{v:.2} m/s, mean vertical acceleration {accel:+.3} m/s^2"),
            )
            .window("Case 4 at 0.4m, 15-20 s")
            .note(&format!(
                "the thesis contradicts itself: a velocity of 'nearly 1g' read as {g} m/s is not 'near 7m/s' (section 4.3.4.1), and read as an acceleration it is not a terminal velocity (samara's mean a_z over 15-20 s is {accel:+.3} m/s^2); samara's {v:.2} m/s is closer to 7 than to {g}"
            )),
        );
        if let Some(last) = out.last_mut() {
            last.verdict = Verdict::ThesisInconsistent;
            last.criterion = "none: the thesis's two statements disagree".into();
        }
    }

    // "roughly 5 to 8 seconds in the extended position before ... significant deviation".
    let long = inp.case2_long;
    let reached = match long.scenario.actuator {
        MovingMassProfile::Case2 {
            t1_s, ramp_up_s, ..
        } => t1_s + ramp_up_s,
        _ => f64::NAN,
    };
    let t_p = inp.baseline.t_p;
    let (t, vx, vy) = smooth_velocity(long.trajectory(), t_p)?;
    let heading = |i: usize| vy[i].atan2(vx[i]);
    let i_ref = t.partition_point(|&s| s < reached + t_p / 2.0);
    let dev_at = (i_ref..t.len())
        .find(|&i| {
            wrap_deg((heading(i) - heading(i_ref.min(t.len() - 1))).to_degrees()).abs() > 45.0
        })
        .map_or(f64::NAN, |i| t[i] - reached);
    out.push(
        Claim::new(
            "case2-extended-5-8s",
            "chapter 5, Figure 5-1",
            "The mass can stay extended roughly 5 to 8 s before the path deviates significantly",
            "it was found with the specific samara design used in this study that the moving mass could last roughly 5 to 8 seconds in the extended position before the samara saw significant deviation in direction.",
        )
        .value(
            dev_at,
            "s",
            format!("the heading turns 45 deg from its value half a precession cycle into the hold {dev_at:.2} s after the mass reaches R_ub"),
        )
        .window("Case 2 held 18 s (Figure 5-1), heading of the velocity smoothed over one precession period")
        .test(
            "time to a 45-deg deviation within 5-8 s".into(),
            Some(6.5),
            Some(1.5),
            (5.0..=8.0).contains(&dev_at),
        )
        .note("'significant deviation' is not quantified; samara takes a 45-deg turn of the smoothed heading"),
    );
    Ok(())
}
