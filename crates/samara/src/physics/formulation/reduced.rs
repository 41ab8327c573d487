//! The `reduced` formulation: the McConnell & Das reduced-order model of appendix D.2.
//!
//! Vertical descent only, origin at the centre of mass, thin-rod inertia (I_xx = 0,
//! I_yy = I_zz), psi = psi_dot = 0 and v_x = v_y = 0. State: z vz theta phi theta_dot phi_dot.
//! Rotation D-62, translation E-7; the blade element sees eqs 3-17 and 3-19, computed by the
//! same aerodynamics code as the 6-DoF formulations with v_x = v_y = psi = 0.

use crate::actuator::MassLaw;
use crate::aero::{BladeElement, BladeLoads};
use crate::column::Column;
use crate::environment::Air;
use crate::formulation::{
    blade_element, initial_q_state, AirSeen, Dynamics, Formulation, LoadsBetween, Observe, Output,
};
use crate::kinematics::Vec3;
use crate::observation::Observation;
use crate::scenario::Scenario;
use crate::validate::SetupError;
use crate::vehicle::Vehicle;

/// Output columns of the reduced model.
pub const COLUMNS: &[Column] = &[
    Column::T,
    Column::Z,
    Column::Vz,
    Column::Theta,
    Column::Phi,
    Column::ThetaDot,
    Column::PhiDot,
];

/// The McConnell & Das reduced-order model.
#[derive(Debug, Clone)]
pub struct Reduced {
    /// Total mass m (kg).
    pub mass: f64,
    /// I_yy = I_zz (kg m^2).
    pub iyy: f64,
    /// Blade-element model with nodes measured from the centre of mass.
    pub aero: BladeElement,
    /// Gravity, air density and wind. The model descends vertically with the horizontal air
    /// (v_x = v_y = 0 relative to it, D.2), so only the wind's vertical component enters.
    pub air: Air,
}

impl Reduced {
    /// Body-frame velocity of the centre of mass and body rates under the D.2 assumptions
    /// (eq 3-6 and B-9 with v_x = v_y = psi = psi_dot = 0).
    #[inline(always)]
    pub fn body_kinematics(vz: f64, theta: f64, theta_dot: f64, phi_dot: f64) -> (Vec3, Vec3) {
        // the same sincos as the 6-DoF formulations (EulerTrig), so their loads agree to the bit
        let (st, ct) = crate::trig::sin_cos(theta);
        (
            [vz * st, 0.0, vz * ct],
            [phi_dot * st, -theta_dot, phi_dot * ct],
        )
    }

    /// (theta_ddot, phi_ddot, vz_dot) from D-62 and E-7 at altitude `z` (for gravity).
    #[inline(always)]
    pub fn accelerations(
        &self,
        z: f64,
        theta: f64,
        theta_dot: f64,
        phi_dot: f64,
        loads: &BladeLoads,
    ) -> [f64; 3] {
        // the same sincos as `body_kinematics`
        let (st, ct) = crate::trig::sin_cos(theta);
        // D-62
        let theta_dd = -loads.my / self.iyy - phi_dot * phi_dot * st * ct;
        let phi_dd = loads.mz / (self.iyy * ct) + 2.0 * phi_dot * theta_dot * st / ct;
        // E-7 (E-5 with psi = 0, F_xb = 0)
        let vz_dot = -self.air.gravity(&[0.0, 0.0, z]) + loads.fz * ct / self.mass;
        [theta_dd, phi_dd, vz_dot]
    }
}

impl Dynamics<6> for Reduced {
    /// The reduced model has no moving mass; the input is ignored.
    type Input = MassLaw;

    #[inline]
    fn derivative(&self, t: f64, y: &[f64; 6], law: &MassLaw, dy: &mut [f64; 6]) {
        let ((), air) = self.before_loads(t, y, law);
        let loads = self
            .aero
            .loads(&air.velocity, &air.rates, air.offset, air.density);
        self.rates(y, &(), &loads, dy);
    }
}

impl LoadsBetween<6> for Reduced {
    type Body = ();

    fn wing(&self) -> &BladeElement {
        &self.aero
    }

    /// The body-frame velocity and rates of eqs 3-17 and 3-19 with the air-relative v_z.
    #[inline(always)]
    fn before_loads(&self, t: f64, y: &[f64; 6], _law: &MassLaw) -> ((), AirSeen) {
        let [z, vz, theta, _, theta_dot, phi_dot] = *y;
        let pos = [0.0, 0.0, z];
        // eqs 3-17, 3-19 with the air-relative v_z: under D.2 the model moves with the
        // horizontal air, so only the wind's vertical component enters
        let vz_air = if self.air.still() {
            vz
        } else {
            vz - self.air.wind.velocity(t, &pos)[2]
        };
        let (velocity, rates) = Self::body_kinematics(vz_air, theta, theta_dot, phi_dot);
        let density = self.air.density(&pos);
        (
            (),
            AirSeen {
                velocity,
                rates,
                offset: 0.0,
                density,
            },
        )
    }

    /// D-62 and E-7 from the loads.
    #[inline(always)]
    fn rates(&self, y: &[f64; 6], _body: &(), loads: &BladeLoads, dy: &mut [f64; 6]) {
        let [z, vz, theta, _, theta_dot, phi_dot] = *y;
        let [tdd, pdd, vzd] = self.accelerations(z, theta, theta_dot, phi_dot, loads);
        *dy = [vz, vzd, theta_dot, phi_dot, tdd, pdd];
    }
}

impl Observe<6> for Reduced {
    #[inline]
    fn observe(&self, t: f64, y: &[f64; 6]) -> Observation {
        let (_, w) = Self::body_kinematics(y[1], y[2], y[4], y[5]);
        Observation {
            t,
            position: [0.0, 0.0, y[0]],
            velocity: [0.0, 0.0, y[1]],
            attitude: [y[2], y[3], 0.0],
            attitude_rate: [y[4], y[5], 0.0],
            body_rates: w,
        }
    }
}

impl Output<6> for Reduced {
    fn columns(&self) -> &'static [Column] {
        COLUMNS
    }

    fn output_row(&self, t: f64, y: &[f64; 6], _law: &MassLaw, row: &mut [f64]) {
        row[0] = t;
        row[1..7].copy_from_slice(y);
    }
}

impl Formulation<6> for Reduced {
    fn build(scenario: &Scenario) -> Result<Self, SetupError> {
        let v = scenario.vehicle;
        let default_iyy = {
            // eq 3-3 with m_m = 0, as the model notes decide (item 10)
            let natural = Vehicle {
                moving_mass_fraction: 0.0,
                ..v
            };
            natural.thesis_mass_properties(0.0, 0.0).iyy
        };
        Ok(Reduced {
            mass: v.mass_kg,
            iyy: scenario.reduced.iyy_kg_m2.unwrap_or(default_iyy),
            aero: blade_element(scenario)?,
            air: Air::try_new(&scenario.environment, scenario.flight_span())?,
        })
    }

    /// z, v_z, theta, phi, theta_dot, phi_dot of Table 4-1's state.
    fn initial_state(&self, scenario: &Scenario, _s: f64, _s_dot: f64) -> [f64; 6] {
        let s = initial_q_state(scenario, &self.air);
        [s[2], s[5], s[6], s[7], s[9], s[10]]
    }

    fn euler_singular(&self) -> bool {
        true
    }

    fn air(&self) -> &Air {
        &self.air
    }
}
