//! Moving-mass profiles s(t), s'(t) (thesis section 4.3, eqs 4-1 to 4-4) and user-programmed
//! sequences of ramps and holds.
//!
//! A profile lists its breakpoints (times where s' jumps or the law changes); the propagator
//! restarts the integrator at each one, and asks the profile for the smooth [`MassLaw`] that
//! holds until the next. State-driven laws (Case 4 reads phi) latch what they need from the
//! state at the start of their segment, so each segment's right-hand side is a pure function.

use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

use crate::control::Actuator;
use crate::observation::Observation;
use crate::validate::InvalidValue;

/// One linear move of a programmed profile: starting at `at_s`, the mass travels linearly from
/// wherever it is to `to_m` in `over_s` seconds, then holds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Move {
    /// Start time of the move (s).
    pub at_s: f64,
    /// Rail position at the end of the move (m from Q).
    pub to_m: f64,
    /// Duration of the move (s), > 0.
    pub over_s: f64,
}

/// How the moving mass travels along the rail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum MovingMassProfile {
    /// The mass stays at s = 0 (the seed centre).
    #[default]
    None,
    /// Case 1, simple sinusoid (eq 4-1): s = -R_ub sin(t - t1 + pi/2) + R_ub for t >= t1.
    Case1 {
        /// Trigger time t1 (s).
        t1_s: f64,
        /// Amplitude R_ub (m); the rail reaches 2 R_ub. Table 4-4: l = 0.012 m.
        r_ub_m: f64,
    },
    /// Case 2, optimal positional displacement (eq 4-2): ramp to R_ub over T1, hold until t2,
    /// ramp back to 0 over T2.
    Case2 {
        /// Trigger time t1 (s).
        t1_s: f64,
        /// Upper rail bound R_ub (m). Table 4-7: 3l = 0.036 m.
        r_ub_m: f64,
        /// Ramp-up time T1 (s). Table 4-7: 2 s.
        ramp_up_s: f64,
        /// Ramp-down time T2 (s). Table 4-7: 0.1 s.
        ramp_down_s: f64,
        /// t2 - t1 (s). Table 4-7: 5 s.
        t2_after_t1_s: f64,
    },
    /// Case 3, two-step mass shift (eq 4-3): ramp to R_ub over T1, hold until t2, ramp to
    /// R_final over T2 and stay.
    Case3 {
        /// Trigger time t1 (s).
        t1_s: f64,
        /// Upper rail bound R_ub (m). Table 4-8: l/2 + 0.9a = 0.0375 m.
        r_ub_m: f64,
        /// Final position R_final (m). Table 4-8: l/2 + 0.5a = 0.0235 m.
        r_final_m: f64,
        /// Ramp-up time T1 (s). Table 4-8: 2 s.
        ramp_up_s: f64,
        /// Ramp-down time T2 (s). Table 4-8: 2 s.
        ramp_down_s: f64,
        /// t2 - t1 (s). Table 4-8: T1 + 3 s = 5 s.
        t2_after_t1_s: f64,
        /// Use the ramp exactly as printed, R_ub - (R_final - R_ub)(t - t2)/T2, which runs away
        /// from R_final and then jumps (model notes, erratum 4). Default false: the ramp from
        /// R_ub down to R_final.
        #[serde(default)]
        printed_ramp: bool,
    },
    /// Case 4, sinusoidal resonance with the rotation (eq 4-4):
    /// s = -R_ub sin(phi - phi1 + pi/2) + R_ub for t >= t1, with phi1 = phi(t1).
    Case4 {
        /// Trigger time t1 (s).
        t1_s: f64,
        /// Amplitude R_ub (m). Table 4-9: l/2 = 0.006 m.
        r_ub_m: f64,
    },
    /// A programmed sequence of linear moves and holds, starting at `start_m`.
    Programmed {
        /// Position at t = 0 (m).
        #[serde(default)]
        start_m: f64,
        /// Moves in time order; they may not overlap.
        #[serde(default)]
        moves: Vec<Move>,
    },
}

/// The smooth law that holds between two breakpoints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassLaw {
    /// s = s0 + slope (t - t0).
    Linear {
        /// Reference time (s).
        t0: f64,
        /// Position at t0 (m).
        s0: f64,
        /// Velocity (m/s).
        slope: f64,
    },
    /// Eq 4-1: s = -R_ub sin(t - t1 + pi/2) + R_ub.
    TimeSine {
        /// t1 (s).
        t1: f64,
        /// R_ub (m).
        r_ub: f64,
    },
    /// Eq 4-4: s = -R_ub sin(phi - phi1 + pi/2) + R_ub, s' = -R_ub cos(phi - phi1 + pi/2) phi'.
    PhaseSine {
        /// phi1 = phi(t1) (rad).
        phi1: f64,
        /// R_ub (m).
        r_ub: f64,
    },
    /// A rate-limited move (see `guidance::rail`): from s0, s'0 at t0, constant accelerations
    /// `accel[i]` until the times `until[i]` (ascending), then s'' = 0.
    Phased {
        /// Start time (s).
        t0: f64,
        /// Position at t0 (m).
        s0: f64,
        /// Rate at t0 (m/s).
        v0: f64,
        /// Acceleration of each phase (m/s^2).
        accel: [f64; 3],
        /// End time of each phase (s), ascending, >= t0.
        until: [f64; 3],
    },
}

impl MassLaw {
    /// The mass held still at `s` (m).
    pub fn hold(s: f64) -> Self {
        MassLaw::Linear {
            t0: 0.0,
            s0: s,
            slope: 0.0,
        }
    }

    /// A linear move from `from` (m) at `t_start` to `to` (m) at `t_end` (s).
    pub fn ramp(t_start: f64, t_end: f64, from: f64, to: f64) -> Self {
        MassLaw::Linear {
            t0: t_start,
            s0: from,
            slope: (to - from) / (t_end - t_start),
        }
    }

    /// Position s (m) and rate s' (m/s) at time t with revolution angle phi and rate phi_dot.
    /// The sinusoids take their sine and cosine from [`crate::trig::sin_cos`], the same code
    /// as the lanes' [`MassLaw::eval_lanes`], so a lane and the scalar path agree bit for bit.
    #[inline(always)]
    pub fn eval(&self, t: f64, phi: f64, phi_dot: f64) -> (f64, f64) {
        let trig = match self.phase(t, phi) {
            Some(x) => crate::trig::sin_cos(x),
            None => (0.0, 1.0),
        };
        self.eval_with(t, phi_dot, trig)
    }

    /// [`MassLaw::eval`] of every lane: `laws[l]` at `(t[l], phi[l], phi_dot[l])`, the sines
    /// of the sinusoidal laws taken together by one [`crate::trig::sin_cos_lanes`]; each lane
    /// gets the bits [`MassLaw::eval`] gives it alone.
    #[inline(always)]
    pub fn eval_lanes<const N: usize>(
        laws: &[MassLaw; N],
        t: &[f64; N],
        phi: &[f64; N],
        phi_dot: &[f64; N],
    ) -> ([f64; N], [f64; N]) {
        let phases: [Option<f64>; N] = std::array::from_fn(|l| laws[l].phase(t[l], phi[l]));
        let mut sn = [0.0; N];
        let mut cs = [1.0; N];
        if phases.iter().any(Option::is_some) {
            (sn, cs) =
                crate::trig::sin_cos_lanes(std::array::from_fn(|l| phases[l].unwrap_or(0.0)));
        }
        let mut s = [0.0; N];
        let mut s_dot = [0.0; N];
        for l in 0..N {
            let trig = if phases[l].is_some() {
                (sn[l], cs[l])
            } else {
                (0.0, 1.0)
            };
            (s[l], s_dot[l]) = laws[l].eval_with(t[l], phi_dot[l], trig);
        }
        (s, s_dot)
    }

    /// The argument of a sinusoidal law's sine at (t, phi): t - t1 + pi/2 (eq 4-1) or
    /// phi - phi1 + pi/2 (eq 4-4); None for the other laws.
    #[inline(always)]
    fn phase(&self, t: f64, phi: f64) -> Option<f64> {
        match *self {
            MassLaw::TimeSine { t1, .. } => Some(t - t1 + FRAC_PI_2),
            MassLaw::PhaseSine { phi1, .. } => Some(phi - phi1 + FRAC_PI_2),
            _ => None,
        }
    }

    /// (s, s') at time t and revolution rate phi_dot, given (sin, cos) of the law's
    /// [`MassLaw::phase`] (ignored by the laws without one).
    #[inline(always)]
    fn eval_with(&self, t: f64, phi_dot: f64, (sn, cs): (f64, f64)) -> (f64, f64) {
        match *self {
            MassLaw::Linear { t0, s0, slope } => (s0 + slope * (t - t0), slope),
            // eq 4-1
            MassLaw::TimeSine { r_ub, .. } => (-r_ub * sn + r_ub, -r_ub * cs),
            // eq 4-4, s' by the chain rule (model notes, item 5)
            MassLaw::PhaseSine { r_ub, .. } => (-r_ub * sn + r_ub, -r_ub * cs * phi_dot),
            MassLaw::Phased {
                t0,
                s0,
                v0,
                accel,
                until,
            } => {
                let (mut s, mut v, mut from) = (s0, v0, t0);
                for (a, end) in accel.into_iter().zip(until) {
                    let dt = (t.min(end) - from).max(0.0);
                    s += v * dt + 0.5 * a * dt * dt;
                    v += a * dt;
                    from = from.max(end);
                }
                (s + v * (t - from).max(0.0), v)
            }
        }
    }

    /// True if the law reads the state (phi).
    pub fn reads_state(&self) -> bool {
        matches!(self, MassLaw::PhaseSine { .. })
    }
}

/// Two times closer than this, relative to max(1, |t|), are one instant: the round-off of
/// decimal times (`3.4263 + 2.0` against `5.4263`). Breakpoints that close merge, moves that
/// touch within it are accepted, and the propagator skips boundaries that close to a segment's
/// start.
pub const TIME_ROUND_OFF: f64 = 1e-12;

/// The shortest move, relative to max(1, |t|) at its start: a faster one is closer to a jump
/// than the integrator can resolve in time, and its impulse on the rotation (the mass's
/// momentum handed to the vehicle) would be lost. Moves down to this are integrated in equal
/// sub-steps (`integrator::TINY_SEGMENT`).
pub const SHORTEST_MOVE: f64 = 1e-11;

/// Fails unless a move of `duration` (s) starting at `start` (s) is at least [`SHORTEST_MOVE`].
fn resolvable(key: &str, duration: f64, start: f64) -> Result<(), InvalidValue> {
    let min = SHORTEST_MOVE * start.abs().max(1.0);
    crate::validate::check(
        key,
        duration,
        duration.is_finite() && duration >= min,
        &format!(
            ">= {} s: a move starting at t = {} s must last at least 1e-11 max(1, t) for the \
             integrator to resolve it",
            crate::validate::bound_at_or_above(min),
            crate::validate::compact(start)
        ),
    )
}

/// True if `a` and `b` are the same instant up to [`TIME_ROUND_OFF`].
pub fn same_instant(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_ROUND_OFF * a.abs().max(b.abs()).max(1.0)
}

/// A moving-mass profile as an [`Actuator`]: its breakpoints and pieces computed once (so a
/// programme of n moves costs O(n log n) to fly, not O(n^2)), and the law of each segment from
/// the profile (Case 4 latches phi1 from the observation at t1).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileActuator {
    profile: MovingMassProfile,
    breakpoints: Vec<f64>,
    pieces: Option<Vec<Piece>>,
}

impl ProfileActuator {
    /// The actuator of `profile`.
    pub fn new(profile: MovingMassProfile) -> Self {
        let pieces = profile.pieces();
        let breakpoints = profile.breakpoints_of(pieces.as_deref());
        Self {
            profile,
            breakpoints,
            pieces,
        }
    }

    /// The profile driven.
    pub fn profile(&self) -> &MovingMassProfile {
        &self.profile
    }
}

impl Actuator<MassLaw> for ProfileActuator {
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let k = self.breakpoints.partition_point(|&b| b <= t);
        self.breakpoints.get(k).copied()
    }

    fn input(&mut self, t_start: f64, t_end: f64, obs: &Observation) -> MassLaw {
        self.profile
            .law_in(self.pieces.as_deref(), t_start, t_end, obs.phi())
    }
}

/// A piece of a piecewise-linear profile: s = s0 + slope (t - start) on [start, end), ending at
/// s1 (kept exactly, not recomputed from the slope, so a 1e-12-s ramp still ends on its value).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start: f64,
    end: f64,
    s0: f64,
    s1: f64,
    slope: f64,
}

/// The piece holding time `t` among pieces sorted by start (a binary search).
fn piece_at(pieces: &[Piece], t: f64) -> Option<Piece> {
    let k = pieces.partition_point(|p| p.start <= t);
    let p = pieces.get(k.checked_sub(1)?)?;
    (t < p.end).then_some(*p)
}

impl MovingMassProfile {
    /// This profile as an actuator for the propagator.
    pub fn actuator(&self) -> ProfileActuator {
        ProfileActuator::new(self.clone())
    }

    /// The thesis's Case 2 parameters (Table 4-7) with trigger `t1_s`.
    pub fn case2_thesis(t1_s: f64) -> Self {
        MovingMassProfile::Case2 {
            t1_s,
            r_ub_m: 0.036,
            ramp_up_s: 2.0,
            ramp_down_s: 0.1,
            t2_after_t1_s: 5.0,
        }
    }

    /// The thesis's Case 3 parameters (Table 4-8) with trigger `t1_s`.
    pub fn case3_thesis(t1_s: f64) -> Self {
        MovingMassProfile::Case3 {
            t1_s,
            r_ub_m: 0.0375,
            r_final_m: 0.0235,
            ramp_up_s: 2.0,
            ramp_down_s: 2.0,
            t2_after_t1_s: 5.0,
            printed_ramp: false,
        }
    }

    /// Piecewise-linear pieces for the ramp-and-hold profiles, sorted by start; None for the
    /// others.
    fn pieces(&self) -> Option<Vec<Piece>> {
        let inf = f64::INFINITY;
        let ramp = |start: f64, dur: f64, from: f64, to: f64| Piece {
            start,
            end: start + dur,
            s0: from,
            s1: to,
            slope: (to - from) / dur,
        };
        let hold = |start: f64, end: f64, at: f64| Piece {
            start,
            end,
            s0: at,
            s1: at,
            slope: 0.0,
        };
        match *self {
            MovingMassProfile::Case2 {
                t1_s,
                r_ub_m,
                ramp_up_s,
                ramp_down_s,
                t2_after_t1_s,
            } => {
                // eq 4-2
                let t2 = t1_s + t2_after_t1_s;
                Some(vec![
                    hold(-inf, t1_s, 0.0),
                    ramp(t1_s, ramp_up_s, 0.0, r_ub_m),
                    hold(t1_s + ramp_up_s, t2, r_ub_m),
                    ramp(t2, ramp_down_s, r_ub_m, 0.0),
                    hold(t2 + ramp_down_s, inf, 0.0),
                ])
            }
            MovingMassProfile::Case3 {
                t1_s,
                r_ub_m,
                r_final_m,
                ramp_up_s,
                ramp_down_s,
                t2_after_t1_s,
                printed_ramp,
            } => {
                // eq 4-3; the printed ramp's sign is erratum 4 of the model notes
                let t2 = t1_s + t2_after_t1_s;
                let down_to = if printed_ramp {
                    r_ub_m - (r_final_m - r_ub_m)
                } else {
                    r_final_m
                };
                Some(vec![
                    hold(-inf, t1_s, 0.0),
                    ramp(t1_s, ramp_up_s, 0.0, r_ub_m),
                    hold(t1_s + ramp_up_s, t2, r_ub_m),
                    ramp(t2, ramp_down_s, r_ub_m, down_to),
                    hold(t2 + ramp_down_s, inf, r_final_m),
                ])
            }
            MovingMassProfile::Programmed { start_m, ref moves } => {
                let mut out = Vec::with_capacity(2 * moves.len() + 1);
                let mut at = start_m;
                let mut t = -inf;
                for mv in moves {
                    out.push(hold(t, mv.at_s, at));
                    out.push(ramp(mv.at_s, mv.over_s, at, mv.to_m));
                    at = mv.to_m;
                    t = mv.at_s + mv.over_s;
                }
                out.push(hold(t, inf, at));
                // moves that touch within round-off may start a hair before the last ended
                out.sort_by(|a, b| a.start.total_cmp(&b.start));
                Some(out)
            }
            _ => None,
        }
    }

    /// Times where the law changes (s' jumps), sorted, with times within [`TIME_ROUND_OFF`] of
    /// each other merged into the first.
    pub fn breakpoints(&self) -> Vec<f64> {
        self.breakpoints_of(self.pieces().as_deref())
    }

    fn breakpoints_of(&self, pieces: Option<&[Piece]>) -> Vec<f64> {
        let mut out: Vec<f64> = match (self, pieces) {
            (MovingMassProfile::None, _) => vec![],
            (MovingMassProfile::Case1 { t1_s, .. } | MovingMassProfile::Case4 { t1_s, .. }, _) => {
                vec![*t1_s]
            }
            (_, pieces) => pieces
                .unwrap_or_default()
                .iter()
                .map(|p| p.start)
                .filter(|t| t.is_finite())
                .collect(),
        };
        out.sort_by(f64::total_cmp);
        out.dedup_by(|later, kept| same_instant(*later, *kept));
        out
    }

    /// The law valid on the segment [t_start, t_end) between consecutive breakpoints, given the
    /// revolution angle phi at t_start (Case 4 latches phi1 = phi(t1) from it).
    pub fn law_on(&self, t_start: f64, t_end: f64, phi_at_start: f64) -> MassLaw {
        self.law_in(self.pieces().as_deref(), t_start, t_end, phi_at_start)
    }

    /// [`MovingMassProfile::law_on`] with the pieces already built.
    fn law_in(
        &self,
        pieces: Option<&[Piece]>,
        t_start: f64,
        t_end: f64,
        phi_at_start: f64,
    ) -> MassLaw {
        let mid = if t_end.is_finite() {
            0.5 * (t_start + t_end)
        } else {
            t_start + 1.0
        };
        let rest = MassLaw::Linear {
            t0: 0.0,
            s0: 0.0,
            slope: 0.0,
        };
        match *self {
            MovingMassProfile::None => rest,
            MovingMassProfile::Case1 { t1_s, r_ub_m } => {
                if mid < t1_s {
                    rest
                } else {
                    MassLaw::TimeSine {
                        t1: t1_s,
                        r_ub: r_ub_m,
                    }
                }
            }
            MovingMassProfile::Case4 { t1_s, r_ub_m } => {
                if mid < t1_s {
                    rest
                } else {
                    MassLaw::PhaseSine {
                        phi1: phi_at_start,
                        r_ub: r_ub_m,
                    }
                }
            }
            _ => match pieces.and_then(|p| piece_at(p, mid)) {
                None => rest,
                Some(p) => MassLaw::Linear {
                    t0: if p.start.is_finite() { p.start } else { 0.0 },
                    s0: p.s0,
                    slope: p.slope,
                },
            },
        }
    }

    /// Position and rate of a time-driven profile at time t (for plots and tests; Case 4 is
    /// state-driven and gives its law with phi as the time-like argument `phi_for_case4`).
    pub fn eval_time_driven(
        &self,
        t: f64,
        phi_for_case4: f64,
        phi_dot_for_case4: f64,
    ) -> (f64, f64) {
        let pieces = self.pieces();
        let bps = self.breakpoints_of(pieces.as_deref());
        let k = bps.partition_point(|&b| b <= t);
        let start = if k == 0 {
            f64::NEG_INFINITY
        } else {
            bps[k - 1]
        };
        let end = bps.get(k).copied().unwrap_or(f64::INFINITY);
        let start_for_law = if start.is_finite() { start } else { t - 1.0 };
        let law = self.law_in(pieces.as_deref(), start_for_law, end, 0.0);
        law.eval(t, phi_for_case4, phi_dot_for_case4)
    }

    /// The smallest and largest rail positions the profile commands.
    pub fn position_range(&self) -> (f64, f64) {
        match *self {
            MovingMassProfile::None => (0.0, 0.0),
            MovingMassProfile::Case1 { r_ub_m, .. } | MovingMassProfile::Case4 { r_ub_m, .. } => {
                (0.0_f64.min(2.0 * r_ub_m), 0.0_f64.max(2.0 * r_ub_m))
            }
            _ => self
                .pieces()
                .unwrap_or_default()
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.s0).min(p.s1), hi.max(p.s0).max(p.s1))
                }),
        }
    }

    /// Checks the profile's own parameters and that it stays on the rail [0, `rail_end`],
    /// naming the key that puts it off (the position checks are exact: every commanded
    /// position is a value of the scenario, never a sum that round-off could push out).
    pub fn validate(&self, rail_end: f64) -> Result<(), InvalidValue> {
        use crate::validate::{check, compact, finite_at_least, positive};
        let k = |name: &str| format!("actuator.{name}");
        let rail = format!(
            "rail positions within [0, {}] m (l/2 + a)",
            compact(rail_end)
        );
        let on_rail = |key: &str, s: f64| check(key, s, (0.0..=rail_end).contains(&s), &rail);
        match self {
            MovingMassProfile::None => {}
            MovingMassProfile::Case1 { t1_s, r_ub_m }
            | MovingMassProfile::Case4 { t1_s, r_ub_m } => {
                finite_at_least(&k("t1_s"), *t1_s, 0.0)?;
                positive(&k("r_ub_m"), *r_ub_m)?;
                // the sinusoid reaches 2 R_ub
                check(
                    &k("r_ub_m"),
                    *r_ub_m,
                    2.0 * r_ub_m <= rail_end,
                    &format!(
                        "(0, {}] m: the sinusoid reaches 2 r_ub_m, {rail}",
                        compact(0.5 * rail_end)
                    ),
                )?;
            }
            MovingMassProfile::Case2 {
                t1_s,
                r_ub_m,
                ramp_up_s,
                ramp_down_s,
                t2_after_t1_s,
            } => {
                finite_at_least(&k("t1_s"), *t1_s, 0.0)?;
                positive(&k("r_ub_m"), *r_ub_m)?;
                on_rail(&k("r_ub_m"), *r_ub_m)?;
                positive(&k("ramp_up_s"), *ramp_up_s)?;
                positive(&k("ramp_down_s"), *ramp_down_s)?;
                finite_at_least(&k("t2_after_t1_s"), *t2_after_t1_s, *ramp_up_s)?;
                resolvable(&k("ramp_up_s"), *ramp_up_s, *t1_s)?;
                resolvable(&k("ramp_down_s"), *ramp_down_s, t1_s + t2_after_t1_s)?;
            }
            MovingMassProfile::Case3 {
                t1_s,
                r_ub_m,
                r_final_m,
                ramp_up_s,
                ramp_down_s,
                t2_after_t1_s,
                printed_ramp,
            } => {
                finite_at_least(&k("t1_s"), *t1_s, 0.0)?;
                positive(&k("r_ub_m"), *r_ub_m)?;
                on_rail(&k("r_ub_m"), *r_ub_m)?;
                finite_at_least(&k("r_final_m"), *r_final_m, 0.0)?;
                on_rail(&k("r_final_m"), *r_final_m)?;
                positive(&k("ramp_up_s"), *ramp_up_s)?;
                positive(&k("ramp_down_s"), *ramp_down_s)?;
                finite_at_least(&k("t2_after_t1_s"), *t2_after_t1_s, *ramp_up_s)?;
                resolvable(&k("ramp_up_s"), *ramp_up_s, *t1_s)?;
                resolvable(&k("ramp_down_s"), *ramp_down_s, t1_s + t2_after_t1_s)?;
                if *printed_ramp {
                    // the printed ramp heads for 2 R_ub - R_final (erratum 4)
                    on_rail(&k("printed_ramp"), 2.0 * r_ub_m - r_final_m)?;
                }
            }
            MovingMassProfile::Programmed { start_m, moves } => {
                finite_at_least(&k("start_m"), *start_m, 0.0)?;
                on_rail(&k("start_m"), *start_m)?;
                let mut free_from = f64::NEG_INFINITY;
                for (i, mv) in moves.iter().enumerate() {
                    let key = |f: &str| format!("actuator.moves[{i}].{f}");
                    let lower = free_from.max(0.0);
                    check(
                        &key("at_s"),
                        mv.at_s,
                        mv.at_s.is_finite() && (mv.at_s >= lower || same_instant(mv.at_s, lower)),
                        &format!(
                            ">= {} s: moves must start at t >= 0, in order, without overlapping",
                            compact(lower)
                        ),
                    )?;
                    positive(&key("over_s"), mv.over_s)?;
                    resolvable(&key("over_s"), mv.over_s, mv.at_s)?;
                    finite_at_least(&key("to_m"), mv.to_m, 0.0)?;
                    on_rail(&key("to_m"), mv.to_m)?;
                    free_from = mv.at_s + mv.over_s;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lanes' evaluation gives every lane the bits the scalar `eval` gives it alone,
    /// whatever law sits beside it (sinusoids in time and in phi up to 1e7 rad, where the sine
    /// falls back to libm, ramps, holds and phased moves), and the sinusoids are eqs 4-1 and 4-4
    /// (against libm's sin and cos to 1e-15).
    #[test]
    fn lane_evaluation_is_the_scalar_evaluation_bit_for_bit() {
        let pool = [
            MassLaw::TimeSine {
                t1: 3.4263,
                r_ub: 0.0175,
            },
            MassLaw::PhaseSine {
                phi1: 257.4,
                r_ub: 0.02,
            },
            MassLaw::ramp(1.0, 2.0, 0.0, 0.01),
            MassLaw::hold(0.004),
            MassLaw::Phased {
                t0: 1.0,
                s0: 0.001,
                v0: 0.01,
                accel: [0.5, 0.0, -0.5],
                until: [1.1, 1.5, 1.6],
            },
        ];
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for round in 0..2000 {
            let laws: [MassLaw; 4] = std::array::from_fn(|_| pool[(next() * 5.0) as usize]);
            let t: [f64; 4] = std::array::from_fn(|_| 20.0 * next());
            let scale = if round % 10 == 0 { 1e7 } else { 2e3 };
            let phi: [f64; 4] = std::array::from_fn(|_| scale * next());
            let phi_dot: [f64; 4] = std::array::from_fn(|_| 150.0 * next() - 75.0);
            let (s, s_dot) = MassLaw::eval_lanes(&laws, &t, &phi, &phi_dot);
            for l in 0..4 {
                let (a, b) = laws[l].eval(t[l], phi[l], phi_dot[l]);
                assert_eq!(
                    (s[l].to_bits(), s_dot[l].to_bits()),
                    (a.to_bits(), b.to_bits())
                );
                if let MassLaw::PhaseSine { phi1, r_ub } = laws[l] {
                    let x = phi[l] - phi1 + FRAC_PI_2;
                    assert!((a - (r_ub - r_ub * x.sin())).abs() <= 1e-15 * r_ub, "{x}");
                    assert!((b + r_ub * x.cos() * phi_dot[l]).abs() <= 1e-15 * r_ub * 75.0);
                }
            }
        }
    }

    fn profiles() -> Vec<MovingMassProfile> {
        vec![
            MovingMassProfile::None,
            MovingMassProfile::Case1 {
                t1_s: 3.4263,
                r_ub_m: 0.012,
            },
            MovingMassProfile::case2_thesis(3.4263),
            MovingMassProfile::case3_thesis(3.4263),
            MovingMassProfile::Programmed {
                start_m: 0.0,
                moves: vec![
                    Move {
                        at_s: 1.0,
                        to_m: 0.03,
                        over_s: 1.5,
                    },
                    Move {
                        at_s: 4.0,
                        to_m: 0.01,
                        over_s: 0.5,
                    },
                    Move {
                        at_s: 6.0,
                        to_m: 0.0,
                        over_s: 0.2,
                    },
                ],
            },
        ]
    }

    #[test]
    fn time_driven_profiles_are_continuous_and_s_dot_matches_finite_differences() {
        for p in profiles() {
            let bps = p.breakpoints();
            // continuity at breakpoints
            for &b in &bps {
                let (l, _) = p.eval_time_driven(b - 1e-9, 0.0, 0.0);
                let (r, _) = p.eval_time_driven(b + 1e-9, 0.0, 0.0);
                assert!((l - r).abs() < 1e-9, "{p:?} jumps at {b}: {l} vs {r}");
            }
            // s' against central differences away from breakpoints
            let mut t = 0.013;
            while t < 15.0 {
                if bps.iter().all(|b| (b - t).abs() > 1e-4) {
                    let h = 1e-6;
                    let (sp, _) = p.eval_time_driven(t + h, 0.0, 0.0);
                    let (sm, _) = p.eval_time_driven(t - h, 0.0, 0.0);
                    let (_, sd) = p.eval_time_driven(t, 0.0, 0.0);
                    assert!(((sp - sm) / (2.0 * h) - sd).abs() < 1e-7, "{p:?} at {t}");
                }
                t += 0.0371;
            }
        }
    }

    #[test]
    fn case_profiles_hit_their_table_values() {
        let c2 = MovingMassProfile::case2_thesis(3.0);
        assert_eq!(c2.eval_time_driven(2.9, 0.0, 0.0).0, 0.0);
        assert!((c2.eval_time_driven(4.0, 0.0, 0.0).0 - 0.018).abs() < 1e-15);
        assert!((c2.eval_time_driven(6.0, 0.0, 0.0).0 - 0.036).abs() < 1e-15);
        assert!((c2.eval_time_driven(8.05, 0.0, 0.0).0 - 0.018).abs() < 1e-12);
        assert_eq!(c2.eval_time_driven(9.0, 0.0, 0.0).0, 0.0);
        let c3 = MovingMassProfile::case3_thesis(3.0);
        assert!((c3.eval_time_driven(9.0, 0.0, 0.0).0 - 0.5 * (0.0375 + 0.0235)).abs() < 1e-12);
        assert!((c3.eval_time_driven(12.0, 0.0, 0.0).0 - 0.0235).abs() < 1e-15);
        let c1 = MovingMassProfile::Case1 {
            t1_s: 1.0,
            r_ub_m: 0.012,
        };
        // Trough-to-crest: s = 2 R_ub half a period (pi s) after t1.
        assert!(
            (c1.eval_time_driven(1.0 + std::f64::consts::PI, 0.0, 0.0).0 - 0.024).abs() < 1e-15
        );
        assert_eq!(c1.breakpoints(), vec![1.0]);
    }

    #[test]
    fn printed_case3_ramp_runs_away_and_fails_rail_validation() {
        let mut printed = MovingMassProfile::case3_thesis(3.4263);
        if let MovingMassProfile::Case3 { printed_ramp, .. } = &mut printed {
            *printed_ramp = true;
        }
        // Just before t2 + T2 the printed ramp is near 2 R_ub - R_final = 0.0515 m.
        let (s, _) = printed.eval_time_driven(3.4263 + 5.0 + 2.0 - 1e-9, 0.0, 0.0);
        assert!((s - 0.0515).abs() < 1e-9);
        let err = printed.validate(0.041).unwrap_err();
        assert_eq!(err.key, "actuator.printed_ramp");
        assert!(MovingMassProfile::case3_thesis(3.4263)
            .validate(0.041)
            .is_ok());
    }

    #[test]
    fn case4_latches_phi_and_its_rate_matches_the_chain_rule() {
        let p = MovingMassProfile::Case4 {
            t1_s: 2.0,
            r_ub_m: 0.006,
        };
        let law = p.law_on(2.0, f64::INFINITY, 7.0);
        assert_eq!(
            law,
            MassLaw::PhaseSine {
                phi1: 7.0,
                r_ub: 0.006
            }
        );
        let (s0, sd0) = law.eval(2.0, 7.0, 60.0);
        assert!(s0.abs() < 1e-18 && sd0.abs() < 1e-15);
        // s(phi(t)) with phi = 7 + 60 (t - 2): ds/dt by finite differences.
        let s_of_t = |t: f64| law.eval(t, 7.0 + 60.0 * (t - 2.0), 60.0).0;
        let t = 2.3;
        let fd = (s_of_t(t + 1e-7) - s_of_t(t - 1e-7)) / 2e-7;
        assert!((fd - law.eval(t, 7.0 + 60.0 * 0.3, 60.0).1).abs() < 1e-6);
        assert_eq!(
            p.law_on(0.0, 2.0, 0.0),
            MassLaw::Linear {
                t0: 0.0,
                s0: 0.0,
                slope: 0.0
            }
        );
    }

    #[test]
    fn bad_programmes_name_the_offending_key() {
        let p = MovingMassProfile::Programmed {
            start_m: 0.0,
            moves: vec![
                Move {
                    at_s: 1.0,
                    to_m: 0.02,
                    over_s: 2.0,
                },
                Move {
                    at_s: 2.0,
                    to_m: 0.0,
                    over_s: 0.5,
                },
            ],
        };
        assert_eq!(p.validate(0.041).unwrap_err().key, "actuator.moves[1].at_s");
        let off_rail = MovingMassProfile::Programmed {
            start_m: 0.0,
            moves: vec![Move {
                at_s: 1.0,
                to_m: 0.05,
                over_s: 2.0,
            }],
        };
        assert_eq!(
            off_rail.validate(0.041).unwrap_err().key,
            "actuator.moves[0].to_m"
        );
    }
}
