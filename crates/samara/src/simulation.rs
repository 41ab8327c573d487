//! Turning a validated [`Scenario`] into a model and running it: the one entry point most
//! callers need. A run is a pure function of its scenario and planform.

use std::time::Instant;

use thiserror::Error;

use crate::aero::{BladeElement, ThinAirfoil};
use crate::formulation::reduced::Reduced;
use crate::formulation::rigid_body::RigidBody;
use crate::formulation::thesis::Thesis;
use crate::formulation::Dynamics;
use crate::planform::{Planform, SpanQuadrature};
use crate::propagate::{propagate, PropagationSettings, Termination};
use crate::scenario::{FormulationKind, Scenario};
use crate::summary::Summary;
use crate::trajectory::Trajectory;
use crate::validate::InvalidValue;

/// Why a scenario could not be run.
#[derive(Debug, Error, PartialEq)]
pub enum SetupError {
    /// A value outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
}

/// The result of one run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Sampled time histories.
    pub trajectory: Trajectory,
    /// Why the run stopped.
    pub termination: Termination,
    /// The final output row (same columns as the trajectory).
    pub final_row: Vec<f64>,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted integrator steps.
    pub steps: u64,
    /// Wall-clock time of the integration (s).
    pub wall_time_s: f64,
}

impl RunOutput {
    /// Summary statistics of the run.
    pub fn summary(&self) -> Summary {
        Summary::of(self)
    }
}

/// The blade-element model of a scenario, nodes measured from the formulation's origin.
pub fn blade_element(scenario: &Scenario, planform: &Planform) -> Result<BladeElement, SetupError> {
    let a = &scenario.aero;
    let (lo, hi) = planform.range();
    if a.r0_over_radius < lo {
        return Err(InvalidValue {
            key: "aero.r0_over_radius".into(),
            value: a.r0_over_radius.to_string(),
            allowed: format!("within the planform table's range [{lo}, {hi}]"),
        }
        .into());
    }
    if a.rf_over_radius > hi {
        return Err(InvalidValue {
            key: "aero.rf_over_radius".into(),
            value: a.rf_over_radius.to_string(),
            allowed: format!("within the planform table's range [{lo}, {hi}]"),
        }
        .into());
    }
    let q = SpanQuadrature::new(
        planform,
        a.radius_m,
        scenario.vehicle.wing_width_b_m,
        a.r0_over_radius * a.radius_m,
        a.rf_over_radius * a.radius_m,
        a.nodes_per_panel,
    );
    Ok(BladeElement::new(
        q,
        scenario.environment.air_density_kg_m3,
        ThinAirfoil { cd0: a.cd0 },
        a.enabled,
    ))
}

/// The `thesis` model of a scenario.
pub fn thesis_model(scenario: &Scenario, planform: &Planform) -> Result<Thesis, SetupError> {
    Ok(Thesis {
        vehicle: scenario.vehicle,
        aero: blade_element(scenario, planform)?,
        environment: scenario.environment,
        max_coning: scenario.run.max_coning_deg.to_radians(),
    })
}

/// The `reduced` model of a scenario.
pub fn reduced_model(scenario: &Scenario, planform: &Planform) -> Result<Reduced, SetupError> {
    let v = scenario.vehicle;
    let default_iyy = {
        // eq 3-3 with m_m = 0, as the model notes decide (item 10)
        let natural = crate::vehicle::Vehicle {
            moving_mass_fraction: 0.0,
            ..v
        };
        natural.thesis_mass_properties(0.0, 0.0).iyy
    };
    Ok(Reduced {
        mass: v.mass_kg,
        iyy: scenario.reduced.iyy_kg_m2.unwrap_or(default_iyy),
        aero: blade_element(scenario, planform)?,
        gravity: scenario.environment.gravity_m_s2,
        max_coning: scenario.run.max_coning_deg.to_radians(),
    })
}

/// The `rigid-body` model of a scenario.
pub fn rigid_body_model(scenario: &Scenario, planform: &Planform) -> Result<RigidBody, SetupError> {
    Ok(RigidBody {
        vehicle: scenario.vehicle,
        aero: blade_element(scenario, planform)?,
        environment: scenario.environment,
    })
}

/// The rigid-body state of a scenario's initial conditions (given for Q, Table 4-1).
pub fn rigid_body_initial_state(scenario: &Scenario, model: &RigidBody) -> [f64; 13] {
    let y = scenario.initial.state();
    let first_break = scenario
        .actuator
        .breakpoints()
        .into_iter()
        .find(|&b| b > 0.0)
        .unwrap_or(f64::INFINITY);
    let law = scenario.actuator.law_on(0.0, first_break, y[7]);
    let (s, s_dot) = law.eval(0.0, y[7], y[10]);
    model.initial_state(&y, s, s_dot)
}

/// Validates and runs a scenario.
pub fn simulate(scenario: &Scenario, planform: &Planform) -> Result<RunOutput, SetupError> {
    scenario.validate()?;
    let settings = PropagationSettings {
        t0: 0.0,
        t_end: scenario.run.duration_s,
        output_interval: (scenario.run.output_interval_s > 0.0)
            .then_some(scenario.run.output_interval_s),
        ground_altitude: scenario.run.ground_altitude_m,
    };
    Ok(match scenario.formulation {
        FormulationKind::Thesis => run(
            &thesis_model(scenario, planform)?,
            scenario.initial.state(),
            scenario,
            &settings,
        ),
        FormulationKind::RigidBody => {
            let model = rigid_body_model(scenario, planform)?;
            let y0 = rigid_body_initial_state(scenario, &model);
            run(&model, y0, scenario, &settings)
        }
        FormulationKind::Reduced => {
            let s = scenario.initial.state();
            let y0 = [s[2], s[5], s[6], s[7], s[9], s[10]];
            run(&reduced_model(scenario, planform)?, y0, scenario, &settings)
        }
    })
}

/// Propagates one model from `y0` and times it.
fn run<D: Dynamics<N>, const N: usize>(
    model: &D,
    y0: [f64; N],
    scenario: &Scenario,
    settings: &PropagationSettings,
) -> RunOutput {
    let start = Instant::now();
    let p = propagate(
        model,
        &scenario.actuator,
        y0,
        &scenario.integrator,
        settings,
    );
    RunOutput {
        trajectory: p.trajectory,
        termination: p.termination,
        final_row: p.final_row,
        rhs_evaluations: p.rhs_evaluations,
        steps: p.steps,
        wall_time_s: start.elapsed().as_secs_f64(),
    }
}
