//! The propagator: adaptive Dormand-Prince integration of any [`Dynamics`] between the moving
//! mass's breakpoints, with fixed-interval output from the dense output, a located ground
//! event and health checks.
//!
//! Stepping is done by [`crate::integrator::Stepper`]. After every accepted step the
//! [`Recorder`] checks the state's health, looks for the ground crossing (located by the
//! Illinois method on the interpolant), and emits the samples at exactly t0 + k dt that fall in
//! the step, never one past an event. Dense output is built only for steps that hold a sample
//! or an event.

use serde::{Deserialize, Serialize};

use crate::actuator::{MassLaw, MovingMassProfile};
use crate::formulation::Dynamics;
pub use crate::integrator::Method;
use crate::integrator::{StepError, Stepper};
use crate::kinematics::unwrap_angle;
use crate::trajectory::Trajectory;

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

    /// Emits every sample time t_k <= `upto` (and < `upto` when `strict`) inside the last
    /// step, interpolating; `y_at_upto` is the state at `upto`.
    fn emit_samples<F>(
        &mut self,
        upto: f64,
        strict: bool,
        y_at_upto: &[f64; N],
        stepper: &mut Stepper<N>,
        f: &F,
    ) where
        F: Fn(f64, &[f64; N], &mut [f64; N]),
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
                stepper.interpolate(f, tk.clamp(stepper.t_prev(), upto))
            };
            self.record(tk.min(upto), &y);
            self.next_k += 1;
        }
    }

    /// Illinois (modified regula falsi) on the interpolant for altitude = ground within the
    /// last step.
    fn locate_ground<F>(&self, ground: f64, stepper: &mut Stepper<N>, f: &F) -> (f64, [f64; N])
    where
        F: Fn(f64, &[f64; N], &mut [f64; N]),
    {
        let g = |y: &[f64; N]| self.dynamics.altitude(y) - ground;
        let (mut a, mut fa) = (stepper.t_prev(), g(stepper.y_prev()));
        let (mut b, mut fb) = (stepper.t(), g(stepper.y()));
        let mut yb = *stepper.y();
        if fb == 0.0 {
            return (b, yb);
        }
        let mut side = 0;
        for _ in 0..200 {
            let c = (a * fb - b * fa) / (fb - fa);
            let c = if c.is_finite() && c > a.min(b) && c < a.max(b) {
                c
            } else {
                0.5 * (a + b)
            };
            let yc = stepper.interpolate(f, c);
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

    /// Handles one accepted step: health, ground event, samples. Returns true to stop.
    fn on_step<F>(&mut self, stepper: &mut Stepper<N>, f: &F) -> bool
    where
        F: Fn(f64, &[f64; N], &mut [f64; N]),
    {
        self.steps += 1;
        let (t_prev, t_curr) = (stepper.t_prev(), stepper.t());
        let y_curr = *stepper.y();
        if let Err(cause) = self.dynamics.health(&y_curr) {
            self.stop = Some((
                Termination::Failed {
                    t: t_prev,
                    cause: format!("stopped at t = {t_prev:.6} s: {cause}"),
                },
                t_prev,
                *stepper.y_prev(),
            ));
            return true;
        }
        if let Some(ground) = self.ground {
            if self.dynamics.altitude(stepper.y_prev()) > ground
                && self.dynamics.altitude(&y_curr) <= ground
            {
                let (te, ye) = self.locate_ground(ground, stepper, f);
                self.emit_samples(te, true, &ye, stepper, f);
                self.stop = Some((Termination::Ground, te, ye));
                return true;
            }
        }
        self.emit_samples(t_curr, false, &y_curr, stepper, f);
        if self.dt.is_none() && !self.dynamics.unwrapped_columns().is_empty() {
            // keep the unwrapping continuous even without samples
            self.fill_row(t_curr, &y_curr);
        }
        false
    }
}

fn describe(e: &StepError) -> (f64, String) {
    match *e {
        StepError::MaxSteps { t } => (
            t,
            "the integrator reached integrator.max_steps; raise it or relax the tolerances".into(),
        ),
        StepError::StepSize { t } => (
            t,
            "the step size fell below round-off: the dynamics are near a singularity or diverging"
                .into(),
        ),
        StepError::NotFinite { t } => (
            t,
            "the right-hand side returned a non-finite value: the simulation diverged".into(),
        ),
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
    let mut stepper = Stepper::<N>::new(
        integrator.method,
        integrator.rtol,
        integrator.atol,
        integrator.max_steps,
    );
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

    'segments: for seg in edges.windows(2) {
        let (ta, tb) = (seg[0], seg[1]);
        let law = profile.law_on(ta, tb, dynamics.revolution(&y).0);
        rec.law = law;
        let f = |t: f64, yy: &[f64; N], dy: &mut [f64; N]| dynamics.derivative(t, yy, &law, dy);
        stepper.init(&f, ta, &y, tb);
        // a sample that falls exactly on the segment start
        rec.emit_samples(ta, false, &y, &mut stepper, &f);
        while stepper.t() < tb {
            if let Err(e) = stepper.step(&f, tb) {
                let (t_err, what) = describe(&e);
                termination = Termination::Failed {
                    t: stepper.t(),
                    cause: format!("stopped at t = {t_err:.6} s: {what}"),
                };
                (t_final, y) = (stepper.t(), *stepper.y());
                break 'segments;
            }
            if rec.on_step(&mut stepper, &f) {
                let (term, t, ys) = rec.stop.take().expect("on_step sets the stop");
                (termination, t_final, y) = (term, t, ys);
                break 'segments;
            }
        }
        (t_final, y) = (stepper.t(), *stepper.y());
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
        rhs_evaluations: stepper.evaluations(),
        steps: rec.steps,
    }
}
