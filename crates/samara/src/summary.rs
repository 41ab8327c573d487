//! Headline numbers of one run.

use serde::{Deserialize, Serialize};

use crate::analysis;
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
}

/// The observer that builds a [`FlightSummary`]: it keeps (t, theta, phi_dot, z) of the steps
/// that can still fall in the last half of the flight (steps before half the current time are
/// dropped as the flight goes on, so it holds at most about half the steps, none of the
/// trajectory), the release and the latest point, and the ground event.
#[derive(Debug, Clone, Default)]
pub struct SummaryObserver {
    history: std::collections::VecDeque<[f64; 4]>,
    start: Option<[f64; 3]>,
    last: Option<crate::observation::Observation>,
    impact: Option<crate::observation::Observation>,
    target: Option<[f64; 2]>,
}

impl crate::observer::Observer for SummaryObserver {
    fn wants_steps(&self) -> bool {
        true
    }
    fn step(&mut self, obs: &crate::observation::Observation) {
        if self.start.is_none() {
            self.start = Some(obs.position);
        }
        // the window of the summary is [t / 2, t] for the final t, which only grows: a step
        // before half the current time is never in it again, except the last one before it
        // (for the interpolation at the window's start)
        let half = 0.5 * obs.t;
        while self.history.len() >= 2 && self.history[1][0] < half {
            self.history.pop_front();
        }
        self.history
            .push_back([obs.t, obs.coning_angle(), obs.phi_dot(), obs.altitude()]);
        self.last = Some(*obs);
    }
    fn event(&mut self, record: &crate::event::EventRecord) {
        if record.name == crate::event::GROUND && self.impact.is_none() {
            self.impact = Some(record.observation);
        }
    }
}

impl SummaryObserver {
    /// An observer for a flight of `scenario`: its `[controller]` target, if any, gives the
    /// miss distance.
    pub fn for_scenario(scenario: &crate::scenario::Scenario) -> Self {
        Self {
            target: scenario
                .controller
                .as_ref()
                .map(|c| [c.target_x_m, c.target_y_m]),
            ..Self::default()
        }
    }

    /// The summary, given how the run ended and its counters.
    pub fn finish(&self, termination: &Termination, stats: RunStats) -> FlightSummary {
        let (t, h): (Vec<f64>, &std::collections::VecDeque<[f64; 4]>) =
            (self.history.iter().map(|r| r[0]).collect(), &self.history);
        let col = |k: usize| h.iter().map(|r| r[k]).collect::<Vec<f64>>();
        let t_final = t.last().copied().unwrap_or(0.0);
        let half = 0.5 * t_final;
        // exactly [t_final / 2, t_final], whatever the steps' times
        let coning = analysis::interval_mean(&t, &col(1), half, t_final).map(f64::to_degrees);
        let rotation =
            analysis::interval_mean(&t, &col(2), half, t_final).map(|w| w / std::f64::consts::TAU);
        let z = col(3);
        let descent = match (
            analysis::value_at(&t, &z, half),
            analysis::value_at(&t, &z, t_final),
        ) {
            (Some(a), Some(b)) if t_final > half => Some((a - b) / (t_final - half)),
            _ => None,
        };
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
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sampled_summary_is_the_window_analysis_of_the_trajectory_bit_for_bit() {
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
        // the windows over every step, computed from the whole history (the observer drops
        // the steps of the first half as it goes: the same numbers, bit for bit)
        let t: Vec<f64> = steps.iter().map(|o| o.t).collect();
        let of = |g: fn(&crate::observation::Observation) -> f64| -> Vec<f64> {
            steps.iter().map(g).collect()
        };
        let tf = *t.last().unwrap();
        assert_eq!(f.t_final_s, tf);
        let w = |y: &[f64]| analysis::interval_mean(&t, y, 0.5 * tf, tf).unwrap();
        assert_eq!(
            f.mean_coning_angle_deg,
            Some(w(&of(|o| o.coning_angle())).to_degrees())
        );
        assert_eq!(
            f.mean_rotation_rate_rev_s,
            Some(w(&of(|o| o.phi_dot())) / std::f64::consts::TAU)
        );
        let z = of(|o| o.altitude());
        let zh = analysis::value_at(&t, &z, 0.5 * tf).unwrap();
        assert_eq!(
            f.descent_rate_m_s,
            Some((zh - z[z.len() - 1]) / (tf - 0.5 * tf))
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
        assert_eq!(o.history.len(), 502);
        assert!(o.history[0][0] < 5.0 && o.history[1][0] >= 5.0);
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
