//! The propagator: adaptive Dormand-Prince integration of any [`Dynamics`] between the moving
//! mass's breakpoints, with fixed-interval output from the dense output, a located ground
//! event and health checks.
//!
//! The integrator itself comes from the `differential-equations` crate (pinned to 0.7.0),
//! wrapped here so the rest of samara never sees its types. Its built-in output and event
//! handlers are not used: [`Recorder`] samples at exactly t0 + k dt from the dense output,
//! never emits a sample past an event, locates the ground crossing by the Illinois method on
//! the interpolant, and stops with a message when the state turns unusable.

use std::cell::Cell;

use differential_equations::control::ControlFlag;
use differential_equations::error::Error as OdeError;
use differential_equations::interpolate::Interpolation;
use differential_equations::methods::ExplicitRungeKutta;
use differential_equations::ode::{solve_ode, OrdinaryNumericalMethod, ODE};
use differential_equations::solout::Solout;
use differential_equations::solution::Solution;
use serde::{Deserialize, Serialize};

use crate::actuator::{MassLaw, MovingMassProfile};
use crate::formulation::Dynamics;
use crate::kinematics::unwrap_angle;
use crate::trajectory::Trajectory;

/// The Runge-Kutta pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Dormand-Prince 5(4) with 4th-order dense output.
    Dopri5,
    /// Dormand-Prince 8(5,3) with 7th-order dense output.
    #[default]
    Dop853,
}

/// Integrator settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSettings {
    /// Method.
    #[serde(default)]
    pub method: Method,
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance, > 0.
    pub atol: f64,
    /// Most steps per segment between breakpoints.
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
}

fn default_max_steps() -> usize {
    5_000_000
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-10,
            max_steps: default_max_steps(),
        }
    }
}

/// What to integrate over and what to record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropagationSettings {
    /// Start time (s).
    pub t0: f64,
    /// End time (s), > t0.
    pub t_end: f64,
    /// Output interval (s); None records only the initial and final states.
    pub output_interval: Option<f64>,
    /// Terminal event when the altitude falls through this value (m).
    pub ground_altitude: Option<f64>,
}

/// Why a propagation stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum Termination {
    /// Reached the end time.
    EndTime,
    /// The ground event fired.
    Ground,
    /// The run could not go on: the state became unusable or the integrator failed.
    Failed {
        /// Time of the last good state (s).
        t: f64,
        /// What happened.
        cause: String,
    },
}

/// Result of a propagation.
#[derive(Debug, Clone)]
pub struct Propagation<const N: usize> {
    /// Sampled output (including the initial and the final state).
    pub trajectory: Trajectory,
    /// Final time (s).
    pub t_final: f64,
    /// Final state.
    pub y_final: [f64; N],
    /// Final output row.
    pub final_row: Vec<f64>,
    /// Why it stopped.
    pub termination: Termination,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub steps: u64,
}

/// The ODE of one segment: the dynamics with the segment's moving-mass law, counting calls.
struct SegmentOde<'a, D, const N: usize> {
    dynamics: &'a D,
    law: MassLaw,
    calls: Cell<u64>,
}

impl<D: Dynamics<N>, const N: usize> ODE<f64, [f64; N]> for SegmentOde<'_, D, N> {
    #[inline]
    fn diff(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.calls.set(self.calls.get() + 1);
        self.dynamics.derivative(t, y, &self.law, dydt);
    }
}

/// Output and event handling shared by all segments of one run.
struct Recorder<'a, D, const N: usize> {
    dynamics: &'a D,
    law: MassLaw,
    t0: f64,
    dt: Option<f64>,
    next_k: u64,
    ground: Option<f64>,
    trajectory: Trajectory,
    row: Vec<f64>,
    unwrap_last: Vec<f64>,
    last_t: f64,
    last_y: [f64; N],
    stop: Option<(Termination, f64, [f64; N])>,
    steps: u64,
}

impl<'a, D: Dynamics<N>, const N: usize> Recorder<'a, D, N> {
    /// A recorder starting at (t0, y0) under `law`; unwrapped angles start at their wrapped
    /// initial values.
    fn new(
        dynamics: &'a D,
        law: MassLaw,
        t0: f64,
        y0: [f64; N],
        settings: &PropagationSettings,
    ) -> Self {
        let cols = dynamics.columns();
        let mut row = vec![0.0; cols.len()];
        dynamics.output_row(t0, &y0, &law, &mut row);
        let unwrap_last = dynamics
            .unwrapped_columns()
            .iter()
            .map(|&c| row[c])
            .collect();
        Self {
            dynamics,
            law,
            t0,
            dt: settings.output_interval,
            next_k: 0,
            ground: settings.ground_altitude,
            trajectory: Trajectory::new(cols),
            row,
            unwrap_last,
            last_t: t0,
            last_y: y0,
            stop: None,
            steps: 0,
        }
    }

    fn fill_row(&mut self, t: f64, y: &[f64; N]) {
        self.dynamics.output_row(t, y, &self.law, &mut self.row);
        for (j, &c) in self.dynamics.unwrapped_columns().iter().enumerate() {
            let v = unwrap_angle(self.unwrap_last[j], self.row[c]);
            self.row[c] = v;
            self.unwrap_last[j] = v;
        }
    }

    fn record(&mut self, t: f64, y: &[f64; N]) {
        self.fill_row(t, y);
        self.trajectory.push_row(&self.row);
    }

    /// Emits every sample time t_k <= `upto` (and < `upto` when `strict`), interpolating.
    fn emit_samples<I>(
        &mut self,
        upto: f64,
        strict: bool,
        t_prev: f64,
        y_at_upto: &[f64; N],
        interp: &mut I,
    ) where
        I: Interpolation<f64, [f64; N]> + ?Sized,
    {
        let Some(dt) = self.dt else { return };
        loop {
            let tk = self.t0 + self.next_k as f64 * dt;
            let slack = 1e-9 * dt;
            let due = if strict {
                tk < upto - slack
            } else {
                tk <= upto + slack
            };
            if !due {
                break;
            }
            let y = if (tk - upto).abs() <= slack {
                *y_at_upto
            } else {
                interp
                    .interpolate(tk.clamp(t_prev, upto))
                    .unwrap_or(*y_at_upto)
            };
            self.record(tk.min(upto), &y);
            self.next_k += 1;
        }
    }

    /// Illinois (modified regula falsi) on the interpolant for altitude = ground.
    fn locate_ground<I>(
        &self,
        ground: f64,
        t_a: f64,
        y_a: &[f64; N],
        t_b: f64,
        y_b: &[f64; N],
        interp: &mut I,
    ) -> (f64, [f64; N])
    where
        I: Interpolation<f64, [f64; N]> + ?Sized,
    {
        let g = |y: &[f64; N]| self.dynamics.altitude(y) - ground;
        let (mut a, mut fa) = (t_a, g(y_a));
        let (mut b, mut fb) = (t_b, g(y_b));
        let mut yb = *y_b;
        if fb == 0.0 {
            return (b, yb);
        }
        let mut side = 0;
        for _ in 0..200 {
            let c = (a * fb - b * fa) / (fb - fa);
            let c = if c.is_finite() && c > a && c < b {
                c
            } else {
                0.5 * (a + b)
            };
            let yc = interp.interpolate(c).unwrap_or(yb);
            let fc = g(&yc);
            if fc == 0.0 || (b - a).abs() < 1e-13 * (1.0 + b.abs()) {
                return (c, yc);
            }
            if fc * fb < 0.0 {
                a = b;
                fa = fb;
                side = 0;
            } else {
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
            b = c;
            fb = fc;
            yb = yc;
            if (b - a).abs() < 1e-13 * (1.0 + b.abs()) {
                break;
            }
        }
        (b, yb)
    }
}

impl<D: Dynamics<N>, const N: usize> Solout<f64, [f64; N]> for Recorder<'_, D, N> {
    fn solout<I>(
        &mut self,
        t_curr: f64,
        t_prev: f64,
        y_curr: &[f64; N],
        y_prev: &[f64; N],
        interpolator: &mut I,
        _solution: &mut Solution<f64, [f64; N]>,
    ) -> ControlFlag<f64, [f64; N]>
    where
        I: Interpolation<f64, [f64; N]> + ?Sized,
    {
        if t_curr == t_prev {
            // Start of a segment: emit a sample that falls exactly here.
            self.emit_samples(t_curr, false, t_curr, y_curr, interpolator);
            return ControlFlag::Continue;
        }
        self.steps += 1;
        if let Err(cause) = self.dynamics.health(y_curr) {
            self.stop = Some((
                Termination::Failed {
                    t: t_prev,
                    cause: format!("stopped at t = {t_prev:.6} s: {cause}"),
                },
                t_prev,
                *y_prev,
            ));
            return ControlFlag::Terminate;
        }
        if let Some(ground) = self.ground {
            if self.dynamics.altitude(y_prev) > ground && self.dynamics.altitude(y_curr) <= ground {
                let (te, ye) =
                    self.locate_ground(ground, t_prev, y_prev, t_curr, y_curr, interpolator);
                self.emit_samples(te, true, t_prev, &ye, interpolator);
                self.stop = Some((Termination::Ground, te, ye));
                return ControlFlag::Terminate;
            }
        }
        self.emit_samples(t_curr, false, t_prev, y_curr, interpolator);
        if self.dt.is_none() && !self.dynamics.unwrapped_columns().is_empty() {
            // keep the unwrapping continuous even without samples
            self.fill_row(t_curr, y_curr);
        }
        self.last_t = t_curr;
        self.last_y = *y_curr;
        ControlFlag::Continue
    }
}

fn solve_segment<D, M, const N: usize>(
    mut method: M,
    ode: &SegmentOde<'_, D, N>,
    ta: f64,
    tb: f64,
    y: &[f64; N],
    recorder: &mut Recorder<'_, D, N>,
) -> Result<(), OdeError<f64, [f64; N]>>
where
    D: Dynamics<N>,
    M: OrdinaryNumericalMethod<f64, [f64; N]> + Interpolation<f64, [f64; N]>,
{
    solve_ode(&mut method, ode, ta, tb, y, recorder).map(|_| ())
}

fn describe(
    e: &OdeError<f64, impl differential_equations::traits::State<f64>>,
) -> (Option<f64>, String) {
    match e {
        OdeError::MaxSteps { t, .. } => (
            Some(*t),
            "the integrator reached integrator.max_steps; raise it or relax the tolerances".into(),
        ),
        OdeError::StepSize { t, .. } => (
            Some(*t),
            "the step size fell below the smallest allowed: the dynamics are near a singularity or diverging".into(),
        ),
        OdeError::Stiffness { t, .. } => (Some(*t), "the problem became stiff".into()),
        OdeError::BadInput { msg } => (None, format!("bad integrator input: {msg}")),
        _ => (None, "the integrator failed".into()),
    }
}

/// Integrates `dynamics` from `y0` under the moving-mass `profile`, restarting the integrator
/// at every breakpoint of the profile.
pub fn propagate<D: Dynamics<N>, const N: usize>(
    dynamics: &D,
    profile: &MovingMassProfile,
    y0: [f64; N],
    integrator: &IntegratorSettings,
    settings: &PropagationSettings,
) -> Propagation<N> {
    let mut edges = vec![settings.t0];
    edges.extend(
        profile
            .breakpoints()
            .into_iter()
            .filter(|&b| b > settings.t0 && b < settings.t_end),
    );
    edges.push(settings.t_end);

    let law0 = profile.law_on(settings.t0, edges[1], dynamics.revolution(&y0).0);
    let mut rec = Recorder::new(dynamics, law0, settings.t0, y0, settings);
    let mut evals = 0u64;
    let mut termination = Termination::EndTime;
    let (mut t_final, mut y) = (settings.t0, y0);

    if let Err(cause) = dynamics.health(&y0) {
        termination = Termination::Failed {
            t: settings.t0,
            cause: format!("the initial state is unusable: {cause}"),
        };
        edges.truncate(1); // no segments to integrate
    } else if settings.output_interval.is_none() {
        rec.record(settings.t0, &y0);
    }

    for seg in edges.windows(2) {
        let (ta, tb) = (seg[0], seg[1]);
        rec.law = profile.law_on(ta, tb, dynamics.revolution(&y).0);
        let ode = SegmentOde {
            dynamics,
            law: rec.law,
            calls: Cell::new(0),
        };
        let result = match integrator.method {
            Method::Dop853 => solve_segment(
                ExplicitRungeKutta::dop853()
                    .rtol(integrator.rtol)
                    .atol(integrator.atol)
                    .max_steps(integrator.max_steps),
                &ode,
                ta,
                tb,
                &y,
                &mut rec,
            ),
            Method::Dopri5 => solve_segment(
                ExplicitRungeKutta::dopri5()
                    .rtol(integrator.rtol)
                    .atol(integrator.atol)
                    .max_steps(integrator.max_steps),
                &ode,
                ta,
                tb,
                &y,
                &mut rec,
            ),
        };
        evals += ode.calls.get();
        if let Some((term, t, ys)) = rec.stop.take() {
            (termination, t_final, y) = (term, t, ys);
            break;
        }
        (t_final, y) = (rec.last_t, rec.last_y);
        if let Err(e) = result {
            let (t_err, what) = describe(&e);
            termination = Termination::Failed {
                t: rec.last_t,
                cause: format!(
                    "stopped at t = {:.6} s: {what}",
                    t_err.unwrap_or(rec.last_t)
                ),
            };
            break;
        }
    }

    // The final state closes the record unless a sample already sits on it.
    rec.fill_row(t_final, &y);
    let final_row = rec.row.clone();
    let tol = 1e-9 * settings.output_interval.unwrap_or(1.0);
    let last_sample_t = rec.trajectory.column("t").and_then(|c| c.last().copied());
    if last_sample_t.is_none_or(|ts| (ts - t_final).abs() > tol) {
        rec.trajectory.push_row(&final_row);
    }
    Propagation {
        trajectory: rec.trajectory,
        t_final,
        y_final: y,
        final_row,
        termination,
        rhs_evaluations: evals,
        steps: rec.steps,
    }
}
