//! The blade-element loads of [`LANES`] wings at once (eqs 3-11 to 3-26 with the thin-airfoil
//! law, eq 3-20), node-major, so one vector instruction serves every lane at a node. Every
//! formulation flown in lanes takes its loads from here; only the reference point of the
//! lever arms differs (Q for the thesis formulation, the centre of mass for the rigid body).

// The kernels walk parallel lane arrays by index.
#![allow(clippy::needless_range_loop)]

use super::kernel::{Lane, LANES};
use crate::aero::BladeElement;

/// The node tables of the wings in the lanes: node positions r (m, from Q) and half weights
/// 0.5 w dr (m^2) per lane, node-major, padded to an even count with nodes of zero position
/// and weight, and each lane's C_D0.
#[derive(Debug, Clone, Default)]
pub struct LaneWing {
    r: Vec<Lane>,
    half_weight: Vec<Lane>,
    cd0: Lane,
}

impl LaneWing {
    /// Puts the blade-element model `aero` in lane `lane` (a longer wing elsewhere pads this
    /// lane with zero nodes).
    pub fn set_lane(&mut self, lane: usize, aero: &BladeElement) {
        self.cd0[lane] = aero.law.cd0;
        let q = &aero.quadrature;
        let n = q.r.len();
        // an even number of rows: the loads take the nodes in pairs
        while self.r.len() < n + n % 2 {
            self.r.push([0.0; LANES]);
            self.half_weight.push([0.0; LANES]);
        }
        for j in 0..self.r.len() {
            let (r, w) = if j < n {
                (q.r[j], 0.5 * q.weight[j])
            } else {
                (0.0, 0.0)
            };
            self.r[j][lane] = r;
            self.half_weight[j][lane] = w;
        }
    }

    /// Loads (F_y, F_z, M_y, M_z) of every lane in air of density `density`, for the body-frame
    /// air-relative velocity `v` of the reference point and the rates `omega` the elements
    /// see, with lever arms r - `offset` when `OFFSET` (else r: the thesis's reference point
    /// is Q, the nodes' origin), as [`crate::aero::BladeElement::loads`].
    ///
    /// A lane with fewer nodes than another is padded with nodes of zero position and weight:
    /// their loads are +0 or -0 (q = 0), and adding a zero changes no sum, since a sum that
    /// starts at +0 can never become -0 in round-to-nearest. So padding leaves a lane's bits
    /// alone.
    #[inline(always)]
    pub fn loads<const OFFSET: bool>(
        &self,
        v: &[Lane; 3],
        omega: &[Lane; 3],
        offset: &Lane,
        density: &Lane,
    ) -> [Lane; 4] {
        let mut fy = [0.0; LANES];
        let mut fz = [0.0; LANES];
        let mut my = [0.0; LANES];
        let mut mz = [0.0; LANES];
        // nodes in pairs (the node arrays have even length): 1/|U| of both from one division,
        // 1/(|U_a| |U_b|), so the divider, which bounds this loop, does half the work
        for (r, hw) in self.r.chunks_exact(2).zip(self.half_weight.chunks_exact(2)) {
            for l in 0..LANES {
                let mut lever = [r[0][l], r[1][l]];
                if OFFSET {
                    lever = [r[0][l] - offset[l], r[1][l] - offset[l]];
                }
                let mut vpy = [0.0; 2];
                let mut vpz = [0.0; 2];
                let mut u2 = [0.0; 2];
                let mut u = [0.0; 2];
                for p in 0..2 {
                    // eq 3-11 (with eq 3-8)
                    vpy[p] = v[1][l] + omega[2][l] * lever[p];
                    vpz[p] = v[2][l] - omega[1][l] * lever[p];
                    // eq 3-15; the smallest normal keeps |U| = 0 finite (as aero.rs), and the
                    // product of two such |U| is still a normal number
                    u2[p] = vpy[p] * vpy[p] + vpz[p] * vpz[p];
                    u[p] = (u2[p] + f64::MIN_POSITIVE).sqrt();
                }
                let inv_both = 1.0 / (u[0] * u[1]);
                let inv_u = [u[1] * inv_both, u[0] * inv_both];
                for p in 0..2 {
                    // alpha = atan2(-v_Pz, v_Py) (eq 3-18 with atan2)
                    let sin_a = -vpz[p] * inv_u[p];
                    let cos_a = vpy[p] * inv_u[p];
                    // eq 3-20
                    let cl = std::f64::consts::TAU * sin_a;
                    let cd = cl * sin_a + self.cd0[l];
                    // eq 3-22
                    let q = hw[p][l] * u2[p];
                    let dfy = q * (sin_a * cl - cos_a * cd);
                    let dfz = q * (cos_a * cl + sin_a * cd);
                    // eq 3-23 and eq 3-26
                    fy[l] += dfy;
                    fz[l] += dfz;
                    my[l] -= lever[p] * dfz;
                    mz[l] += lever[p] * dfy;
                }
            }
        }
        for l in 0..LANES {
            let rho = density[l];
            fy[l] *= rho;
            fz[l] *= rho;
            my[l] *= rho;
            mz[l] *= rho;
        }
        [fy, fz, my, mz]
    }
}
