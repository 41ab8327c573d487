//! The moving mass as hardware moves it: travel 0 to R_ub on the rail, a maximum rail speed
//! and acceleration, commands taken at the control sample times only.
//!
//! At each sample the servo takes the commanded position (clamped to the travel) and plans the
//! time-optimal move from where the mass is, at the speed it has, to rest at the command:
//! full acceleration, a cruise at the speed limit if there is room, full braking (a trapezoid
//! or a triangle in speed; a mass moving away from the command brakes through zero first).
//! Between samples the mass follows that plan exactly ([`MassLaw::Phased`]); the next sample
//! replans from the plan's state. Every plan starts at a state from which braking stops the
//! mass inside the travel and ends at rest on a point of the travel, so the position never
//! leaves it, the speed never exceeds the limit and the acceleration never exceeds its
//! limit (property-tested).
//!
//! The servo and its constant-acceleration kinematics are samara's, not the thesis's (its
//! manoeuvres, Eqs 4-1 to 4-3, prescribe the mass position directly).

use crate::actuator::MassLaw;

/// The limits of the rail hardware.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailLimits {
    /// Travel: the mass moves in [0, travel] (m from Q).
    pub travel_m: f64,
    /// Maximum rail speed (m/s), > 0.
    pub max_speed_m_s: f64,
    /// Maximum rail acceleration (m/s^2), > 0.
    pub max_accel_m_s2: f64,
}

/// The rate-limited rail servo: its state (position and rate) at the last sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailServo {
    limits: RailLimits,
    s: f64,
    v: f64,
}

impl RailServo {
    /// A servo at rest at position `s0` (clamped to the travel).
    pub fn new(limits: RailLimits, s0: f64) -> Self {
        Self {
            limits,
            s: s0.clamp(0.0, limits.travel_m),
            v: 0.0,
        }
    }

    /// The limits.
    pub fn limits(&self) -> RailLimits {
        self.limits
    }

    /// Position (m) and rate (m/s) at the last sample.
    pub fn state(&self) -> (f64, f64) {
        (self.s, self.v)
    }

    /// Plans the move from the current state at `t_start` towards `command` (m, clamped to
    /// the travel), and advances the servo's state to `t_end` along it. Returns the law of
    /// the mass on [t_start, t_end].
    ///
    /// A plan whose phases round-off cannot represent (an acceleration so large that a phase
    /// is shorter than the spacing of floating-point times at `t_start`), and which would
    /// therefore leave the travel, is replaced by holding the mass where it is: whatever the
    /// limits, the position never leaves [0, travel].
    pub fn command(&mut self, t_start: f64, t_end: f64, command: f64) -> MassLaw {
        let mut law = plan(self.limits, t_start, self.s, self.v, command);
        if !stays_on_rail(&law, self.limits.travel_m, t_end) {
            law = MassLaw::hold(self.s);
        }
        let (s, v) = law.eval(t_end, 0.0, 0.0);
        // round-off never walks the state out of the travel or over the speed limit
        let l = self.limits;
        self.s = s.clamp(0.0, l.travel_m);
        self.v = v.clamp(-l.max_speed_m_s, l.max_speed_m_s);
        law
    }
}

/// Whether `law` keeps the mass within [0, `travel`] (to 1e-9 of it) from its start to `t_end`:
/// the position at every phase's end, at every turning point inside a phase and at `t_end`,
/// in the arithmetic of [`MassLaw::eval`].
fn stays_on_rail(law: &MassLaw, travel: f64, t_end: f64) -> bool {
    let MassLaw::Phased {
        t0,
        s0,
        v0,
        accel,
        until,
    } = *law
    else {
        return true;
    };
    let tol = 1e-9 * travel.max(1e-3);
    let on = |s: f64| s.is_finite() && (-tol..=travel + tol).contains(&s);
    let (mut s, mut v, mut from) = (s0, v0, t0);
    if !on(s) {
        return false;
    }
    for (a, end) in accel.into_iter().zip(until) {
        let dt = (t_end.min(end) - from).max(0.0);
        // a turning point inside the phase: the mass's farthest position in it
        if a != 0.0 && v * a < 0.0 && -v / a < dt {
            let tv = -v / a;
            if !on(s + v * tv + 0.5 * a * tv * tv) {
                return false;
            }
        }
        s += v * dt + 0.5 * a * dt * dt;
        v += a * dt;
        from = from.max(end);
        if !on(s) {
            return false;
        }
    }
    on(s + v * (t_end - from).max(0.0))
}

/// The time-optimal rest-to-rest-or-moving plan from (s0, v0) at t0 to rest at `command`.
fn plan(l: RailLimits, t0: f64, s0: f64, v0: f64, command: f64) -> MassLaw {
    let c = command.clamp(0.0, l.travel_m);
    let (a_max, v_max) = (l.max_accel_m_s2, l.max_speed_m_s);
    // where the mass stops if it brakes now
    let stop = s0 + v0 * v0.abs() / (2.0 * a_max);
    let gap = c - stop;
    if gap.abs() <= 1e-15 * l.travel_m.max(1e-3) {
        // braking lands on the command: one phase
        let t_b = t0 + v0.abs() / a_max;
        return MassLaw::Phased {
            t0,
            s0,
            v0,
            accel: [-v0.signum() * a_max, 0.0, 0.0],
            until: [t_b, t_b, t_b],
        };
    }
    let dir = gap.signum();
    // speed towards the command (negative: moving away) and distance to go along dir
    let u0 = dir * v0;
    let dist = dir * (c - s0);
    // accelerate from u0 to u_p, brake from u_p to 0: (2 u_p^2 - u0^2) / (2 a) = dist
    let u_peak = ((2.0 * a_max * dist + u0 * u0) / 2.0).max(0.0).sqrt();
    let (t1, t2, t3) = if u_peak > v_max {
        let cruise = dist - (2.0 * v_max * v_max - u0 * u0) / (2.0 * a_max);
        (
            (v_max - u0) / a_max,
            (cruise / v_max).max(0.0),
            v_max / a_max,
        )
    } else {
        ((u_peak - u0).max(0.0) / a_max, 0.0, u_peak / a_max)
    };
    MassLaw::Phased {
        t0,
        s0,
        v0,
        accel: [dir * a_max, 0.0, -dir * a_max],
        until: [t0 + t1, t0 + t1 + t2, t0 + t1 + t2 + t3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn limits() -> RailLimits {
        RailLimits {
            travel_m: 0.041,
            max_speed_m_s: 0.05,
            max_accel_m_s2: 0.5,
        }
    }

    #[test]
    fn a_long_move_is_a_trapezoid_that_arrives_at_rest() {
        let l = limits();
        let law = plan(l, 1.0, 0.0, 0.0, 0.04);
        // 0.1 s to reach 0.05 m/s covering 2.5 mm, the same braking, 35 mm cruising in 0.7 s
        let (s, v) = law.eval(1.0 + 0.1 + 0.7 + 0.1, 0.0, 0.0);
        assert!((s - 0.04).abs() < 1e-12 && v.abs() < 1e-12, "{s} {v}");
        let (s, v) = law.eval(1.5, 0.0, 0.0);
        assert!((v - 0.05).abs() < 1e-12);
        assert!((s - (0.0025 + 0.05 * 0.4)).abs() < 1e-12);
        let (s, v) = law.eval(5.0, 0.0, 0.0);
        assert!(
            (s - 0.04).abs() < 1e-12 && v.abs() < 1e-12,
            "at rest after: {s} {v}"
        );
    }

    #[test]
    fn a_mass_moving_away_brakes_through_zero_and_comes_back() {
        let l = limits();
        let law = plan(l, 0.0, 0.02, 0.03, 0.01);
        let (s, v) = law.eval(10.0, 0.0, 0.0);
        assert!((s - 0.01).abs() < 1e-12 && v.abs() < 1e-12);
        // it first goes on to where braking stops it: 0.02 + 0.03^2 / 1.0
        let (s, _) = law.eval(0.06, 0.0, 0.0);
        assert!((s - 0.0209).abs() < 1e-12, "{s}");
    }

    /// Issue 28, N5: an acceleration of 1e18 m/s^2 sampled every 1000 s makes phases shorter
    /// than the spacing of times at t = 3.4 s; the mass still never leaves the rail.
    #[test]
    fn an_absurd_acceleration_never_takes_the_mass_off_the_rail() {
        let l = RailLimits {
            travel_m: 0.041,
            max_speed_m_s: 0.1,
            max_accel_m_s2: 1e18,
        };
        for start in [0.0, 3.4263, 1e3, 1e6] {
            let mut servo = RailServo::new(l, 0.0);
            for (k, c) in [0.041, 0.0, 0.03, 0.041, 0.01].into_iter().enumerate() {
                let (t0, t1) = (start + 1000.0 * k as f64, start + 1000.0 * (k + 1) as f64);
                let law = servo.command(t0, t1, c);
                for j in 0..=1000 {
                    let t = t0 + (t1 - t0) * (j as f64 / 1000.0).powi(3);
                    let (s, _) = law.eval(t, 0.0, 0.0);
                    assert!((-1e-12..=0.041 + 1e-12).contains(&s), "s = {s} at {t}");
                }
                let (s, v) = servo.state();
                assert!((0.0..=0.041).contains(&s) && v.abs() <= 0.1);
            }
        }
    }

    proptest! {
        /// Whatever the commands and the sample period, the mass stays on the rail, under the
        /// speed limit and (by finite differences of the rate) under the acceleration limit.
        #[test]
        fn limits_are_never_exceeded(
            commands in proptest::collection::vec(-0.02f64..0.07, 1..40),
            period in 0.002f64..0.2,
            v_max in 0.005f64..0.5,
            a_max in 0.05f64..20.0,
        ) {
            let l = RailLimits { travel_m: 0.041, max_speed_m_s: v_max, max_accel_m_s2: a_max };
            let mut servo = RailServo::new(l, 0.0);
            let n = 25;
            for (k, &c) in commands.iter().enumerate() {
                let (t0, t1) = (k as f64 * period, (k + 1) as f64 * period);
                let law = servo.command(t0, t1, c);
                let mut prev: Option<(f64, f64)> = None;
                for j in 0..=n {
                    let t = t0 + period * j as f64 / n as f64;
                    let (s, v) = law.eval(t, 0.0, 0.0);
                    prop_assert!((-1e-12..=0.041 + 1e-12).contains(&s), "s = {s}");
                    prop_assert!(v.abs() <= v_max * (1.0 + 1e-9), "v = {v}");
                    if let Some((tp, vp)) = prev {
                        let a = (v - vp) / (t - tp);
                        prop_assert!(a.abs() <= a_max * (1.0 + 1e-6), "a = {a}");
                    }
                    prev = Some((t, v));
                }
                // the state carried to the next sample is the plan's
                let (s, v) = servo.state();
                let (se, ve) = law.eval(t1, 0.0, 0.0);
                prop_assert!((s - se).abs() < 1e-12 && (v - ve).abs() < 1e-12);
            }
        }
    }
}
