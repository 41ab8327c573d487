//! Headline numbers of one run.

use serde::{Deserialize, Serialize};

use crate::column::Column;
use crate::termination::{Failure, Termination, TerminationKind};
use crate::trajectory::Trajectory;

/// Counters of a run that the trajectory does not hold.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RunStats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Wall time of the integration (s).
    pub wall_time_s: f64,
}

/// Summary statistics of a run's recorded samples (SI units unless the name says otherwise):
/// the windows of the thesis's figures, read off a trajectory in memory (which may have been
/// cut, as the thesis's 20-s comparisons are). The files and tables carry the
/// [`FlightSummary`] of the integration instead.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    /// How the run ended.
    pub termination: TerminationKind,
    /// The terminal event's name, if an event ended it.
    pub event: Option<String>,
    /// The failure, if it failed.
    pub failure: Option<Failure>,
    /// The failure message, if any.
    pub error: Option<String>,
    /// Final time (s).
    pub t_final_s: f64,
    /// Final state, by column name.
    pub end_state: Vec<(String, f64)>,
    /// Mean rotation rate phi_dot / 2 pi over the last half of the run (rev/s).
    pub mean_rotation_rate_rev_s: Option<f64>,
    /// Mean coning angle over the last half (deg).
    pub mean_coning_angle_deg: Option<f64>,
    /// Mean descent rate -dz/dt over the last half (m/s).
    pub descent_rate_m_s: Option<f64>,
    /// Horizontal distance from the start to the end point (m).
    pub horizontal_displacement_m: Option<f64>,
    /// Direction of that displacement, from +X towards +Y (deg).
    pub lateral_direction_deg: Option<f64>,
    /// Glide ratio: horizontal displacement over altitude lost.
    pub glide_ratio: Option<f64>,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Wall time of the integration (s).
    pub wall_time_s: f64,
    /// samara version.
    pub samara_version: String,
}

impl Summary {
    /// Computes the summary of a run from its samples, its ending, its final output row
    /// (columns as in `trajectory`) and its counters.
    pub fn new(
        trajectory: &Trajectory,
        termination: &Termination,
        final_row: &[f64],
        stats: RunStats,
    ) -> Self {
        let tr = trajectory;
        let t_final = tr
            .column(Column::T)
            .ok()
            .and_then(|t| t.last().copied())
            .unwrap_or(0.0);
        let mut b = SummaryBuilder::new(&tr.names, t_final);
        let mut row = vec![0.0; tr.names.len()];
        for i in 0..tr.len() {
            for (x, c) in row.iter_mut().zip(&tr.columns) {
                *x = c[i];
            }
            b.push(&row);
        }
        b.finish(termination, final_row, stats)
    }
}

/// Builds a [`Summary`] from the samples shown one at a time, in time order. The window is the
/// last half of the run, so the final time must be known before the first sample.
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    names: Vec<Column>,
    from: f64,
    to: f64,
    /// Positions of t, phi, theta, z, x, y among the columns.
    at: [Option<usize>; 6],
    /// First and last sample (all six, NaN where absent) of the whole run.
    first: Option<[f64; 6]>,
    last: [f64; 6],
    /// First and last sample inside the window, their count, and the trapezoid area of theta.
    first_in: Option<[f64; 6]>,
    last_in: [f64; 6],
    count_in: usize,
    theta_area: f64,
}

impl SummaryBuilder {
    /// A builder for samples with columns `names` of a run that ends at `t_final` (s).
    pub fn new(names: &[Column], t_final: f64) -> Self {
        let pos = |c: Column| names.iter().position(|&n| n == c);
        Self {
            names: names.to_vec(),
            from: 0.5 * t_final,
            to: t_final,
            at: [
                pos(Column::T),
                pos(Column::Phi),
                pos(Column::Theta),
                pos(Column::Z),
                pos(Column::X),
                pos(Column::Y),
            ],
            first: None,
            last: [f64::NAN; 6],
            first_in: None,
            last_in: [f64::NAN; 6],
            count_in: 0,
            theta_area: 0.0,
        }
    }

    /// Shows the next sample (columns as given to [`SummaryBuilder::new`]).
    pub fn push(&mut self, row: &[f64]) {
        let v = self.at.map(|i| i.map_or(f64::NAN, |i| row[i]));
        self.first.get_or_insert(v);
        self.last = v;
        let t = v[0];
        if t >= self.from && t <= self.to {
            if self.count_in > 0 {
                // trapezoid rule, as analysis::window_mean
                self.theta_area += 0.5 * (self.last_in[2] + v[2]) * (t - self.last_in[0]);
            }
            self.first_in.get_or_insert(v);
            self.last_in = v;
            self.count_in += 1;
        }
    }

    /// The summary, given how the run ended, its final output row and its counters.
    pub fn finish(&self, termination: &Termination, final_row: &[f64], stats: RunStats) -> Summary {
        let has = |k: usize| self.at[k].is_some() && self.at[0].is_some();
        let window = self
            .first_in
            .filter(|a| self.count_in >= 2 && self.last_in[0] > a[0]);
        let slope = |k: usize| {
            window
                .filter(|_| has(k))
                .map(|a| (self.last_in[k] - a[k]) / (self.last_in[0] - a[0]))
        };
        let rotation = slope(1).map(|w| w / std::f64::consts::TAU);
        let coning = window
            .filter(|_| has(2))
            .map(|a| (self.theta_area / (self.last_in[0] - a[0])).to_degrees());
        let descent = slope(3).map(|v| -v);
        // displacement and glide ratio between the first and the last sample (as
        // analysis::lateral_displacement and analysis::glide_ratio)
        let first = self.first.filter(|_| has(4) && has(5));
        let lateral = first.map(|f| {
            let (dx, dy) = (self.last[4] - f[4], self.last[5] - f[5]);
            (dx.hypot(dy), dy.atan2(dx))
        });
        let glide = first
            .filter(|_| has(3))
            .and_then(|f| {
                let drop = f[3] - self.last[3];
                (drop > 0.0).then(|| lateral.map(|l| l.0 / drop))
            })
            .flatten();
        Summary {
            termination: termination.kind(),
            event: termination.event_name().map(str::to_string),
            failure: termination.failure().cloned(),
            error: termination.failure().map(ToString::to_string),
            t_final_s: if self.first.is_some() {
                self.last[0]
            } else {
                0.0
            },
            end_state: self
                .names
                .iter()
                .zip(final_row)
                .map(|(n, v)| (n.name().to_string(), *v))
                .collect(),
            mean_rotation_rate_rev_s: rotation,
            mean_coning_angle_deg: coning,
            descent_rate_m_s: descent,
            horizontal_displacement_m: lateral.map(|l| l.0),
            lateral_direction_deg: lateral.map(|l| l.1.to_degrees()),
            glide_ratio: glide,
            rhs_evaluations: stats.rhs_evaluations,
            steps: stats.steps,
            wall_time_s: stats.wall_time_s,
            samara_version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }
}

/// A flight's summary computed from the integration itself: every accepted step and event is
/// observed, so the numbers do not depend on the output interval and need no trajectory. The
/// one set of metrics of samara's files and tables: a run's `summary.json`, the summaries
/// table of every study (per-run folders or `--summaries-only`) and Python's `run_batch`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightSummary {
    /// How the run ended.
    pub termination: TerminationKind,
    /// The terminal event's name, if an event ended it.
    pub event: Option<String>,
    /// The failure message, if any.
    pub error: Option<String>,
    /// Final time (s).
    pub t_final_s: f64,
    /// Final position of the tracked point (m).
    pub final_position_m: [f64; 3],
    /// Impact point x, y (m) and time (s), if the ground event fired.
    pub impact_x_m: Option<f64>,
    /// See `impact_x_m`.
    pub impact_y_m: Option<f64>,
    /// See `impact_x_m`.
    pub impact_t_s: Option<f64>,
    /// Speed at impact (m/s).
    pub impact_speed_m_s: Option<f64>,
    /// Mean phi_dot / 2 pi over the last half of the flight (rev/s).
    pub mean_rotation_rate_rev_s: Option<f64>,
    /// Mean coning angle over the last half (deg).
    pub mean_coning_angle_deg: Option<f64>,
    /// Mean descent rate over the last half (m/s).
    pub descent_rate_m_s: Option<f64>,
    /// Horizontal distance from the release point to the final point (m).
    pub horizontal_displacement_m: f64,
    /// Direction of that displacement, from +X towards +Y (deg); None without displacement.
    #[serde(default)]
    pub lateral_direction_deg: Option<f64>,
    /// Glide ratio: horizontal displacement over altitude lost; None if no altitude was lost.
    #[serde(default)]
    pub glide_ratio: Option<f64>,
    /// Horizontal distance from the final point to the `[controller]` target (m), if the
    /// scenario sets one.
    #[serde(default)]
    pub miss_distance_m: Option<f64>,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Wall time of the integration (s).
    pub wall_time_s: f64,
    /// What the flight's actuator had to say once it ended ([`crate::control::Actuator::notes`]:
    /// the `mpc` planner's instants without a landing rollout, say); empty, and absent from
    /// `summary.json`, for most flights.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// Most marks the [`SummaryObserver`] keeps of the last half of a flight (64 bytes each, 256 KiB
/// in all): past this it keeps every other one, so its memory is bounded whatever the number
/// of steps.
pub const MAX_MARKS: usize = 4096;

/// One step as the summary needs it: time, the three windowed signals (theta, phi_dot, z),
/// the vertical velocity (dz/dt) and the trapezoid integrals of theta and phi_dot from the
/// release, and the step's number.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mark {
    t: f64,
    theta: f64,
    phi_dot: f64,
    z: f64,
    vz: f64,
    area: [f64; 2],
    step: u64,
}

impl Mark {
    /// The integrals of theta and phi_dot from the release, and z, at `at` in [a.t, b.t]:
    /// exact for the trapezoid rule when `b` is the step after `a` (linear interpolation
    /// within the step, as [`crate::analysis::interval_mean`]); otherwise cubic Hermite between two
    /// marks, the integrals' derivatives being theta and phi_dot, z's being vz.
    fn between(a: &Self, b: &Self, at: f64) -> ([f64; 2], f64) {
        let h = b.t - a.t;
        if h <= 0.0 {
            return (a.area, a.z);
        }
        let f = ((at - a.t) / h).clamp(0.0, 1.0);
        if b.step == a.step + 1 {
            let lerp = |p: f64, q: f64| p + f * (q - p);
            let (theta, phi_dot) = (lerp(a.theta, b.theta), lerp(a.phi_dot, b.phi_dot));
            let dt = at - a.t;
            return (
                [
                    a.area[0] + 0.5 * (a.theta + theta) * dt,
                    a.area[1] + 0.5 * (a.phi_dot + phi_dot) * dt,
                ],
                lerp(a.z, b.z),
            );
        }
        let (f2, f3) = (f * f, f * f * f);
        let (h00, h10, h01, h11) = (
            2.0 * f3 - 3.0 * f2 + 1.0,
            f3 - 2.0 * f2 + f,
            3.0 * f2 - 2.0 * f3,
            f3 - f2,
        );
        let hermite =
            |pa: f64, da: f64, pb: f64, db: f64| h00 * pa + h10 * h * da + h01 * pb + h11 * h * db;
        (
            [
                hermite(a.area[0], a.theta, b.area[0], b.theta),
                hermite(a.area[1], a.phi_dot, b.area[1], b.phi_dot),
            ],
            hermite(a.z, a.vz, b.z, b.vz),
        )
    }
}

/// The observer that builds a [`FlightSummary`] in memory bounded whatever the flight's length.
///
/// The windows are [t_f / 2, t_f] for the final time t_f, by the trapezoid rule over the
/// accepted steps: the mean of theta (or phi_dot) is the difference of its running integral
/// from the release at the two ends, over t_f / 2. The integral at t_f is the running total.
/// At t_f / 2 it is taken at the step that crosses half the planned end (`run.duration_s`),
/// exactly, when the flight ends there; a flight an event or a failure ends earlier reads it
/// off the marks it keeps of the steps that can still fall in its last half (exact while they
/// are at most [`MAX_MARKS`]; past that every other mark is dropped, and the value between two
/// marks is their cubic Hermite interpolant). It also keeps the release and the latest point,
/// and the ground event.
#[derive(Debug, Clone)]
pub struct SummaryObserver {
    marks: std::collections::VecDeque<Mark>,
    /// Steps between kept marks (doubles at each thinning).
    stride: u64,
    /// The latest step.
    current: Option<Mark>,
    /// Half the planned end, and the integrals and z there once a step has crossed it.
    planned_half: f64,
    at_planned_half: Option<([f64; 2], f64)>,
    start: Option<[f64; 3]>,
    last: Option<crate::observation::Observation>,
    impact: Option<crate::observation::Observation>,
    target: Option<[f64; 2]>,
}

impl Default for SummaryObserver {
    fn default() -> Self {
        Self {
            marks: std::collections::VecDeque::new(),
            stride: 1,
            current: None,
            planned_half: f64::NAN,
            at_planned_half: None,
            start: None,
            last: None,
            impact: None,
            target: None,
        }
    }
}

impl crate::observer::Observer for SummaryObserver {
    fn wants_steps(&self) -> bool {
        true
    }
    fn step(&mut self, obs: &crate::observation::Observation) {
        if self.start.is_none() {
            self.start = Some(obs.position);
        }
        let (theta, phi_dot, z) = (obs.coning_angle(), obs.phi_dot(), obs.altitude());
        let mark = match self.current {
            None => Mark {
                t: obs.t,
                theta,
                phi_dot,
                z,
                vz: obs.velocity[2],
                area: [0.0; 2],
                step: 0,
            },
            Some(p) => {
                let dt = obs.t - p.t;
                Mark {
                    t: obs.t,
                    theta,
                    phi_dot,
                    z,
                    vz: obs.velocity[2],
                    // trapezoid rule, step by step from the release
                    area: [
                        p.area[0] + 0.5 * (p.theta + theta) * dt,
                        p.area[1] + 0.5 * (p.phi_dot + phi_dot) * dt,
                    ],
                    step: p.step + 1,
                }
            }
        };
        if let Some(p) = self.current {
            if self.at_planned_half.is_none()
                && p.t < self.planned_half
                && mark.t >= self.planned_half
            {
                self.at_planned_half = Some(Mark::between(&p, &mark, self.planned_half));
            }
        }
        // the window is [t / 2, t] for the final t, which only grows: a mark before half the
        // current time is never needed again, except the last one before it
        let half = 0.5 * obs.t;
        while self.marks.len() >= 2 && self.marks[1].t < half {
            self.marks.pop_front();
        }
        let due = self
            .marks
            .back()
            .is_none_or(|b| mark.step >= b.step + self.stride);
        if due {
            if self.marks.len() == MAX_MARKS {
                // thinned before the push, so the buffer never grows past MAX_MARKS
                let mut i = 0;
                self.marks.retain(|_| {
                    i += 1;
                    i % 2 == 1
                });
                self.stride *= 2;
            }
            self.marks.push_back(mark);
        }
        self.current = Some(mark);
        self.last = Some(*obs);
    }
    fn event(&mut self, record: &crate::event::EventRecord) {
        if record.name == crate::event::GROUND && self.impact.is_none() {
            self.impact = Some(record.observation);
        }
    }
}

impl SummaryObserver {
    /// An observer for a flight of `scenario`: its planned end (`run.duration_s`) fixes the
    /// window of a flight that runs to it, and its `[controller]` target, if any, gives the
    /// miss distance.
    pub fn for_scenario(scenario: &crate::scenario::Scenario) -> Self {
        Self {
            planned_half: 0.5 * scenario.run.duration_s,
            target: scenario
                .controller
                .as_ref()
                .map(|c| [c.target_x_m, c.target_y_m]),
            ..Self::default()
        }
    }

    /// The integrals of theta and phi_dot from the release, and z, at `at` (between the first
    /// mark and the latest step); None outside.
    fn at(&self, at: f64) -> Option<([f64; 2], f64)> {
        let cur = self.current?;
        let first = self.marks.front()?;
        if !(first.t <= at && at <= cur.t) {
            return None;
        }
        let i = self.marks.partition_point(|m| m.t <= at);
        let a = &self.marks[i.max(1) - 1];
        let b = self.marks.get(i).unwrap_or(&cur);
        Some(Mark::between(a, b, at))
    }

    /// The summary, given how the run ended and its counters.
    pub fn finish(&self, termination: &Termination, stats: RunStats) -> FlightSummary {
        let t_final = self.current.map_or(0.0, |c| c.t);
        let half = 0.5 * t_final;
        // exactly [t_final / 2, t_final], whatever the steps' times
        let at_half = match self.at_planned_half {
            Some(v) if half == self.planned_half => Some(v),
            _ => self.at(half),
        };
        let window = self.current.zip(at_half).filter(|_| t_final > half);
        let mean = |k: usize| window.map(|(c, (area, _))| (c.area[k] - area[k]) / (t_final - half));
        let coning = mean(0).map(f64::to_degrees);
        let rotation = mean(1).map(|w| w / std::f64::consts::TAU);
        let descent = window.map(|(c, (_, z))| (z - c.z) / (t_final - half));
        let end = self.last.map_or([0.0; 3], |o| o.position);
        let start = self.start.unwrap_or(end);
        let (dx, dy) = (end[0] - start[0], end[1] - start[1]);
        let displacement = dx.hypot(dy);
        // as analysis::lateral_displacement and analysis::glide_ratio, between the release
        // and the final point
        let drop = start[2] - end[2];
        let impact = self
            .impact
            .filter(|_| termination.is_event(crate::event::GROUND));
        FlightSummary {
            termination: termination.kind(),
            event: termination.event_name().map(str::to_string),
            error: termination.failure().map(ToString::to_string),
            t_final_s: t_final,
            final_position_m: end,
            impact_x_m: impact.map(|o| o.position[0]),
            impact_y_m: impact.map(|o| o.position[1]),
            impact_t_s: impact.map(|o| o.t),
            impact_speed_m_s: impact.map(|o| {
                let v = o.velocity;
                (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
            }),
            mean_rotation_rate_rev_s: rotation,
            mean_coning_angle_deg: coning,
            descent_rate_m_s: descent,
            horizontal_displacement_m: displacement,
            lateral_direction_deg: (displacement > 0.0).then(|| dy.atan2(dx).to_degrees()),
            glide_ratio: (drop > 0.0).then(|| displacement / drop),
            miss_distance_m: self.target.map(|[x, y]| (end[0] - x).hypot(end[1] - y)),
            rhs_evaluations: stats.rhs_evaluations,
            steps: stats.steps,
            wall_time_s: stats.wall_time_s,
            notes: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis;

    #[test]
    fn the_sampled_summary_is_the_window_analysis_of_the_trajectory_to_round_off() {
        let s = crate::scenario::Scenario::preset("case1")
            .unwrap()
            .with_overrides(&["run.duration_s=4.0", "run.output_interval_s=0.01"])
            .unwrap();
        let run = crate::simulation::simulate(&s).unwrap();
        let tr = &run.trajectory;
        let sum = run.summary();
        let col = |c: Column| tr.column(c).unwrap();
        let t = col(Column::T);
        let tf = *t.last().unwrap();
        assert_eq!(sum.t_final_s, tf);
        let rot = analysis::window_slope(t, col(Column::Phi), 0.5 * tf, tf).unwrap();
        assert_eq!(
            sum.mean_rotation_rate_rev_s,
            Some(rot / std::f64::consts::TAU)
        );
        let coning = analysis::window_mean(t, col(Column::Theta), 0.5 * tf, tf).unwrap();
        assert_eq!(sum.mean_coning_angle_deg, Some(coning.to_degrees()));
        let descent = analysis::window_slope(t, col(Column::Z), 0.5 * tf, tf).unwrap();
        assert_eq!(sum.descent_rate_m_s, Some(-descent));
        let (d, dir) = analysis::lateral_displacement(col(Column::X), col(Column::Y)).unwrap();
        assert_eq!(sum.horizontal_displacement_m, Some(d));
        assert_eq!(sum.lateral_direction_deg, Some(dir.to_degrees()));
        assert_eq!(
            sum.glide_ratio,
            analysis::glide_ratio(col(Column::X), col(Column::Y), col(Column::Z))
        );
        assert!(sum.mean_rotation_rate_rev_s.unwrap() > 1.0);
        // a reduced-model run has no x, y: no displacement, but the windows stand
        let reduced = crate::scenario::Scenario::preset("reduced")
            .unwrap()
            .with("run.duration_s", 4.0)
            .unwrap();
        let r = crate::simulation::simulate(&reduced).unwrap().summary();
        assert!(r.horizontal_displacement_m.is_none() && r.glide_ratio.is_none());
        assert!(r.descent_rate_m_s.unwrap() > 0.0);
    }

    /// Every step of a run, kept whole: the reference the pruned observer must match.
    #[derive(Default)]
    struct AllSteps(Vec<crate::observation::Observation>);
    impl crate::observer::Observer for AllSteps {
        fn wants_steps(&self) -> bool {
            true
        }
        fn step(&mut self, obs: &crate::observation::Observation) {
            self.0.push(*obs);
        }
    }

    #[test]
    fn the_flight_summary_is_the_window_analysis_of_every_step_and_agrees_with_the_samples() {
        let s = crate::scenario::Scenario::preset("case2")
            .unwrap()
            .with_overrides(&["run.duration_s=8.0", "run.output_interval_s=0.001"])
            .unwrap();
        let mut all = AllSteps::default();
        let run = crate::simulation::Simulation::new(&s)
            .observer(&mut all)
            .run()
            .unwrap();
        let f = &run.flight;
        let steps = &all.0;
        assert_eq!(
            steps.len() as u64,
            run.steps + 1,
            "the initial state and every step"
        );
        // the windows over every step, computed from the whole history (the observer keeps
        // running integrals from the release instead: the same trapezoids, to round-off)
        let t: Vec<f64> = steps.iter().map(|o| o.t).collect();
        let of = |g: fn(&crate::observation::Observation) -> f64| -> Vec<f64> {
            steps.iter().map(g).collect()
        };
        let tf = *t.last().unwrap();
        assert_eq!(f.t_final_s, tf);
        let w = |y: &[f64]| analysis::interval_mean(&t, y, 0.5 * tf, tf).unwrap();
        let z = of(|o| o.altitude());
        let zh = analysis::value_at(&t, &z, 0.5 * tf).unwrap();
        assert_close(
            windows(f),
            [
                w(&of(|o| o.coning_angle())),
                w(&of(|o| o.phi_dot())),
                (zh - z[z.len() - 1]) / (tf - 0.5 * tf),
            ],
            1e-12,
        );
        // displacement, direction and glide ratio between the release and the final point
        let x = run.trajectory.column(Column::X).unwrap();
        let y = run.trajectory.column(Column::Y).unwrap();
        let zc = run.trajectory.column(Column::Z).unwrap();
        let (d, dir) = analysis::lateral_displacement(x, y).unwrap();
        assert_eq!(f.horizontal_displacement_m, d);
        assert_eq!(f.lateral_direction_deg, Some(dir.to_degrees()));
        assert_eq!(f.glide_ratio, analysis::glide_ratio(x, y, zc));
        // the step windows agree with the 1-ms samples' over the same window, [4 s, 8 s] (the
        // rotation rate is the trapezoid of phi_dot over the steps, the samples' the slope of
        // phi, exact)
        let sampled = run.summary();
        let close = |a: Option<f64>, b: Option<f64>, rel: f64| {
            let (a, b) = (a.unwrap(), b.unwrap());
            assert!((a - b).abs() <= rel * b.abs(), "{a} against {b}");
        };
        close(
            f.mean_rotation_rate_rev_s,
            sampled.mean_rotation_rate_rev_s,
            1e-5,
        );
        close(f.mean_coning_angle_deg, sampled.mean_coning_angle_deg, 1e-4);
        close(f.descent_rate_m_s, sampled.descent_rate_m_s, 1e-5);
        assert!(f.miss_distance_m.is_none() && f.impact_t_s.is_none());
    }

    #[test]
    fn the_observer_holds_only_the_last_half_of_the_steps() {
        let mut o = SummaryObserver::default();
        let mut obs = crate::observation::Observation {
            t: 0.0,
            position: [0.0; 3],
            velocity: [0.0; 3],
            attitude: [0.0; 3],
            attitude_rate: [0.0; 3],
            body_rates: [0.0; 3],
        };
        for i in 0..=1000 {
            obs.t = f64::from(i) * 0.01;
            crate::observer::Observer::step(&mut o, &obs);
        }
        // steps at 5.00 ..= 10.00 and the one before 5.00
        assert_eq!(o.marks.len(), 502);
        assert!(o.marks[0].t < 5.0 && o.marks[1].t >= 5.0);
    }

    /// A synthetic flight of `n` steps of `dt` with smooth signals, its observer (planned to end
    /// at `planned` s) and the full record of its steps.
    fn synthetic(n: u32, dt: f64, planned: f64) -> (SummaryObserver, Vec<[f64; 4]>) {
        let mut o = SummaryObserver {
            planned_half: 0.5 * planned,
            ..SummaryObserver::default()
        };
        let mut all = Vec::with_capacity(n as usize + 1);
        for i in 0..=n {
            // uneven steps, as an adaptive integrator's
            let t = dt * (f64::from(i) + 0.3 * (f64::from(i) * 0.37).sin());
            let obs = crate::observation::Observation {
                t,
                position: [0.0, 0.0, 500.0 - 1.8 * t + 0.4 * (0.9 * t).sin()],
                velocity: [0.0, 0.0, -1.8 + 0.36 * (0.9 * t).cos()],
                attitude: [0.3 + 0.1 * (1.3 * t).sin(), 0.0, 0.0],
                attitude_rate: [0.0, 30.0 + 2.0 * (0.7 * t).cos(), 0.0],
                body_rates: [0.0; 3],
            };
            crate::observer::Observer::step(&mut o, &obs);
            all.push([t, obs.coning_angle(), obs.phi_dot(), obs.altitude()]);
        }
        (o, all)
    }

    /// The windows over the full record: theta's and phi_dot's means, and the descent rate.
    fn full_windows(all: &[[f64; 4]]) -> [f64; 3] {
        let col = |k: usize| all.iter().map(|r| r[k]).collect::<Vec<f64>>();
        let t = col(0);
        let tf = *t.last().unwrap();
        let m = |k: usize| analysis::interval_mean(&t, &col(k), 0.5 * tf, tf).unwrap();
        let z = col(3);
        let zh = analysis::value_at(&t, &z, 0.5 * tf).unwrap();
        [m(1), m(2), (zh - z[z.len() - 1]) / (0.5 * tf)]
    }

    fn windows(f: &FlightSummary) -> [f64; 3] {
        [
            f.mean_coning_angle_deg.unwrap().to_radians(),
            f.mean_rotation_rate_rev_s.unwrap() * std::f64::consts::TAU,
            f.descent_rate_m_s.unwrap(),
        ]
    }

    fn assert_close(got: [f64; 3], want: [f64; 3], rel: f64) {
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() <= rel * w.abs(), "{g} against {w} ({rel})");
        }
    }

    #[test]
    fn a_million_steps_are_summarised_in_bounded_memory_exactly_at_the_planned_end() {
        let (n, dt) = (1_000_000, 1e-3);
        // planned to end at the last step's time (the same expression as the steps')
        let tf = dt * (f64::from(n) + 0.3 * (f64::from(n) * 0.37).sin());
        let (o, all) = synthetic(n, dt, tf);
        assert!(o.at_planned_half.is_some());
        assert!(o.marks.len() <= MAX_MARKS, "{} marks", o.marks.len());
        assert!(o.marks.capacity() < 2 * MAX_MARKS, "{}", o.marks.capacity());
        assert!(o.stride > 1, "thinned");
        let f = o.finish(&Termination::EndTime, RunStats::default());
        // the same trapezoids summed in another order: round-off apart
        assert_close(windows(&f), full_windows(&all), 1e-12);
    }

    #[test]
    fn a_flight_ended_early_reads_its_window_off_the_thinned_marks() {
        let (n, dt) = (1_000_000, 1e-3);
        // planned for three times as long: an event ended it, so the window's start comes
        // from the marks, 64 or more steps apart by now
        let (o, all) = synthetic(n, dt, 3.0 * dt * f64::from(n));
        assert!(o.at_planned_half.is_none());
        assert!(o.stride >= 64, "stride {}", o.stride);
        let f = o.finish(&Termination::EndTime, RunStats::default());
        assert_close(windows(&f), full_windows(&all), 1e-9);
        // before thinning, an early end is exact to round-off
        let (o, all) = synthetic(3000, dt, 10.0);
        assert_eq!(o.stride, 1);
        let f = o.finish(&Termination::EndTime, RunStats::default());
        assert_close(windows(&f), full_windows(&all), 1e-12);
    }

    #[test]
    fn a_long_flight_the_ground_ends_agrees_with_the_window_over_every_step() {
        // a 300-s plan the ground ends near 225 s: about 24 k steps in the last half, more
        // than the marks hold, so the window's start is read off thinned marks
        let s = crate::scenario::Scenario::preset("baseline")
            .unwrap()
            .with_overrides(&[
                "run.duration_s=300.0",
                "run.output_interval_s=0",
                "run.ground_altitude_m=-180.0",
            ])
            .unwrap();
        let mut all = AllSteps::default();
        let run = crate::simulation::Simulation::new(&s)
            .observer(&mut all)
            .run()
            .unwrap();
        let f = &run.flight;
        assert!(
            run.termination.is_event(crate::event::GROUND),
            "{:?}",
            run.termination
        );
        assert!(f.t_final_s < 290.0 && f.impact_t_s == Some(f.t_final_s));
        let last_half = all.0.iter().filter(|o| o.t >= 0.5 * f.t_final_s).count();
        assert!(last_half > MAX_MARKS, "{last_half} steps in the last half");
        let rows: Vec<[f64; 4]> = all
            .0
            .iter()
            .map(|o| [o.t, o.coning_angle(), o.phi_dot(), o.altitude()])
            .collect();
        // thinned to every 8th step (about 40 ms apart), the Hermite start is off by 1.1e-9
        // relative (measured); the lanes and the scalar path agree only to 1e-7
        assert_close(windows(f), full_windows(&rows), 1e-8);
    }

    #[test]
    fn a_target_gives_the_miss_distance_of_the_final_point() {
        let s = crate::scenario::Scenario::preset("baseline")
            .unwrap()
            .with_overrides(&["run.duration_s=1.0"])
            .unwrap()
            .with(
                "controller",
                serde_json::json!({"kind": "passive", "target_x_m": 3.0, "target_y_m": 4.0}),
            )
            .unwrap();
        let run = crate::simulation::simulate(&s).unwrap();
        let [x, y, _] = run.flight.final_position_m;
        assert_eq!(run.flight.miss_distance_m, Some((x - 3.0).hypot(y - 4.0)));
        assert!(run.flight.miss_distance_m.unwrap() > 4.9);
        // the same point as the trajectory's last row
        let xs = run.trajectory.column(Column::X).unwrap();
        assert_eq!(x, xs[xs.len() - 1]);
    }
}
