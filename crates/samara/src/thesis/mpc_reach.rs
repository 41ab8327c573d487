//! Beyond the thesis: the set of targets the `mpc` law can actually reach, not one pulse's
//! ([`crate::reachable`]). Along each of a number of rays from the passive landing, the
//! farthest target the law lands within a tolerance of (0.10 m) is found by a search on the
//! distance: first a target 60 m away shows how far the law gets at all (`far_m`), then
//! targets at fractions of that are flown, and the bracket between the farthest one landed
//! on and the nearest one missed is narrowed round by round. The search assumes that a target
//! nearer along the ray than one landed on is landed on too (tested inside 80 % of the reach,
//! `tests/guidance_mpc.rs`); a miss nearer than a landed target ends the bracket there.
//!
//! Each round flies every ray's probes in one batch through the runner
//! ([`crate::fleet::Fleet`]), so the rays share the SIMD lanes and the threads.

use crate::fleet::Fleet;
use crate::guidance::{ControllerKind, ControllerSpec};
use crate::scenario::Scenario;
use crate::validate::{check, InvalidValue};

/// How far the target of the first flight along each ray lies from the passive landing (m):
/// beyond any reach found (12-17 m from 30 m at fraction 0.4).
pub const FAR_TARGET_M: f64 = 60.0;

/// How the search is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachSearch {
    /// Rays, evenly spaced in direction from +x (ray k at k / n of a turn).
    pub directions: usize,
    /// Probes per ray in each round (round 1 spreads them over 0.7-1.0 of `far_m`, later
    /// rounds evenly inside the bracket).
    pub probes: usize,
    /// Rounds of probes after the far flight.
    pub rounds: usize,
    /// A target counts as reached when the law lands within this of it (m).
    pub tolerance_m: f64,
}

impl ReachSearch {
    /// The `guidance_study` example's search: 16 rays, 3 probes, 3 rounds (bracket about 2 % of
    /// the reach).
    pub fn full() -> Self {
        Self {
            directions: 16,
            probes: 3,
            rounds: 3,
            tolerance_m: 0.10,
        }
    }

    /// `samara reproduce`'s search: 8 rays, one round of 3 probes (at 0.7, 0.85 and 1.0 of
    /// how far the law gets; bracket 15 % of it).
    pub fn reproduce() -> Self {
        Self {
            directions: 8,
            probes: 3,
            rounds: 1,
            tolerance_m: 0.10,
        }
    }

    /// Checks the settings, naming the field (`search.directions`).
    ///
    /// # Errors
    /// [`InvalidValue`] for fewer than 3 directions, no probe or round, or a tolerance that is
    /// not positive and finite.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check(
            "search.directions",
            self.directions as f64,
            self.directions >= 3,
            "an integer >= 3",
        )?;
        check(
            "search.probes",
            self.probes as f64,
            self.probes >= 1,
            "an integer >= 1",
        )?;
        check(
            "search.rounds",
            self.rounds as f64,
            self.rounds >= 1,
            "an integer >= 1",
        )?;
        check(
            "search.tolerance_m",
            self.tolerance_m,
            self.tolerance_m.is_finite() && self.tolerance_m > 0.0,
            "a positive number of metres",
        )
    }
}

/// One ray of the reachable set.
#[derive(Debug, Clone, PartialEq)]
pub struct Ray {
    /// Direction from +x (rad).
    pub angle_rad: f64,
    /// How far along the ray the law lands when sent to a target [`FAR_TARGET_M`] away (m).
    pub far_m: f64,
    /// The farthest probed target the law landed within the tolerance of (m; 0 if none).
    pub reached_m: f64,
    /// The nearest probed target beyond `reached_m` it missed (m; None if every probe landed).
    pub missed_m: Option<f64>,
    /// Every probe flown: (distance from the passive landing, miss) (m), in flying order
    /// (a flight that did not land has an infinite miss).
    pub probes: Vec<(f64, f64)>,
}

/// The reachable set of the `mpc` law for one vehicle and drop.
#[derive(Debug, Clone, PartialEq)]
pub struct MpcReach {
    /// The passive landing the rays start from (m).
    pub passive_m: [f64; 2],
    /// The rays, by direction.
    pub rays: Vec<Ray>,
    /// The tolerance a reached target is landed within (m).
    pub tolerance_m: f64,
}

impl MpcReach {
    /// The boundary's distance from the passive landing in direction `angle_rad`: where that
    /// direction crosses the straight side between the two rays either side of it (the
    /// polygon [`MpcReach::boundary`] draws).
    pub fn radius_at(&self, angle_rad: f64) -> f64 {
        let n = self.rays.len();
        let step = std::f64::consts::TAU / n as f64;
        let first = self.rays[0].angle_rad;
        let u = (angle_rad - first).rem_euclid(std::f64::consts::TAU) / step;
        let k = (u.floor() as usize).min(n - 1);
        let (a, b) = (self.rays[k].reached_m, self.rays[(k + 1) % n].reached_m);
        // the side from a at angle 0 to b at angle step, crossed at angle t: in polar form
        // r = a b sin(step) / (a sin(t) + b sin(step - t))
        let t = (u - k as f64) * step;
        let den = a * t.sin() + b * (step - t).sin();
        if den > 0.0 {
            a * b * step.sin() / den
        } else {
            0.0
        }
    }

    /// Whether target `p` (m) lies inside the boundary ([`MpcReach::radius_at`]).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let d = [p[0] - self.passive_m[0], p[1] - self.passive_m[1]];
        d[0].hypot(d[1]) <= self.radius_at(d[1].atan2(d[0]))
    }

    /// The boundary as a closed polygon (m), the first point repeated at the end.
    pub fn boundary(&self) -> Vec<[f64; 2]> {
        let at = |r: &Ray, d: f64| {
            [
                self.passive_m[0] + d * r.angle_rad.cos(),
                self.passive_m[1] + d * r.angle_rad.sin(),
            ]
        };
        let mut v: Vec<[f64; 2]> = self.rays.iter().map(|r| at(r, r.reached_m)).collect();
        v.push(v[0]);
        v
    }

    /// Flights flown by the search.
    pub fn flights(&self) -> usize {
        self.rays.iter().map(|r| 1 + r.probes.len()).sum()
    }
}

/// `base` with the `mpc` law aiming at the point `d` m along `angle` from `from`.
fn aimed(base: &Scenario, from: [f64; 2], angle: f64, d: f64) -> Scenario {
    let mut s = base.clone();
    s.controller = Some(ControllerSpec::new(
        ControllerKind::Mpc,
        from[0] + d * angle.cos(),
        from[1] + d * angle.sin(),
    ));
    s
}

/// The reachable set of the `mpc` law (default settings) for the drop `base` (no
/// `[controller]`; its passive landing `passive_m`), searched as `search` says.
///
/// # Errors
/// As [`ReachSearch::validate`].
pub fn mpc_reach(
    fleet: &Fleet,
    base: &Scenario,
    passive_m: [f64; 2],
    search: &ReachSearch,
) -> Result<MpcReach, InvalidValue> {
    search.validate()?;
    let n = search.directions;
    let angles: Vec<f64> = (0..n)
        .map(|k| std::f64::consts::TAU * k as f64 / n as f64)
        .collect();
    // where each flight lands: (along the ray, miss) for a target d along it
    let fly = |jobs: &[(usize, f64)]| -> Vec<(f64, f64)> {
        let scenarios: Vec<Scenario> = jobs
            .iter()
            .map(|&(k, d)| aimed(base, passive_m, angles[k], d))
            .collect();
        let refs: Vec<&Scenario> = scenarios.iter().collect();
        fleet
            .summaries(&refs)
            .iter()
            .zip(jobs)
            .map(|(f, &(k, d))| {
                let p = f
                    .as_ref()
                    .ok()
                    .and_then(|f| Some([f.impact_x_m?, f.impact_y_m?]));
                match p {
                    Some(p) => {
                        let (c, s) = (angles[k].cos(), angles[k].sin());
                        let rel = [p[0] - passive_m[0], p[1] - passive_m[1]];
                        let target = [d * c, d * s];
                        (
                            rel[0] * c + rel[1] * s,
                            (rel[0] - target[0]).hypot(rel[1] - target[1]),
                        )
                    }
                    None => (f64::NAN, f64::INFINITY),
                }
            })
            .collect()
    };
    let far: Vec<(usize, f64)> = (0..n).map(|k| (k, FAR_TARGET_M)).collect();
    let mut rays: Vec<Ray> = fly(&far)
        .into_iter()
        .zip(&angles)
        .map(|((along, _), &a)| Ray {
            angle_rad: a,
            far_m: if along.is_finite() {
                along.max(0.0)
            } else {
                0.0
            },
            reached_m: 0.0,
            missed_m: None,
            probes: Vec::new(),
        })
        .collect();
    // the bracket (reached, missed) per ray; a ray whose far flight got nowhere stays at 0
    let mut bracket: Vec<(f64, Option<f64>)> = vec![(0.0, None); n];
    for round in 0..search.rounds {
        let mut jobs = Vec::new();
        for (k, r) in rays.iter().enumerate() {
            if r.far_m <= 0.0 {
                continue;
            }
            let (lo, hi) = bracket[k];
            let m = search.probes;
            for j in 0..m {
                let d = if round == 0 {
                    // round 1: over 0.7-1.0 of how far the law gets
                    let f = if m == 1 {
                        0.85
                    } else {
                        0.7 + 0.3 * j as f64 / (m - 1) as f64
                    };
                    f * r.far_m
                } else {
                    // inside the bracket, evenly; past the far point if nothing was missed
                    let hi = hi.unwrap_or(1.1 * r.far_m);
                    lo + (hi - lo) * (j + 1) as f64 / (m + 1) as f64
                };
                jobs.push((k, d));
            }
        }
        if jobs.is_empty() {
            break;
        }
        for (&(k, d), (_, miss)) in jobs.iter().zip(fly(&jobs)) {
            rays[k].probes.push((d, miss));
            let (lo, hi) = &mut bracket[k];
            let reached = miss <= search.tolerance_m;
            if reached && d > *lo && hi.is_none_or(|h| d < h) {
                *lo = d;
            } else if !reached && d > *lo && hi.is_none_or(|h| d < h) {
                *hi = Some(d);
            }
        }
        // a probe landed beyond a nearer miss cannot widen the bracket past it
        for (k, (lo, hi)) in bracket.iter_mut().enumerate() {
            if let Some(h) = *hi {
                *lo = rays[k]
                    .probes
                    .iter()
                    .filter(|p| p.1 <= search.tolerance_m && p.0 < h)
                    .map(|p| p.0)
                    .fold(0.0, f64::max);
            }
        }
    }
    for (r, (lo, hi)) in rays.iter_mut().zip(bracket) {
        r.reached_m = lo;
        r.missed_m = hi;
    }
    Ok(MpcReach {
        passive_m,
        rays,
        tolerance_m: search.tolerance_m,
    })
}
