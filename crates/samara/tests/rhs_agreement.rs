//! The optimised right-hand sides agree with the scalar code they replaced.
//!
//! `reference` below is a verbatim copy of the thesis and rigid-body right-hand sides as they
//! were before the 4-lane node loop, the hoisted divisions and the polynomial sincos (commit
//! a1ddece: `aero.rs`, `kinematics.rs`, `vehicle.rs`, `formulation/thesis.rs`,
//! `formulation/rigid_body.rs`), using only what those changes left alone (the air, the
//! moving-mass law, the span quadrature). At a few hundred random states, with the mass still
//! and moving, in still air and in wind, the library's right-hand side must agree with it to
//! 1e-12 relative, norm-wise and per component, on every kernel this machine has; and the
//! kernels must agree with each other bit for bit.

use proptest::prelude::*;
use samara::actuator::MassLaw;
use samara::aero::NodeKernel;
use samara::formulation::rigid_body::RigidBody;
use samara::formulation::thesis::Thesis;
use samara::formulation::{Dynamics, Formulation};
use samara::scenario::Scenario;

#[allow(clippy::needless_range_loop, clippy::too_many_arguments)]
mod reference {
    use samara::actuator::MassLaw;
    use samara::environment::Air;
    use samara::vehicle::Vehicle;

    pub type Mat3 = [[f64; 3]; 3];
    pub type Vec3 = [f64; 3];
    pub type Quat = [f64; 4];

    // ---- aero.rs ----
    pub const LANES: usize = 4;

    #[derive(Debug, Clone, Copy, Default, PartialEq)]
    pub struct BladeLoads {
        pub fy: f64,
        pub fz: f64,
        pub my: f64,
        pub mz: f64,
    }

    #[inline(always)]
    fn inverse_magnitude(u2: &[f64; LANES]) -> [f64; LANES] {
        u2.map(|x| 1.0 / (x + f64::MIN_POSITIVE).sqrt())
    }

    fn coefficients(cd0: f64, sin_a: f64, _cos_a: f64) -> (f64, f64) {
        let cl = std::f64::consts::TAU * sin_a;
        (cl, cl * sin_a + cd0)
    }

    /// Padded node positions and half weights, as `BladeElement::new` built them.
    pub struct Blade {
        pub r_padded: Vec<f64>,
        pub half_weight: Vec<f64>,
        pub cd0: f64,
        pub enabled: bool,
    }

    impl Blade {
        pub fn of(b: &samara::aero::BladeElement) -> Self {
            let mut half_weight: Vec<f64> = b.quadrature.weight.iter().map(|w| 0.5 * w).collect();
            let mut r_padded = b.quadrature.r.clone();
            while !r_padded.len().is_multiple_of(LANES) {
                r_padded.push(0.0);
                half_weight.push(0.0);
            }
            Self {
                r_padded,
                half_weight,
                cd0: b.law.cd0,
                enabled: b.enabled,
            }
        }

        pub fn loads(&self, v_ref: &Vec3, omega: &Vec3, offset: f64, rho_air: f64) -> BladeLoads {
            if !self.enabled {
                return BladeLoads::default();
            }
            let mut fy = [0.0; LANES];
            let mut fz = [0.0; LANES];
            let mut my = [0.0; LANES];
            let mut mz = [0.0; LANES];
            for (rs, hws) in self
                .r_padded
                .chunks_exact(LANES)
                .zip(self.half_weight.chunks_exact(LANES))
            {
                let rs: &[f64; LANES] = rs.try_into().expect("chunks_exact yields LANES");
                let hws: &[f64; LANES] = hws.try_into().expect("chunks_exact yields LANES");
                let mut lever = [0.0; LANES];
                let mut vpy = [0.0; LANES];
                let mut vpz = [0.0; LANES];
                let mut u2 = [0.0; LANES];
                for k in 0..LANES {
                    lever[k] = rs[k] - offset;
                    vpy[k] = v_ref[1] + omega[2] * lever[k];
                    vpz[k] = v_ref[2] - omega[1] * lever[k];
                    u2[k] = vpy[k] * vpy[k] + vpz[k] * vpz[k];
                }
                let inv_u = inverse_magnitude(&u2);
                for k in 0..LANES {
                    let sin_a = -vpz[k] * inv_u[k];
                    let cos_a = vpy[k] * inv_u[k];
                    let (cl, cd) = coefficients(self.cd0, sin_a, cos_a);
                    let q = hws[k] * u2[k];
                    let dfy = q * (sin_a * cl - cos_a * cd);
                    let dfz = q * (cos_a * cl + sin_a * cd);
                    fy[k] += dfy;
                    fz[k] += dfz;
                    my[k] -= lever[k] * dfz;
                    mz[k] += lever[k] * dfy;
                }
            }
            let sum = |a: [f64; LANES]| rho_air * a.iter().sum::<f64>();
            BladeLoads {
                fy: sum(fy),
                fz: sum(fz),
                my: sum(my),
                mz: sum(mz),
            }
        }
    }

    // ---- kinematics.rs ----
    #[derive(Debug, Clone, Copy)]
    pub struct EulerTrig {
        pub st: f64,
        pub ct: f64,
        pub sp: f64,
        pub cp: f64,
        pub ss: f64,
        pub cs: f64,
    }

    impl EulerTrig {
        pub fn new(theta: f64, phi: f64, psi: f64) -> Self {
            let (st, ct) = theta.sin_cos();
            let (sp, cp) = phi.sin_cos();
            let (ss, cs) = psi.sin_cos();
            Self {
                st,
                ct,
                sp,
                cp,
                ss,
                cs,
            }
        }
    }

    pub fn inertial_to_body(e: &EulerTrig) -> Mat3 {
        let EulerTrig {
            st,
            ct,
            sp,
            cp,
            ss,
            cs,
        } = *e;
        [
            [cp * ct, sp * ct, st],
            [-sp * cs - cp * st * ss, cp * cs - sp * st * ss, ct * ss],
            [sp * ss - cp * st * cs, -cp * ss - sp * st * cs, ct * cs],
        ]
    }

    pub fn mat_vec(a: &Mat3, v: &Vec3) -> Vec3 {
        [
            a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
            a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
            a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
        ]
    }

    pub fn mat_t_vec(a: &Mat3, v: &Vec3) -> Vec3 {
        [
            a[0][0] * v[0] + a[1][0] * v[1] + a[2][0] * v[2],
            a[0][1] * v[0] + a[1][1] * v[1] + a[2][1] * v[2],
            a[0][2] * v[0] + a[1][2] * v[1] + a[2][2] * v[2],
        ]
    }

    pub fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    pub fn body_rates(e: &EulerTrig, theta_dot: f64, phi_dot: f64, psi_dot: f64) -> Vec3 {
        [
            psi_dot + phi_dot * e.st,
            phi_dot * e.ct * e.ss - theta_dot * e.cs,
            phi_dot * e.ct * e.cs + theta_dot * e.ss,
        ]
    }

    pub fn euler_accelerations(e: &EulerTrig, rates: [f64; 3], omega_dot: Vec3) -> [f64; 3] {
        let [td, pd, sd] = rates;
        let a_y = omega_dot[1] + pd * td * e.st * e.ss - pd * sd * e.ct * e.cs - td * sd * e.ss;
        let a_z = omega_dot[2] + pd * td * e.st * e.cs + pd * sd * e.ct * e.ss - td * sd * e.cs;
        let phi_dd = (a_y * e.ss + a_z * e.cs) / e.ct;
        let theta_dd = a_z * e.ss - a_y * e.cs;
        let psi_dd = omega_dot[0] - phi_dd * e.st - pd * td * e.ct;
        [theta_dd, phi_dd, psi_dd]
    }

    pub fn euler_rates(e: &EulerTrig, omega: &Vec3) -> [f64; 3] {
        let phi_dot = (omega[1] * e.ss + omega[2] * e.cs) / e.ct;
        let theta_dot = omega[2] * e.ss - omega[1] * e.cs;
        let psi_dot = omega[0] - phi_dot * e.st;
        [theta_dot, phi_dot, psi_dot]
    }

    pub fn quat_mul(p: &Quat, q: &Quat) -> Quat {
        [
            p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
            p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
            p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
            p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0],
        ]
    }

    pub fn quat_to_body_to_inertial(q: &Quat) -> Mat3 {
        let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        let s = 2.0 / n2;
        let [w, x, y, z] = *q;
        [
            [
                1.0 - s * (y * y + z * z),
                s * (x * y - w * z),
                s * (x * z + w * y),
            ],
            [
                s * (x * y + w * z),
                1.0 - s * (x * x + z * z),
                s * (y * z - w * x),
            ],
            [
                s * (x * z - w * y),
                s * (y * z + w * x),
                1.0 - s * (x * x + y * y),
            ],
        ]
    }

    pub fn euler_from_body_to_inertial(r: &Mat3) -> [f64; 3] {
        let theta = r[2][0].clamp(-1.0, 1.0).asin();
        let psi = r[2][1].atan2(r[2][2]);
        let phi = r[1][0].atan2(r[0][0]);
        [theta, phi, psi]
    }

    // ---- vehicle.rs ----
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct MassProperties {
        pub mass: f64,
        pub ixx: f64,
        pub iyy: f64,
        pub izz: f64,
        pub iyy_dot: f64,
        pub izz_dot: f64,
        pub rho_x: f64,
        pub rho_x_dot: f64,
    }

    fn wing_mass(v: &Vehicle) -> f64 {
        v.wing_mass_fraction * v.mass_kg
    }
    fn moving_mass(v: &Vehicle) -> f64 {
        v.moving_mass_fraction * v.mass_kg
    }
    fn seed_mass(v: &Vehicle) -> f64 {
        v.mass_kg * (1.0 - v.wing_mass_fraction - v.moving_mass_fraction)
    }
    fn wing_centre(v: &Vehicle) -> f64 {
        0.5 * (v.seed_length_l_m + v.wing_span_a_m)
    }

    pub fn centre_of_mass(v: &Vehicle, s: f64, s_dot: f64) -> (f64, f64) {
        let m = v.mass_kg;
        let mm = moving_mass(v);
        ((wing_mass(v) * wing_centre(v) + mm * s) / m, mm * s_dot / m)
    }

    pub fn inertia_about_q(v: &Vehicle, s: f64, s_dot: f64) -> ([f64; 3], [f64; 3]) {
        let (ms, mw, mm) = (seed_mass(v), wing_mass(v), moving_mass(v));
        let (a, b, l) = (v.wing_span_a_m, v.wing_width_b_m, v.seed_length_l_m);
        let d = wing_centre(v);
        let rod = ms * l * l / 12.0;
        let particle = mm * s * s;
        let ixx = mw * b * b / 12.0;
        let iyy = rod + mw * (a * a / 12.0 + d * d) + particle;
        let izz = rod + mw * ((a * a + b * b) / 12.0 + d * d) + particle;
        let rate = 2.0 * mm * s * s_dot;
        ([ixx, iyy, izz], [0.0, rate, rate])
    }

    pub fn thesis_mass_properties(v: &Vehicle, s: f64, s_dot: f64) -> MassProperties {
        let m = v.mass_kg;
        let mm = moving_mass(v);
        let ([ixx, iyy_q, izz_q], [_, iq_dot, _]) = inertia_about_q(v, s, s_dot);
        let first_moment = wing_mass(v) * wing_centre(v) + mm * s;
        let extra = first_moment * first_moment / m;
        let extra_dot = 2.0 * mm / m * first_moment * s_dot;
        let (rho_x, rho_x_dot) = centre_of_mass(v, s, s_dot);
        MassProperties {
            mass: m,
            ixx,
            iyy: iyy_q + extra,
            izz: izz_q + extra,
            iyy_dot: iq_dot + extra_dot,
            izz_dot: iq_dot + extra_dot,
            rho_x,
            rho_x_dot,
        }
    }

    pub fn centroidal_mass_properties(v: &Vehicle, s: f64, s_dot: f64) -> MassProperties {
        let m = v.mass_kg;
        let ([ixx, iyy_q, izz_q], [_, iq_dot, _]) = inertia_about_q(v, s, s_dot);
        let (rho_x, rho_x_dot) = centre_of_mass(v, s, s_dot);
        let shift = m * rho_x * rho_x;
        let shift_dot = 2.0 * m * rho_x * rho_x_dot;
        MassProperties {
            mass: m,
            ixx,
            iyy: iyy_q - shift,
            izz: izz_q - shift,
            iyy_dot: iq_dot - shift_dot,
            izz_dot: iq_dot - shift_dot,
            rho_x,
            rho_x_dot,
        }
    }

    // ---- formulation/thesis.rs ----
    pub fn body_angular_acceleration(mp: &MassProperties, w: &Vec3, loads: &BladeLoads) -> Vec3 {
        let m_rho2 = mp.mass * mp.rho_x * mp.rho_x;
        let m_rho_rhodot = mp.mass * mp.rho_x * mp.rho_x_dot;
        let wx_dot = -(mp.izz - mp.iyy) * w[1] * w[2] / mp.ixx;
        let wy_dot = (loads.my
            - (mp.ixx - mp.izz - m_rho2) * w[0] * w[2]
            - (mp.iyy_dot + m_rho_rhodot) * w[1])
            / (mp.iyy + m_rho2);
        let wz_dot = (loads.mz
            - (mp.iyy - mp.ixx + m_rho2) * w[0] * w[1]
            - (mp.izz_dot + m_rho_rhodot) * w[2])
            / (mp.izz + m_rho2);
        [wx_dot, wy_dot, wz_dot]
    }

    #[derive(Debug, Clone, Copy)]
    pub struct BodyFrame {
        pub trig: EulerTrig,
        pub rot: Mat3,
        pub omega: Vec3,
        pub v_body: Vec3,
    }

    impl BodyFrame {
        fn with_rotation(y: &[f64; 12], trig: EulerTrig, rot: Mat3, wind: Vec3) -> Self {
            let v_air = [y[3] - wind[0], y[4] - wind[1], y[5] - wind[2]];
            Self {
                trig,
                rot,
                omega: body_rates(&trig, y[9], y[10], y[11]),
                v_body: mat_vec(&rot, &v_air),
            }
        }

        pub fn in_air(y: &[f64; 12], t: f64, air: &Air) -> (Self, Vec3) {
            let trig = EulerTrig::new(y[6], y[7], y[8]);
            let rot = inertial_to_body(&trig);
            if air.still() {
                let frame = Self::with_rotation(y, trig, rot, [0.0; 3]);
                return (frame, frame.omega);
            }
            let (wind, along_span) = air.wind_at(t, &[y[0], y[1], y[2]], &rot[0]);
            let frame = Self::with_rotation(y, trig, rot, wind);
            let d = mat_vec(&rot, &along_span);
            let w = frame.omega;
            (frame, [w[0], w[1] + d[2], w[2] - d[1]])
        }
    }

    pub fn accelerations(
        frame: &BodyFrame,
        rates: [f64; 3],
        mp: &MassProperties,
        loads: &BladeLoads,
        gravity: f64,
    ) -> ([f64; 3], Vec3) {
        let wd = body_angular_acceleration(mp, &frame.omega, loads);
        let euler = euler_accelerations(&frame.trig, rates, wd);
        let f = mat_t_vec(&frame.rot, &[0.0, loads.fy, loads.fz]);
        let inv_m = 1.0 / mp.mass;
        (euler, [f[0] * inv_m, f[1] * inv_m, f[2] * inv_m - gravity])
    }

    pub fn thesis_derivative(
        blade: &Blade,
        vehicle: &Vehicle,
        air: &Air,
        t: f64,
        y: &[f64; 12],
        law: &MassLaw,
        dy: &mut [f64; 12],
    ) {
        let (s, s_dot) = law.eval(t, y[7], y[10]);
        let (frame, omega_aero) = BodyFrame::in_air(y, t, air);
        let mp = thesis_mass_properties(vehicle, s, s_dot);
        let rho = air.density(&[y[0], y[1], y[2]]);
        let loads = blade.loads(&frame.v_body, &omega_aero, 0.0, rho);
        let (euler, acc) = accelerations(
            &frame,
            [y[9], y[10], y[11]],
            &mp,
            &loads,
            air.gravity(&[y[0], y[1], y[2]]),
        );
        dy[0] = y[3];
        dy[1] = y[4];
        dy[2] = y[5];
        dy[3] = acc[0];
        dy[4] = acc[1];
        dy[5] = acc[2];
        dy[6] = y[9];
        dy[7] = y[10];
        dy[8] = y[11];
        dy[9] = euler[0];
        dy[10] = euler[1];
        dy[11] = euler[2];
    }

    // ---- formulation/rigid_body.rs ----
    pub const QUAT_NORM_GAIN: f64 = 1.0;

    pub fn rotational_acceleration(mp: &MassProperties, w: &Vec3, m: &Vec3) -> Vec3 {
        let iw = [mp.ixx * w[0], mp.iyy * w[1], mp.izz * w[2]];
        let gyro = cross(w, &iw);
        [
            (m[0] - gyro[0]) / mp.ixx,
            (m[1] - mp.iyy_dot * w[1] - gyro[1]) / mp.iyy,
            (m[2] - mp.izz_dot * w[2] - gyro[2]) / mp.izz,
        ]
    }

    pub fn quaternion_rate(q: &Quat, w: &Vec3) -> Quat {
        let d = quat_mul(q, &[0.0, w[0], w[1], w[2]]);
        let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        let k = QUAT_NORM_GAIN * (1.0 - n2);
        [
            0.5 * d[0] + k * q[0],
            0.5 * d[1] + k * q[1],
            0.5 * d[2] + k * q[2],
            0.5 * d[3] + k * q[3],
        ]
    }

    fn euler_of(r_bi: &Mat3, w: &Vec3) -> ([f64; 3], [f64; 3]) {
        let angles = euler_from_body_to_inertial(r_bi);
        let mut e = EulerTrig::new(angles[0], angles[1], angles[2]);
        if e.ct.abs() < 1e-12 {
            e.ct = 1e-12_f64.copysign(e.ct);
        }
        (angles, euler_rates(&e, w))
    }

    fn mass_state(
        vehicle: &Vehicle,
        t: f64,
        y: &[f64; 13],
        law: &MassLaw,
        r_bi: &Mat3,
    ) -> (f64, f64, MassProperties) {
        let (s, s_dot) = if law.reads_state() {
            let w = [y[10], y[11], y[12]];
            let (angles, rates) = euler_of(r_bi, &w);
            law.eval(t, angles[1], rates[1])
        } else {
            law.eval(t, 0.0, 0.0)
        };
        (s, s_dot, centroidal_mass_properties(vehicle, s, s_dot))
    }

    fn rigid_loads(
        blade: &Blade,
        air: &Air,
        t: f64,
        y: &[f64; 13],
        r_bi: &Mat3,
        rho_x: f64,
    ) -> BladeLoads {
        let pos = [y[0], y[1], y[2]];
        let rho = air.density(&pos);
        let w = [y[10], y[11], y[12]];
        if air.still() {
            let v_b = mat_t_vec(r_bi, &[y[3], y[4], y[5]]);
            return blade.loads(&v_b, &w, rho_x, rho);
        }
        let span = [r_bi[0][0], r_bi[1][0], r_bi[2][0]];
        let (wind, along_span) = air.wind_at(t, &pos, &span);
        let v_air = [y[3] - wind[0], y[4] - wind[1], y[5] - wind[2]];
        let v_b = mat_t_vec(r_bi, &v_air);
        let d = mat_t_vec(r_bi, &along_span);
        blade.loads(&v_b, &[w[0], w[1] + d[2], w[2] - d[1]], rho_x, rho)
    }

    pub fn rigid_derivative(
        blade: &Blade,
        vehicle: &Vehicle,
        air: &Air,
        t: f64,
        y: &[f64; 13],
        law: &MassLaw,
        dy: &mut [f64; 13],
    ) {
        let q = [y[6], y[7], y[8], y[9]];
        let w = [y[10], y[11], y[12]];
        let r_bi = quat_to_body_to_inertial(&q);
        let (_, _, mp) = mass_state(vehicle, t, y, law, &r_bi);
        let loads = rigid_loads(blade, air, t, y, &r_bi, mp.rho_x);
        let f = mat_vec(&r_bi, &[0.0, loads.fy, loads.fz]);
        let inv_m = 1.0 / mp.mass;
        let wd = rotational_acceleration(&mp, &w, &[0.0, loads.my, loads.mz]);
        let qd = quaternion_rate(&q, &w);
        dy[0] = y[3];
        dy[1] = y[4];
        dy[2] = y[5];
        dy[3] = f[0] * inv_m;
        dy[4] = f[1] * inv_m;
        dy[5] = f[2] * inv_m - air.gravity(&[y[0], y[1], y[2]]);
        dy[6..10].copy_from_slice(&qd);
        dy[10..13].copy_from_slice(&wd);
    }
}

/// The models under test: Case 2 (moving mass, 20 nodes) in still air and in a log-law wind
/// with turbulence (the non-still branches).
fn scenarios() -> Vec<Scenario> {
    let still = Scenario::preset("case2").unwrap();
    let mut windy = still.clone();
    windy.initial.z_m = 20.0;
    let windy = windy
        .with(
            "environment.wind",
            serde_json::json!([
                { "kind": "log-law", "velocity_ref_m_s": [3.0, 1.0] },
                { "kind": "turbulence", "wind_20ft_m_s": 3.0, "seed": 7 }
            ]),
        )
        .unwrap();
    vec![still, windy]
}

/// The kernels to force: the portable one always, AVX2+FMA where the CPU has it.
fn kernels() -> Vec<NodeKernel> {
    NodeKernel::ALL
        .into_iter()
        .filter(|k| k.available())
        .collect()
}

/// The round-off floor of each component of a right-hand side `f` at `y`: the largest change
/// of the component when every state component moves by one or two ulps (four patterns). A
/// component that sums large terms of opposite sign (the gyroscopic terms at 75 rad/s, the
/// parallel-axis shift) cannot be reproduced more closely than this by any reordering of the
/// same arithmetic.
fn round_off_floor<const N: usize>(y: &[f64; N], f: impl Fn(&[f64; N], &mut [f64; N])) -> [f64; N] {
    let mut base = [0.0; N];
    f(y, &mut base);
    let mut floor = [0.0f64; N];
    for pattern in 0..4usize {
        let mut yp = *y;
        for (i, v) in yp.iter_mut().enumerate() {
            let k = [-2.0, -1.0, 1.0, 2.0][(i + pattern * 3) % 4];
            *v *= 1.0 + k * f64::EPSILON;
        }
        let mut out = [0.0; N];
        f(&yp, &mut out);
        for i in 0..N {
            floor[i] = floor[i].max((out[i] - base[i]).abs());
        }
    }
    floor
}

/// Asserts `new` agrees with `old` to 1e-12 relative as vectors, and per component to 1e-12
/// of the component or within 10 times its round-off floor (see [`round_off_floor`]),
/// wherever the component is not tiny against the vector's norm.
fn assert_agrees(new: &[f64], old: &[f64], floor: &[f64], what: &str) {
    let norm = old.iter().map(|v| v * v).sum::<f64>().sqrt();
    let diff = new
        .iter()
        .zip(old)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt();
    assert!(
        diff <= 1e-12 * norm,
        "{what}: |new - old| = {diff:e} against |old| = {norm:e}\nnew {new:?}\nold {old:?}"
    );
    for (i, (a, b)) in new.iter().zip(old).enumerate() {
        assert!(a.is_finite(), "{what}: component {i} is {a}");
        if b.abs() > 1e-9 * norm {
            let err = (a - b).abs();
            assert!(
                err <= 1e-12 * b.abs() || err <= 10.0 * floor[i],
                "{what}: component {i}: new {a:e}, old {b:e}, round-off floor {:e}",
                floor[i]
            );
        }
    }
}

/// A moving-mass law: still at s (slope 0) or moving at s_dot through s at t.
/// Checks the right-hand side `rhs` (run with each kernel this CPU has) against `reference`
/// at `y`: within 1e-12 of its norm and each component within its round-off floor
/// ([`assert_agrees`]), and every kernel the same bits as the first (plain arithmetic in
/// each). On a CPU without AVX2 only the portable kernel runs, and the bit check has nothing
/// to compare; `the_kernels_give_identical_loads` says so.
fn agrees_on_every_kernel<const N: usize>(
    y: &[f64; N],
    reference: impl Fn(&[f64; N], &mut [f64; N]),
    mut rhs: impl FnMut(NodeKernel, &mut [f64; N]),
    what: &str,
) -> Result<(), TestCaseError> {
    let mut old = [0.0; N];
    reference(y, &mut old);
    let floor = round_off_floor(y, reference);
    let mut first: Option<[f64; N]> = None;
    for kernel in kernels() {
        let mut new = [0.0; N];
        rhs(kernel, &mut new);
        assert_agrees(&new, &old, &floor, &format!("{what} {kernel:?} at {y:?}"));
        let bits = |v: &[f64; N]| v.map(f64::to_bits);
        let first = *first.get_or_insert(new);
        prop_assert_eq!(bits(&new), bits(&first), "{} {:?}", what, kernel);
    }
    Ok(())
}

fn law(t: f64, s: f64, s_dot: f64, phase: bool) -> MassLaw {
    if phase {
        MassLaw::PhaseSine {
            phi1: s * 100.0,
            r_ub: 0.0125,
        }
    } else {
        MassLaw::Linear {
            t0: t,
            s0: s,
            slope: s_dot,
        }
    }
}

fn state12() -> impl Strategy<Value = [f64; 12]> {
    (
        (-5.0..5.0f64, -5.0..5.0f64, -30.0..30.0f64),
        (-3.0..3.0f64, -3.0..3.0f64, -3.0..1.0f64),
        (-1.2..1.2f64, -2.0e3..2.0e3f64, -3.0..3.0f64),
        (-5.0..5.0f64, -150.0..150.0f64, -20.0..20.0f64),
    )
        .prop_map(|(p, v, a, r)| [p.0, p.1, p.2, v.0, v.1, v.2, a.0, a.1, a.2, r.0, r.1, r.2])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn thesis_rhs_agrees_with_the_scalar_reference(
        y in state12(),
        t in 0.0..20.0f64,
        s in 0.0..0.041f64,
        s_dot in prop_oneof![Just(0.0), -0.5..0.5f64],
        phase in any::<bool>(),
    ) {
        for scenario in scenarios() {
            let mut model = Thesis::build(&scenario).unwrap();
            let blade = reference::Blade::of(&model.aero);
            let law = law(t, s, s_dot, phase);
            let frozen = model.clone();
            let reference = |y: &[f64; 12], out: &mut [f64; 12]| {
                reference::thesis_derivative(&blade, &frozen.vehicle, &frozen.air, t, y, &law, out)
            };
            let rhs = |kernel: NodeKernel, out: &mut [f64; 12]| {
                model.aero.set_kernel(kernel).unwrap();
                model.derivative(t, &y, &law, out);
            };
            agrees_on_every_kernel(&y, reference, rhs, "thesis")?;
        }
    }

    #[test]
    fn rigid_body_rhs_agrees_with_the_scalar_reference(
        y in state12(),
        t in 0.0..20.0f64,
        s in 0.0..0.041f64,
        s_dot in prop_oneof![Just(0.0), -0.5..0.5f64],
        phase in any::<bool>(),
        norm in 0.98..1.02f64,
    ) {
        for scenario in scenarios() {
            let mut model = RigidBody::build(&scenario).unwrap();
            let blade = reference::Blade::of(&model.aero);
            let mut y13 = model.state_from_q(&y, s, s_dot);
            // a quaternion slightly off unit norm, as the integrator carries it
            for q in &mut y13[6..10] {
                *q *= norm;
            }
            let law = law(t, s, s_dot, phase);
            let frozen = model.clone();
            let reference = |y: &[f64; 13], out: &mut [f64; 13]| {
                reference::rigid_derivative(&blade, &frozen.vehicle, &frozen.air, t, y, &law, out)
            };
            let rhs = |kernel: NodeKernel, out: &mut [f64; 13]| {
                model.aero.set_kernel(kernel).unwrap();
                model.derivative(t, &y13, &law, out);
            };
            agrees_on_every_kernel(&y13, reference, rhs, "rigid-body")?;
        }
    }
}

#[test]
fn the_kernels_give_identical_loads() {
    // Plain arithmetic in both (no contraction into FMA), so AVX2 and portable are bit-equal.
    let scenario = Scenario::preset("case2").unwrap();
    let mut model = Thesis::build(&scenario).unwrap();
    if kernels().len() < 2 {
        eprintln!(
            "only the portable node kernel runs on this CPU (no AVX2+FMA): the kernel bit checks \
             here and in the right-hand-side agreement tests have nothing to compare"
        );
    }
    let mut results = Vec::new();
    for kernel in kernels() {
        model.aero.set_kernel(kernel).unwrap();
        for (v, w, off) in [
            ([0.1, 0.05, -0.9], [0.3, -1.0, 75.0], 0.0),
            ([0.5, -0.8, 0.4], [5.0, 20.0, -40.0], 0.01),
            ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.0),
        ] {
            results.push((kernel, model.aero.loads(&v, &w, off, 1.2)));
        }
    }
    let n = results.len() / kernels().len();
    for (k, r) in results.iter().enumerate().skip(n) {
        assert_eq!(
            r.1,
            results[k % n].1,
            "{:?} against {:?}",
            r.0,
            results[k % n].0
        );
    }
}

#[test]
fn avx2_is_reported_only_where_the_cpu_has_it() {
    assert!(NodeKernel::Portable.available());
    let mut model = Thesis::build(&Scenario::preset("baseline").unwrap()).unwrap();
    if !NodeKernel::Avx2Fma.available() {
        assert!(model.aero.set_kernel(NodeKernel::Avx2Fma).is_err());
    } else {
        assert!(model.aero.set_kernel(NodeKernel::Avx2Fma).is_ok());
        assert_eq!(model.aero.kernel(), NodeKernel::Avx2Fma);
    }
}
