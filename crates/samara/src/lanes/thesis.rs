//! The thesis right-hand side (as [`crate::formulation::thesis`]) for [`LANES`] vehicles at
//! once, in structure-of-arrays form: every quantity is a `[f64; LANES]`, one vehicle per
//! lane, and each lane has its own constants, time, state and moving-mass law.
//!
//! Lanes never mix: no operation reads another lane, the trigonometry is
//! [`crate::trig`] (plain arithmetic, no fused multiply-add), and nodes padding a lane to the
//! longest lane's count add exact zeros to its sums, so a lane's derivative is the same bits whatever the other
//! lanes hold, whichever lane it sits in, and whether the AVX2 or the portable build of the
//! kernel runs.

// The kernels walk parallel lane arrays by index.
#![allow(clippy::needless_range_loop)]

use crate::actuator::MassLaw;
use crate::formulation::thesis::Thesis;
use crate::trig::sin_cos_lanes;
use crate::wind::WindField;

use super::kernel::{LaneKernel, LaneRef};
use super::wing::LaneWing;

pub use super::kernel::{Lane, LANES};

/// A state per lane, component-major: `y[i][l]` is component i of lane l (the 12 components
/// of [`crate::formulation::thesis`]'s state).
pub type LaneState = [Lane; 12];

/// Constants of the vehicles in the lanes (constant gravity and density; a uniform steady
/// wind, or a wind that varies in time or space, evaluated per lane from the lane's own
/// [`WindField`] which the caller passes to [`LaneModel::derivative_in`]).
#[derive(Debug, Clone)]
pub struct LaneModel {
    mass: Lane,
    inv_mass: Lane,
    moving_mass: Lane,
    /// m_w (l + a)/2, the wing's first moment about Q.
    wing_moment: Lane,
    /// 2 m_m / m (eq 3-4).
    two_mm_over_m: Lane,
    ixx: Lane,
    /// I_yy and I_zz about Q without the moving mass (eq C-11).
    iyy_fixed: Lane,
    izz_fixed: Lane,
    gravity: Lane,
    density: Lane,
    /// The uniform steady wind W (m/s, inertial axes) of each lane, component-major; +0 in
    /// still air, where subtracting it changes no bit (and +0 in a lane whose wind varies).
    wind: [Lane; 3],
    /// The wings' node tables.
    wing: LaneWing,
}

impl Default for LaneModel {
    fn default() -> Self {
        Self {
            mass: [1.0; LANES],
            inv_mass: [1.0; LANES],
            moving_mass: [0.0; LANES],
            wing_moment: [0.0; LANES],
            two_mm_over_m: [0.0; LANES],
            ixx: [1.0; LANES],
            iyy_fixed: [1.0; LANES],
            izz_fixed: [1.0; LANES],
            gravity: [0.0; LANES],
            density: [0.0; LANES],
            wind: [[0.0; LANES]; 3],
            wing: LaneWing::default(),
        }
    }
}

impl LaneModel {
    /// Puts `model`'s vehicle in lane `lane`. The caller has checked the model is batchable
    /// (constant gravity and density, the wing enabled): the lane takes gravity and density at
    /// the origin, and a wind of `steady` components only as their sum
    /// ([`crate::wind::WindField::uniform`]); any other wind is evaluated at each call of
    /// [`LaneModel::derivative_in`] from the model's field, which the caller passes.
    pub fn set_lane(&mut self, lane: usize, model: &Thesis) {
        let v = &model.vehicle;
        let m = v.mass_kg;
        let (ms, mw, mm) = (v.seed_mass(), v.wing_mass(), v.moving_mass());
        let (a, b, l) = (v.wing_span_a_m, v.wing_width_b_m, v.seed_length_l_m);
        let d = v.wing_centre();
        // the same operations as Vehicle::inertia_about_q (twelfths multiplied), so
        // I_zz - I_yy, which cancels in D-45, rounds as in the scalar path
        const TWELFTH: f64 = 1.0 / 12.0;
        let rod = ms * l * l * TWELFTH;
        self.mass[lane] = m;
        self.inv_mass[lane] = 1.0 / m;
        self.moving_mass[lane] = mm;
        self.wing_moment[lane] = mw * d;
        self.two_mm_over_m[lane] = 2.0 * mm * (1.0 / m);
        // eq C-11 without the particle term m_m s^2
        self.ixx[lane] = mw * b * b * TWELFTH;
        self.iyy_fixed[lane] = rod + mw * (a * a * TWELFTH + d * d);
        self.izz_fixed[lane] = rod + mw * ((a * a + b * b) * TWELFTH + d * d);
        self.gravity[lane] = model.air.gravity(&[0.0; 3]);
        self.density[lane] = model.air.density(&[0.0; 3]);
        let wind = model.air.wind.uniform();
        let wind = wind.unwrap_or_default();
        for i in 0..3 {
            self.wind[i][lane] = wind[i];
        }
        self.wing.set_lane(lane, &model.aero);
    }

    /// dy/dt of every lane at its own time `t`, state `y` and moving-mass law `laws`, every
    /// lane in still air or its uniform steady wind (a lane whose wind varies flies in still
    /// air here: use [`LaneModel::derivative_in`]).
    /// The laws are evaluated together ([`MassLaw::eval_lanes`]: the sinusoids' sines from one
    /// vector sin/cos), each lane getting the bits [`MassLaw::eval`] gives it alone.
    pub fn derivative(&self, t: &Lane, y: &LaneState, laws: &[MassLaw; LANES], dy: &mut LaneState) {
        self.derivative_in(t, y, laws, &[None; LANES], dy);
    }

    /// [`LaneModel::derivative`] with `winds[l]` the field of lane l where its wind varies
    /// (None: its uniform steady wind or still air): the wind and its gradient along the span
    /// are evaluated for that lane alone at its own time and position, as
    /// `BodyFrame::in_air` evaluates them.
    pub fn derivative_in(
        &self,
        t: &Lane,
        y: &LaneState,
        laws: &[MassLaw; LANES],
        winds: &[Option<&WindField>; LANES],
        dy: &mut LaneState,
    ) {
        let (s, s_dot) = MassLaw::eval_lanes(laws, t, &y[7], &y[10]);
        kernel_built(self, t, y, winds, &s, &s_dot, dy);
    }
}

/// Whether the AVX2 build of the kernel can run here (cached by the standard library).
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn avx2_available() -> bool {
    crate::aero::NodeKernel::Avx2Fma.available()
}

impl LaneKernel<12> for LaneModel {
    type One = Thesis;

    fn set_lane(&mut self, lane: usize, model: &Thesis) {
        LaneModel::set_lane(self, lane, model);
    }

    /// [`LaneModel::derivative_in`] with each varying lane's own field.
    #[inline]
    fn derivative(
        &self,
        t: &Lane,
        y: &LaneState,
        laws: &[MassLaw; LANES],
        flights: &[Option<LaneRef<'_, Thesis>>; LANES],
        dy: &mut LaneState,
    ) {
        let winds: [Option<&WindField>; LANES] =
            std::array::from_fn(|l| flights[l].filter(|f| f.varying).map(|f| &f.model.air.wind));
        self.derivative_in(t, y, laws, &winds, dy);
    }
}

avx2_dispatch! {
    /// [`kernel`] in the build the CPU can run (the AVX2 one: FMA enabled for the target,
    /// but no fused operation is written, and Rust does not contract `a * b + c`, so the bits
    /// equal the baseline build's).
    fn kernel_built / kernel_avx2(
        m: &LaneModel,
        t: &Lane,
        y: &LaneState,
        winds: &[Option<&WindField>; LANES],
        s: &Lane,
        s_dot: &Lane,
        dy: &mut LaneState,
    ) => kernel;
}

/// The right-hand side of every lane: the same equations as
/// [`crate::formulation::thesis::Thesis`]'s `derivative`, in still air, a uniform steady wind,
/// or (lanes with a field in `winds`) a wind evaluated at the lane's time and position.
#[inline(always)]
fn kernel(
    m: &LaneModel,
    t: &Lane,
    y: &LaneState,
    winds: &[Option<&WindField>; LANES],
    s: &Lane,
    s_dot: &Lane,
    dy: &mut LaneState,
) {
    let (st, ct) = sin_cos_lanes(y[6]);
    let (sp, cp) = sin_cos_lanes(y[7]);
    let (ss, cs) = sin_cos_lanes(y[8]);
    let (td, pd, sd) = (y[9], y[10], y[11]);
    let mut rot = [[[0.0; LANES]; 3]; 3];
    let mut omega = [[0.0; LANES]; 3];
    let mut v_body = [[0.0; LANES]; 3];
    for l in 0..LANES {
        // eq A-7
        let r = [
            [cp[l] * ct[l], sp[l] * ct[l], st[l]],
            [
                -sp[l] * cs[l] - cp[l] * st[l] * ss[l],
                cp[l] * cs[l] - sp[l] * st[l] * ss[l],
                ct[l] * ss[l],
            ],
            [
                sp[l] * ss[l] - cp[l] * st[l] * cs[l],
                -cp[l] * ss[l] - sp[l] * st[l] * cs[l],
                ct[l] * cs[l],
            ],
        ];
        // eq B-9
        omega[0][l] = sd[l] + pd[l] * st[l];
        omega[1][l] = pd[l] * ct[l] * ss[l] - td[l] * cs[l];
        omega[2][l] = pd[l] * ct[l] * cs[l] + td[l] * ss[l];
        // eq 3-6 with the air-relative velocity v - W of Q (model notes, real air; as
        // BodyFrame::in_air): v_body = R (v - W); W = +0 in still air changes no bit
        let v_air = [
            y[3][l] - m.wind[0][l],
            y[4][l] - m.wind[1][l],
            y[5][l] - m.wind[2][l],
        ];
        for i in 0..3 {
            v_body[i][l] = r[i][0] * v_air[0] + r[i][1] * v_air[1] + r[i][2] * v_air[2];
            rot[i][0][l] = r[i][0];
            rot[i][1][l] = r[i][1];
            rot[i][2][l] = r[i][2];
        }
    }
    let varying = winds.iter().any(Option::is_some);
    let mut omega_aero = omega;
    if varying {
        air_in_lanes(t, y, winds, &rot, &omega, &mut v_body, &mut omega_aero);
    }
    let [fy, fz, my, mz] = m
        .wing
        .loads::<false>(&v_body, &omega_aero, &[0.0; LANES], &m.density);
    for l in 0..LANES {
        // eqs 3-3, 3-4, C-1 (the thesis's mass properties, erratum 1 kept)
        let (mass, mm, sl, sdl) = (m.mass[l], m.moving_mass[l], s[l], s_dot[l]);
        let particle = mm * sl * sl;
        let first_moment = m.wing_moment[l] + mm * sl;
        // the same operations as Vehicle::thesis_mass_properties, so I_zz - I_yy (which
        // cancels to m_w b^2 / 12 in D-45) carries no extra round-off
        let inv_mass = m.inv_mass[l];
        let extra = first_moment * first_moment * inv_mass;
        let extra_dot = m.two_mm_over_m[l] * first_moment * sdl;
        let rate = 2.0 * mm * sl * sdl;
        let ixx = m.ixx[l];
        let iyy = m.iyy_fixed[l] + particle + extra;
        let izz = m.izz_fixed[l] + particle + extra;
        let i_dot = rate + extra_dot;
        let rho_x = first_moment * inv_mass;
        let rho_x_dot = mm * sdl * inv_mass;
        let w = [omega[0][l], omega[1][l], omega[2][l]];
        let m_rho2 = mass * rho_x * rho_x;
        let m_rho_rhodot = mass * rho_x * rho_x_dot;
        // D-45: 0 = I_xx w_x' + (I_zz - I_yy) w_y w_z
        let wx_dot = -(izz - iyy) * w[1] * w[2] / ixx;
        // D-46
        let wy_dot = (my[l] - (ixx - izz - m_rho2) * w[0] * w[2] - (i_dot + m_rho_rhodot) * w[1])
            / (iyy + m_rho2);
        // D-47
        let wz_dot = (mz[l] - (iyy - ixx + m_rho2) * w[0] * w[1] - (i_dot + m_rho_rhodot) * w[2])
            / (izz + m_rho2);
        // inverse of eq B-10: velocity-product terms moved to the left-hand side
        let (stl, ctl, ssl, csl) = (st[l], ct[l], ss[l], cs[l]);
        let (tdl, pdl, sdl_) = (td[l], pd[l], sd[l]);
        let a_y = wy_dot + pdl * tdl * stl * ssl - pdl * sdl_ * ctl * csl - tdl * sdl_ * ssl;
        let a_z = wz_dot + pdl * tdl * stl * csl + pdl * sdl_ * ctl * ssl - tdl * sdl_ * csl;
        let phi_dd = (a_y * ssl + a_z * csl) / ctl;
        let theta_dd = a_z * ssl - a_y * csl;
        let psi_dd = wx_dot - phi_dd * stl - pdl * tdl * ctl;
        // E-3, E-4, E-5 with F_xb = 0: v' = R^T F_b / m - g e_z
        let inv_m = m.inv_mass[l];
        for i in 0..3 {
            let f = rot[1][i][l] * fy[l] + rot[2][i][l] * fz[l];
            dy[3 + i][l] = f * inv_m;
        }
        dy[5][l] -= m.gravity[l];
        dy[0][l] = y[3][l];
        dy[1][l] = y[4][l];
        dy[2][l] = y[5][l];
        dy[6][l] = tdl;
        dy[7][l] = pdl;
        dy[8][l] = sdl_;
        dy[9][l] = theta_dd;
        dy[10][l] = phi_dd;
        dy[11][l] = psi_dd;
    }
}

/// The lanes whose wind varies (a field in `winds`): the wind W and its derivative dW/ds along
/// the span at the lane's time and position of Q (the span is the body x axis, `rot`'s first
/// row), as `BodyFrame::in_air`: Q's air-relative velocity in the body frame R (v - W) (eq 3-6)
/// replaces `v_body`, and the rates the blade elements see become omega_y + (R dW/ds)_z and
/// omega_z - (R dW/ds)_y (the element at lever arm l moves by -l dW/ds relative to the air it
/// is in; eq 3-11). Other lanes are left alone. Kept out of line: it calls the wind field.
#[inline(never)]
fn air_in_lanes(
    t: &Lane,
    y: &LaneState,
    winds: &[Option<&WindField>; LANES],
    rot: &[[Lane; 3]; 3],
    omega: &[Lane; 3],
    v_body: &mut [Lane; 3],
    omega_aero: &mut [Lane; 3],
) {
    for l in 0..LANES {
        let Some(field) = winds[l] else { continue };
        let r: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| rot[i][j][l]));
        let (w, along) = field.at(t[l], &[y[0][l], y[1][l], y[2][l]], &r[0]);
        let v_air = [y[3][l] - w[0], y[4][l] - w[1], y[5][l] - w[2]];
        // as BodyFrame::in_air: R (v - W) and R dW/ds
        let v = crate::kinematics::mat_vec(&r, &v_air);
        let d = crate::kinematics::mat_vec(&r, &along);
        for i in 0..3 {
            v_body[i][l] = v[i];
        }
        omega_aero[1][l] = omega[1][l] + d[2];
        omega_aero[2][l] = omega[2][l] - d[1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formulation::Formulation;
    use crate::scenario::Scenario;

    /// The AVX2 and the portable builds of the kernel give the same bits (no fused
    /// multiply-add is written or contracted), over states spread by a fixed generator.
    #[test]
    fn both_builds_of_the_kernel_agree_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        {
            if !avx2_available() {
                return;
            }
            let mut model = LaneModel::default();
            // still air in lane 0, steady winds (one or two components) in the others
            let winds = [
                "[]",
                "[{kind=\"steady\", velocity_m_s=[0.3, 0.0, 0.0]}]",
                "[{kind=\"steady\", velocity_m_s=[-4.0, 2.5, 0.7]}]",
                "[{kind=\"steady\", velocity_m_s=[1.0, -1.0, 0.0]}, \
                  {kind=\"steady\", velocity_m_s=[0.5, 6.0, -0.2]}]",
            ];
            for (l, frac) in [0.0, 0.2, 0.5, 0.8].into_iter().enumerate() {
                let s = Scenario::preset("baseline")
                    .unwrap()
                    .with("vehicle.moving_mass_fraction", frac)
                    .unwrap()
                    .with("aero.nodes_per_panel", 3 + l as i64)
                    .unwrap()
                    .with_overrides(&[&format!("environment.wind={}", winds[l])])
                    .unwrap();
                model.set_lane(l, &Thesis::build(&s).unwrap());
            }
            let mut seed = 0x9e37_79b9_7f4a_7c15u64;
            let mut next = |scale: f64| {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                scale * ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            };
            for _ in 0..2000 {
                let mut y: LaneState = [[0.0; LANES]; 12];
                for (n, row) in y.iter_mut().enumerate() {
                    let scale = match n {
                        6 => 2.6,
                        7 => 3.2e3,
                        8 => 6.0,
                        9..=11 => 200.0,
                        _ => 10.0,
                    };
                    for v in row.iter_mut() {
                        *v = next(scale);
                    }
                }
                let s: Lane = std::array::from_fn(|_| next(0.08));
                let s_dot: Lane = std::array::from_fn(|_| next(0.2));
                let (mut a, mut b) = ([[0.0; LANES]; 12], [[0.0; LANES]; 12]);
                // SAFETY: AVX2 and FMA are present (checked above).
                let t = [0.0; LANES];
                let none = [None; LANES];
                unsafe { kernel_avx2(&model, &t, &y, &none, &s, &s_dot, &mut a) };
                kernel(&model, &t, &y, &none, &s, &s_dot, &mut b);
                for n in 0..12 {
                    for l in 0..LANES {
                        assert_eq!(
                            a[n][l].to_bits(),
                            b[n][l].to_bits(),
                            "component {n} lane {l}"
                        );
                    }
                }
            }
        }
    }
}
