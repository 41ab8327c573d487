//! The `rigid-body` formulation ([`crate::formulation::rigid_body`]) for [`LANES`] vehicles
//! at once. Its equations are not restated here: each lane runs the one-vehicle model's own
//! two halves of the right-hand side (`RigidBody::before_loads`: rotation, mass properties
//! about C, the air its elements see; `RigidBody::rates`: translation of C (eq E-2),
//! rotation about C (eq D-3), the quaternion rate), and only the blade-element loads between
//! them, the node loop that costs most of an evaluation, run across the lanes
//! ([`LaneWing::loads`], lever arms r - rho_x about C).

// The kernels walk parallel lane arrays by index.
#![allow(clippy::needless_range_loop)]

use super::kernel::{Lane, LaneKernel, LaneRef, LANES};
use super::wing::LaneWing;
use crate::actuator::MassLaw;
use crate::aero::BladeLoads;
use crate::formulation::rigid_body::{AirSeen, Body, RigidBody};

/// A rigid-body state per lane, component-major (the 13 components of
/// [`crate::formulation::rigid_body`]'s state).
pub type RigidLaneState = [Lane; 13];

/// The wings of the rigid bodies in the lanes; everything else each lane takes from its own
/// model.
#[derive(Debug, Clone, Default)]
pub struct RigidLanes {
    wing: LaneWing,
}

impl LaneKernel<13> for RigidLanes {
    type One = RigidBody;

    fn set_lane(&mut self, lane: usize, model: &RigidBody) {
        self.wing.set_lane(lane, &model.aero);
    }

    fn derivative(
        &self,
        t: &Lane,
        y: &RigidLaneState,
        laws: &[MassLaw; LANES],
        flights: &[Option<LaneRef<'_, RigidBody>>; LANES],
        dy: &mut RigidLaneState,
    ) {
        kernel_built(self, t, y, laws, flights, dy);
    }
}

avx2_dispatch! {
    /// [`kernel`] in the build the CPU can run (no fused operation is written, so both builds
    /// give the same bits).
    fn kernel_built / kernel_avx2(
        m: &RigidLanes,
        t: &Lane,
        y: &RigidLaneState,
        laws: &[MassLaw; LANES],
        flights: &[Option<LaneRef<'_, RigidBody>>; LANES],
        dy: &mut RigidLaneState,
    ) => kernel;
}

/// dy/dt of every lane with a flight (an idle lane's derivative is left at zero).
#[inline(always)]
fn kernel(
    m: &RigidLanes,
    t: &Lane,
    y: &RigidLaneState,
    laws: &[MassLaw; LANES],
    flights: &[Option<LaneRef<'_, RigidBody>>; LANES],
    dy: &mut RigidLaneState,
) {
    let mut bodies: [Option<Body>; LANES] = [None; LANES];
    let mut v = [[0.0; LANES]; 3];
    let mut omega = [[0.0; LANES]; 3];
    let mut offset = [0.0; LANES];
    let mut density = [0.0; LANES];
    for l in 0..LANES {
        let Some(f) = flights[l] else { continue };
        let yl: [f64; 13] = std::array::from_fn(|n| y[n][l]);
        let (
            body,
            AirSeen {
                velocity,
                rates,
                offset: off,
                density: rho,
            },
        ) = f.model.before_loads(t[l], &yl, &laws[l]);
        bodies[l] = Some(body);
        for i in 0..3 {
            v[i][l] = velocity[i];
            omega[i][l] = rates[i];
        }
        offset[l] = off;
        density[l] = rho;
    }
    let [fy, fz, my, mz] = m.wing.loads::<true>(&v, &omega, &offset, &density);
    for l in 0..LANES {
        let (Some(f), Some(body)) = (flights[l], bodies[l]) else {
            for row in dy.iter_mut() {
                row[l] = 0.0;
            }
            continue;
        };
        let yl: [f64; 13] = std::array::from_fn(|n| y[n][l]);
        let loads = BladeLoads {
            fy: fy[l],
            fz: fz[l],
            my: my[l],
            mz: mz[l],
        };
        let mut d = [0.0; 13];
        f.model.rates(&yl, &body, &loads, &mut d);
        for n in 0..13 {
            dy[n][l] = d[n];
        }
    }
}

impl RigidLanes {
    /// Puts `model`'s wing in lane `lane` (as the stepper does when a flight starts there).
    pub fn set(&mut self, lane: usize, model: &RigidBody) {
        self.set_lane(lane, model);
    }

    /// dy/dt of the rigid bodies `models` (one per lane, each put in its lane by
    /// [`RigidLanes::set`]; None: idle) at their own times, states and laws, as the stepper
    /// evaluates them; for tests and benchmarks of the lanes against
    /// [`crate::formulation::Dynamics::derivative`].
    pub fn derivative_of(
        &self,
        t: &Lane,
        y: &RigidLaneState,
        laws: &[MassLaw; LANES],
        models: &[Option<&RigidBody>; LANES],
        dy: &mut RigidLaneState,
    ) {
        let flights = models.map(|m| {
            m.map(|model| LaneRef {
                model,
                varying: model.air.wind.uniform().is_none(),
            })
        });
        self.derivative(t, y, laws, &flights, dy);
    }
}
