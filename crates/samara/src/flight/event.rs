//! Events: scalar functions of (t, observation) whose zero crossings the propagator locates on
//! the dense output (Illinois iteration), then records, stops at, or fails at.
//!
//! The ground, the coning limit, an altitude crossing and a time are the built-in ones;
//! anything implementing [`Event`] can be attached to a run.

use serde::{Deserialize, Serialize};

use crate::observation::Observation;
use crate::termination::Failure;
use crate::validate::{finite, InvalidValue};

/// Which zero crossings count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Crossing {
    /// From positive to zero or negative.
    #[default]
    Falling,
    /// From negative to zero or positive.
    Rising,
    /// Either way.
    Either,
}

impl Crossing {
    /// True if going from `before` to `after` is a crossing of this kind.
    #[inline]
    pub fn crossed(self, before: f64, after: f64) -> bool {
        match self {
            Crossing::Falling => before > 0.0 && after <= 0.0,
            Crossing::Rising => before < 0.0 && after >= 0.0,
            Crossing::Either => (before > 0.0 && after <= 0.0) || (before < 0.0 && after >= 0.0),
        }
    }
}

/// What happens when an event fires.
#[derive(Debug, Clone, PartialEq)]
pub enum EventAction {
    /// Record it and go on.
    Record,
    /// Record it and end the run normally.
    Stop,
    /// End the run with this failure.
    Fail(Failure),
}

/// An event: the propagator evaluates `value` after every accepted step and, when it crosses
/// zero in the stated direction, locates the crossing on the interpolant.
pub trait Event: Send + Sync {
    /// A short name, used in terminations and event records.
    fn name(&self) -> &str;
    /// The scalar whose zero is the event.
    fn value(&self, obs: &Observation) -> f64;
    /// Which crossings count.
    fn direction(&self) -> Crossing {
        Crossing::Either
    }
    /// What to do at the located crossing `obs`.
    fn action(&self, obs: &Observation) -> EventAction;
}

/// One fired event, as recorded by the propagator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventRecord {
    /// The event's name.
    pub name: String,
    /// The observation at the located crossing.
    pub observation: Observation,
}

/// The name of the [`Ground`] event, in terminations and event records.
pub const GROUND: &str = "ground";

/// The ground: altitude falls through `altitude_m`; terminal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Ground altitude (m).
    pub altitude_m: f64,
}

impl Event for Ground {
    fn name(&self) -> &str {
        GROUND
    }
    #[inline]
    fn value(&self, obs: &Observation) -> f64 {
        obs.altitude() - self.altitude_m
    }
    fn direction(&self) -> Crossing {
        Crossing::Falling
    }
    fn action(&self, _: &Observation) -> EventAction {
        EventAction::Stop
    }
}

/// The coning limit: |theta| reaches `limit` (rad) before the Euler-angle singularity; the run
/// fails there with [`Failure::ConingLimit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConingLimit {
    /// Largest |theta| (rad).
    pub limit: f64,
}

impl Event for ConingLimit {
    fn name(&self) -> &str {
        "coning-limit"
    }
    #[inline]
    fn value(&self, obs: &Observation) -> f64 {
        self.limit - obs.coning_angle().abs()
    }
    fn direction(&self) -> Crossing {
        Crossing::Falling
    }
    fn action(&self, obs: &Observation) -> EventAction {
        EventAction::Fail(Failure::ConingLimit {
            t: obs.t,
            theta_deg: obs.coning_angle().to_degrees(),
            limit_deg: self.limit.to_degrees(),
        })
    }
}

/// An event asked for in a scenario (`[[events]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum EventSpec {
    /// The tracked point's altitude crosses `altitude_m`.
    Altitude {
        /// A name for the records; default `altitude`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Altitude (m).
        altitude_m: f64,
        /// Which crossings count; default `falling`.
        #[serde(default)]
        direction: Crossing,
        /// End the run at the first crossing.
        #[serde(default)]
        terminal: bool,
    },
    /// Simulated time reaches `at_s`.
    Time {
        /// A name for the records; default `time`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Time (s).
        at_s: f64,
        /// End the run there.
        #[serde(default)]
        terminal: bool,
    },
}

/// A scenario event made concrete.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioEvent {
    name: String,
    kind: ScenarioEventKind,
    direction: Crossing,
    terminal: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum ScenarioEventKind {
    Altitude(f64),
    Time(f64),
}

impl EventSpec {
    /// Checks the values; `index` is the event's position in `events`.
    pub fn validate(&self, index: usize) -> Result<(), InvalidValue> {
        match self {
            EventSpec::Altitude { altitude_m, .. } => {
                finite(&format!("events[{index}].altitude_m"), *altitude_m)
            }
            EventSpec::Time { at_s, .. } => finite(&format!("events[{index}].at_s"), *at_s),
        }
    }

    /// The event this specification describes.
    pub fn build(&self) -> ScenarioEvent {
        match self {
            EventSpec::Altitude {
                name,
                altitude_m,
                direction,
                terminal,
            } => ScenarioEvent {
                name: name.clone().unwrap_or_else(|| "altitude".into()),
                kind: ScenarioEventKind::Altitude(*altitude_m),
                direction: *direction,
                terminal: *terminal,
            },
            EventSpec::Time {
                name,
                at_s,
                terminal,
            } => ScenarioEvent {
                name: name.clone().unwrap_or_else(|| "time".into()),
                kind: ScenarioEventKind::Time(*at_s),
                direction: Crossing::Rising,
                terminal: *terminal,
            },
        }
    }
}

impl Event for ScenarioEvent {
    fn name(&self) -> &str {
        &self.name
    }
    fn value(&self, obs: &Observation) -> f64 {
        match self.kind {
            ScenarioEventKind::Altitude(z) => obs.altitude() - z,
            ScenarioEventKind::Time(t) => obs.t - t,
        }
    }
    fn direction(&self) -> Crossing {
        self.direction
    }
    fn action(&self, _: &Observation) -> EventAction {
        if self.terminal {
            EventAction::Stop
        } else {
            EventAction::Record
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_respect_their_direction() {
        assert!(Crossing::Falling.crossed(1.0, -1.0));
        assert!(Crossing::Falling.crossed(1.0, 0.0));
        assert!(!Crossing::Falling.crossed(-1.0, 1.0));
        assert!(!Crossing::Falling.crossed(0.0, -1.0));
        assert!(Crossing::Rising.crossed(-1.0, 1.0));
        assert!(!Crossing::Rising.crossed(1.0, -1.0));
        assert!(Crossing::Either.crossed(-1.0, 1.0) && Crossing::Either.crossed(1.0, -1.0));
    }

    #[test]
    fn coning_limit_fails_with_the_angle() {
        let e = ConingLimit {
            limit: 10f64.to_radians(),
        };
        let obs = Observation {
            t: 0.5,
            attitude: [-10f64.to_radians(), 0.0, 0.0],
            ..Observation::default()
        };
        assert!(e.value(&obs).abs() < 1e-15);
        match e.action(&obs) {
            EventAction::Fail(Failure::ConingLimit { theta_deg, .. }) => {
                assert!((theta_deg + 10.0).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
    }
}
