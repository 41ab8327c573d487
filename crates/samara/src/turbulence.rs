//! Atmospheric turbulence as a frozen field carried by the mean wind (Taylor's hypothesis).
//!
//! The field is a deterministic, seeded, precomputed 1-D spatial series of the three velocity
//! components along the mean-wind direction. The caller evaluates it at the advection
//! coordinate `xi = (horizontal position) . e_wind - U t` (m), rotates the components
//! (along-wind, cross-wind, up) into the inertial frame and scales them by the intensities
//! of [`low_altitude`]. This module provides unit-variance series and the formulas.
//!
//! Sources: MIL-F-8785C §3.7 (continuous random turbulence: Dryden and von Kármán forms, the
//! low-altitude model for h < 1000 ft) and MIL-HDBK-1797 (the von Kármán forms with the
//! constant 1.339). The standards give the low-altitude formulas in feet and knots; everything
//! here is SI, converted at the edges with [`FT_TO_M`] and [`KT_TO_M_S`].
//!
//! ```
//! use samara::turbulence::{low_altitude, FrozenTurbulence, Severity, SpectrumForm};
//! let (sigma, scales) = low_altitude(10.0, Severity::Light.wind_20ft_m_s());
//! let field = FrozenTurbulence::new(SpectrumForm::VonKarman, scales, 200.0, 0.05, 7);
//! let (unit, _d_dxi) = field.at(-12.3);
//! let gust_up_m_s = sigma[2] * unit[2];
//! assert!(gust_up_m_s.is_finite());
//! ```

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::num_complex::Complex;
use rustfft::FftPlannerScalar;

/// One international foot in metres (exact).
pub const FT_TO_M: f64 = 0.3048;
/// One knot in m/s (1852 m per hour, exact).
pub const KT_TO_M_S: f64 = 1852.0 / 3600.0;
/// The von Kármán constant `a` in `(1 + (a L k)^2)` (MIL-HDBK-1797): the rounding of
/// Γ(1/3) / (√π Γ(5/6)) = 1.33898..., so the von Kármán spectra integrate to 1 within 1e-5.
pub const VON_KARMAN_A: f64 = 1.339;
/// The most grid points a [`FrozenTurbulence`] uses (2^24: 384 MiB of `f64` triples); a
/// longer request gets this many points and a shorter period (see [`FrozenTurbulence::period_m`]).
pub const MAX_POINTS: usize = 1 << 24;
/// The fewest grid points a [`FrozenTurbulence`] uses.
pub const MIN_POINTS: usize = 16;
/// The period is at least this many times the largest scale length.
pub const MIN_PERIOD_SCALES: f64 = 8.0;

/// The shape of the turbulence spectra (MIL-F-8785C §3.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumForm {
    /// Dryden (rational) spectra: exponential longitudinal correlation.
    Dryden,
    /// von Kármán spectra: the -5/3 inertial subrange, with MIL-HDBK-1797's constant 1.339.
    VonKarman,
}

/// Turbulence severity of the MIL-F-8785C low-altitude model, set by the wind at 20 ft.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// W20 = 15 kt.
    Light,
    /// W20 = 30 kt.
    Moderate,
    /// W20 = 45 kt.
    Severe,
}

impl Severity {
    /// The wind speed at 20 ft (6.1 m) above ground, m/s: MIL-F-8785C low altitude,
    /// W20 = 15, 30, 45 kt for light, moderate, severe.
    pub fn wind_20ft_m_s(self) -> f64 {
        let kt = match self {
            Severity::Light => 15.0,
            Severity::Moderate => 30.0,
            Severity::Severe => 45.0,
        };
        kt * KT_TO_M_S
    }
}

/// MIL-F-8785C low-altitude model (h < 1000 ft): intensities (sigma_u, sigma_v, sigma_w) in
/// m/s and scale lengths (L_u, L_v, L_w) in m at height `height_m` above ground with the wind
/// `w20_m_s` at 20 ft.
///
/// The height is clamped to [10 ft, 1000 ft] = [3.048 m, 304.8 m] before use (below 10 ft the
/// formulas degenerate; at 1000 ft they meet the medium-altitude isotropic values
/// L = 1000 ft, sigma_u = sigma_v = sigma_w). With h in ft:
/// sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
/// L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2.
/// A NaN height gives NaN results.
pub fn low_altitude(height_m: f64, w20_m_s: f64) -> ([f64; 3], [f64; 3]) {
    // m -> ft at the edge; the standard's fit is in feet.
    let h_ft = (height_m / FT_TO_M).clamp(10.0, 1000.0);
    let d = 0.177 + 0.000823 * h_ft;
    // sigma_w = 0.1 W20 is a ratio of speeds: the same in kt or m/s.
    let sigma_w = 0.1 * w20_m_s;
    let sigma_uv = sigma_w / d.powf(0.4);
    let l_w_ft = h_ft;
    let l_uv_ft = h_ft / d.powf(1.2);
    (
        [sigma_uv, sigma_uv, sigma_w],
        // ft -> m at the edge.
        [l_uv_ft * FT_TO_M, l_uv_ft * FT_TO_M, l_w_ft * FT_TO_M],
    )
}

/// One-sided spectrum (per rad/m) of component `c` (0 = u longitudinal, 1 = v, 2 = w
/// transverse) for unit variance and scale length `l_m`: Dryden:
/// Phi_u = (2L/pi) / (1 + (L k)^2), Phi_v,w = (L/pi) (1 + 3 (L k)^2) / (1 + (L k)^2)^2;
/// von Karman: Phi_u = (2L/pi) / (1 + (1.339 L k)^2)^(5/6),
/// Phi_v,w = (L/pi) (1 + 8/3 (1.339 L k)^2) / (1 + (1.339 L k)^2)^(11/6).
/// Each integrates to 1 over k in [0, inf).
///
/// The spectra are even in k, so a negative `k_rad_m` gives the value at |k|. A component
/// other than 0, 1, 2 gives NaN.
pub fn spectrum(form: SpectrumForm, component: usize, l_m: f64, k_rad_m: f64) -> f64 {
    let k = k_rad_m.abs();
    match (form, component) {
        // MIL-F-8785C §3.7, Dryden form (spatial, per rad/m, sigma = 1).
        (SpectrumForm::Dryden, 0) => {
            let lk2 = (l_m * k).powi(2);
            (2.0 * l_m / PI) / (1.0 + lk2)
        }
        (SpectrumForm::Dryden, 1 | 2) => {
            let lk2 = (l_m * k).powi(2);
            (l_m / PI) * (1.0 + 3.0 * lk2) / (1.0 + lk2).powi(2)
        }
        // MIL-F-8785C §3.7 / MIL-HDBK-1797, von Kármán form (a = 1.339).
        (SpectrumForm::VonKarman, 0) => {
            let alk2 = (VON_KARMAN_A * l_m * k).powi(2);
            (2.0 * l_m / PI) / (1.0 + alk2).powf(5.0 / 6.0)
        }
        (SpectrumForm::VonKarman, 1 | 2) => {
            let alk2 = (VON_KARMAN_A * l_m * k).powi(2);
            (l_m / PI) * (1.0 + 8.0 / 3.0 * alk2) / (1.0 + alk2).powf(11.0 / 6.0)
        }
        _ => f64::NAN,
    }
}

/// The theoretical integral length scale of component c (m): L for u, L/2 for v and w (both
/// forms). It is the integral over all lags of the normalised autocorrelation, (pi/2) Phi(0).
/// A component other than 0, 1, 2 gives NaN.
pub fn integral_scale(component: usize, l_m: f64) -> f64 {
    match component {
        0 => l_m,
        1 | 2 => 0.5 * l_m,
        _ => f64::NAN,
    }
}

/// Checks the inputs of [`FrozenTurbulence::new`]: every scale length finite and > 0, the
/// length finite and > 0, the spacing finite and > 0. The error names the first bad input.
pub fn validate(scales_m: [f64; 3], length_m: f64, dx_m: f64) -> Result<(), String> {
    for (c, l) in scales_m.iter().enumerate() {
        if !(l.is_finite() && *l > 0.0) {
            return Err(format!("scales_m[{c}] must be finite and > 0 (m), got {l}"));
        }
    }
    if !(length_m.is_finite() && length_m > 0.0) {
        return Err(format!(
            "length_m must be finite and > 0 (m), got {length_m}"
        ));
    }
    if !(dx_m.is_finite() && dx_m > 0.0) {
        return Err(format!("dx_m must be finite and > 0 (m), got {dx_m}"));
    }
    Ok(())
}

/// The number of grid points [`FrozenTurbulence::new`] uses for these inputs: the next power
/// of two >= max(`length_m`, 8 x largest scale) / `dx_m`, at least [`MIN_POINTS`] and at most
/// [`MAX_POINTS`]. Memory is 24 bytes per point. Invalid inputs (see [`validate`]) give
/// [`MIN_POINTS`].
pub fn grid_points(scales_m: [f64; 3], length_m: f64, dx_m: f64) -> usize {
    if validate(scales_m, length_m, dx_m).is_err() {
        return MIN_POINTS;
    }
    let l_max = scales_m.iter().copied().fold(0.0, f64::max);
    let span = length_m.max(MIN_PERIOD_SCALES * l_max);
    // A relative 1e-12 slack so that a span of exactly 2^k dx is not pushed to 2^(k+1) by
    // rounding in the division.
    let cells = (span / dx_m) * (1.0 - 1e-12);
    if cells >= MAX_POINTS as f64 {
        return MAX_POINTS;
    }
    (cells.ceil() as usize)
        .next_power_of_two()
        .clamp(MIN_POINTS, MAX_POINTS)
}

/// A frozen, periodic, unit-variance turbulence field: three independent components
/// (along-wind u, cross-wind v, up w) sampled on a uniform grid along the mean-wind
/// direction, interpolated by [`FrozenTurbulence::at`].
///
/// Generated by deterministic-amplitude, random-phase spectral synthesis: each positive
/// wavenumber bin k_j = 2 pi j / (N dx), j = 1 .. N/2 - 1, carries the variance
/// Phi(k_j) dk of the target one-sided [`spectrum`] (renormalised so that the bins sum to
/// exactly 1) with a phase uniform on [0, 2 pi); the mean (j = 0) and the Nyquist bin are
/// empty. Over one period the grid's variance and spectrum therefore match the target exactly;
/// the content at wavelengths longer than the period (k < pi / period) is missing and, through
/// the renormalisation, redistributed over the resolved bins, so choose the period much longer
/// than the largest scale when the low-wavenumber end matters (see [`MIN_PERIOD_SCALES`]).
#[derive(Clone)]
pub struct FrozenTurbulence {
    form: SpectrumForm,
    scales_m: [f64; 3],
    dx_m: f64,
    inv_dx: f64,
    mask: usize,
    resolved: [f64; 3],
    nodes: Vec<[f64; 3]>,
}

impl std::fmt::Debug for FrozenTurbulence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrozenTurbulence")
            .field("form", &self.form)
            .field("scales_m", &self.scales_m)
            .field("dx_m", &self.dx_m)
            .field("len", &self.nodes.len())
            .field("period_m", &self.period_m())
            .finish_non_exhaustive()
    }
}

/// The fields [`FrozenTurbulence::shared`] keeps, newest last.
static SHARED: Mutex<Vec<(FieldKey, Arc<FrozenTurbulence>)>> = Mutex::new(Vec::new());

/// The most fields [`FrozenTurbulence::shared`] keeps.
pub const SHARED_FIELDS: usize = 16;

/// The largest field [`FrozenTurbulence::shared`] keeps (grid points: 24 MiB of `f64`
/// triples); a larger one is built for its caller alone.
pub const SHARED_MAX_POINTS: usize = 1 << 20;

/// The most grid points [`FrozenTurbulence::shared`] keeps in all (96 MiB of `f64` triples):
/// the oldest fields go first.
pub const SHARED_TOTAL_POINTS: usize = 1 << 22;

/// The inputs of [`FrozenTurbulence::new`], compared bit for bit.
#[derive(Clone, Copy, PartialEq, Eq)]
struct FieldKey {
    form: SpectrumForm,
    scales_m: [u64; 3],
    length_m: u64,
    dx_m: u64,
    seed: u64,
}

impl FrozenTurbulence {
    /// [`FrozenTurbulence::new`], shared: the field of the same inputs (bit for bit) built
    /// earlier in this process if it is among the last [`SHARED_FIELDS`] asked for, else a new
    /// one. The field is a pure function of its inputs, so sharing changes no value; it saves
    /// the spectral synthesis (several ms) when several flights fly the same air (the vehicles
    /// of a study in one seed's turbulence). Fields over [`SHARED_MAX_POINTS`] are not kept, and
    /// all kept fields hold at most [`SHARED_TOTAL_POINTS`].
    pub fn shared(
        form: SpectrumForm,
        scales_m: [f64; 3],
        length_m: f64,
        dx_m: f64,
        seed: u64,
    ) -> Arc<Self> {
        let key = FieldKey {
            form,
            scales_m: scales_m.map(f64::to_bits),
            length_m: length_m.to_bits(),
            dx_m: dx_m.to_bits(),
            seed,
        };
        let lock = || {
            SHARED
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner())
        };
        if let Some((_, f)) = lock().iter().find(|(k, _)| *k == key) {
            return Arc::clone(f);
        }
        // built outside the lock: two threads may build the same field once each
        let field = Arc::new(Self::new(form, scales_m, length_m, dx_m, seed));
        if field.nodes.len() <= SHARED_MAX_POINTS {
            let mut kept = lock();
            if !kept.iter().any(|(k, _)| *k == key) {
                let points = |kept: &[(FieldKey, Arc<Self>)]| {
                    kept.iter().map(|(_, f)| f.nodes.len()).sum::<usize>()
                };
                while !kept.is_empty()
                    && (kept.len() >= SHARED_FIELDS
                        || points(&kept) + field.nodes.len() > SHARED_TOTAL_POINTS)
                {
                    kept.remove(0);
                }
                kept.push((key, Arc::clone(&field)));
            }
        }
        field
    }

    /// Unit-variance series of the three components over at least `length_m` of air (it is
    /// periodic beyond), spacing `dx_m`, scale lengths `scales_m`, generated from `seed`.
    ///
    /// Valid inputs: every scale finite and > 0, `length_m` finite and > 0, `dx_m` finite
    /// and > 0 (check with [`validate`]). Debug builds assert them; release builds do not panic
    /// but return a field whose values are all NaN, so misuse shows in the output.
    ///
    /// The grid has [`grid_points`] points: the next power of two >= max(`length_m`, 8 x
    /// largest scale) / `dx_m`, capped at [`MAX_POINTS`] = 2^24 (then the period is shorter
    /// than `length_m`: check [`FrozenTurbulence::period_m`]). Memory is 24 bytes per point;
    /// generation briefly needs about 36 more bytes per point and takes O(N log N).
    ///
    /// Component c draws its phases from `ChaCha8Rng::seed_from_u64(seed)` on stream c, so the
    /// components are independent and the field is a pure function of the inputs: the same
    /// inputs give bit-identical values on the same platform (the FFT is rustfft's scalar
    /// planner, so the CPU's SIMD features do not change the result).
    pub fn new(
        form: SpectrumForm,
        scales_m: [f64; 3],
        length_m: f64,
        dx_m: f64,
        seed: u64,
    ) -> Self {
        let valid = validate(scales_m, length_m, dx_m);
        debug_assert!(
            valid.is_ok(),
            "FrozenTurbulence::new: {}",
            valid.unwrap_err()
        );
        let n = grid_points(scales_m, length_m, dx_m);
        let mut field = FrozenTurbulence {
            form,
            scales_m,
            dx_m,
            inv_dx: 1.0 / dx_m,
            mask: n - 1,
            resolved: [f64::NAN; 3],
            nodes: vec![[f64::NAN; 3]; n],
        };
        if valid.is_err() {
            return field;
        }
        let period = n as f64 * dx_m;
        let dk = 2.0 * PI / period;
        let fft = FftPlannerScalar::<f64>::new().plan_fft_inverse(n);
        let mut buf = vec![Complex::new(0.0, 0.0); n];
        let mut amp = vec![0.0; n / 2];
        for (c, &l) in scales_m.iter().enumerate() {
            // Bin variances Phi(k_j) dk; the series' variance is exactly their sum.
            let mut total = 0.0;
            for (j, a) in amp.iter_mut().enumerate().skip(1) {
                let var_j = spectrum(form, c, l, j as f64 * dk) * dk;
                *a = var_j;
                total += var_j;
            }
            field.resolved[c] = total;
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(c as u64);
            buf.fill(Complex::new(0.0, 0.0));
            for (j, var_j) in amp.iter().enumerate().skip(1) {
                // x_n = sum_j A_j cos(k_j x_n + phi_j), A_j^2 / 2 = var_j / total.
                let a_j = (2.0 * var_j / total).sqrt();
                // 53 random bits -> uniform [0, 1): explicit so the mapping is ours to keep.
                let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                buf[j] = Complex::from_polar(a_j, 2.0 * PI * u);
            }
            // rustfft's inverse is unnormalised: x_n = sum_j X_j exp(+2 pi i j n / N); with
            // only positive bins filled, the real part is the cosine series above.
            fft.process(&mut buf);
            for (node, x) in field.nodes.iter_mut().zip(&buf) {
                node[c] = x.re;
            }
        }
        field
    }

    /// Components (along-wind, cross-wind, up) at xi (m) and their derivatives d/dxi (1/m);
    /// unit variance. No allocation, O(1): Catmull-Rom cubic Hermite interpolation on the
    /// periodic grid (C1; the derivative is the exact derivative of the interpolant). Works
    /// for any finite xi (negative too); beyond |xi| ~ 2^52 dx the grid position is no longer
    /// resolved and the value is that of some node. NaN xi gives NaN.
    ///
    /// The grid values have variance exactly 1; the interpolant between nodes is slightly
    /// smoother, so a record sampled off the nodes has a variance a little below 1 when the
    /// spacing is coarse relative to the smallest scale.
    #[inline]
    pub fn at(&self, xi: f64) -> ([f64; 3], [f64; 3]) {
        let s = xi * self.inv_dx;
        let f = s.floor();
        let t = s - f;
        // Saturating for huge |s|; two's complement and the power-of-two mask make negative
        // indices wrap correctly.
        let i = f as i64 as usize;
        let m = self.mask;
        let p0 = self.nodes[i.wrapping_sub(1) & m];
        let p1 = self.nodes[i & m];
        let p2 = self.nodes[i.wrapping_add(1) & m];
        let p3 = self.nodes[i.wrapping_add(2) & m];
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let d00 = 6.0 * (t2 - t);
        let d10 = 3.0 * t2 - 4.0 * t + 1.0;
        let d11 = 3.0 * t2 - 2.0 * t;
        let mut v = [0.0; 3];
        let mut d = [0.0; 3];
        for c in 0..3 {
            // Catmull-Rom node slopes, per cell.
            let m1 = 0.5 * (p2[c] - p0[c]);
            let m2 = 0.5 * (p3[c] - p1[c]);
            v[c] = h00 * p1[c] + h10 * m1 + h01 * p2[c] + h11 * m2;
            d[c] = (d00 * (p1[c] - p2[c]) + d10 * m1 + d11 * m2) * self.inv_dx;
        }
        (v, d)
    }

    /// The number of grid points N (a power of two).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false: a field has at least [`MIN_POINTS`] points.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The grid spacing (m).
    pub fn spacing_m(&self) -> f64 {
        self.dx_m
    }

    /// The period N dx (m): `at(xi + period_m())` equals `at(xi)` up to rounding.
    pub fn period_m(&self) -> f64 {
        self.nodes.len() as f64 * self.dx_m
    }

    /// The spectrum form the field was generated with.
    pub fn form(&self) -> SpectrumForm {
        self.form
    }

    /// The scale lengths (L_u, L_v, L_w) the field was generated with (m).
    pub fn scales_m(&self) -> [f64; 3] {
        self.scales_m
    }

    /// The grid values, node n at xi = n dx: (u, v, w), unit variance each.
    pub fn grid(&self) -> &[[f64; 3]] {
        &self.nodes
    }

    /// The fraction of each component's target variance that the grid's bins carry before
    /// the renormalisation to unit variance: the sum of Phi(k_j) dk over j = 1 .. N/2 - 1.
    /// The rest lies at wavelengths longer than the period (k < pi / period) or shorter than
    /// two cells; the renormalisation spreads it over the resolved bins, so the resolved
    /// spectrum is 1 / fraction times the target. Near 1 when period >> L >> dx. NaN for a
    /// field built from invalid input.
    pub fn resolved_variance_fraction(&self) -> [f64; 3] {
        self.resolved
    }

    /// The memory the grid holds (bytes): 24 per point.
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self.nodes.as_slice())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_shared_field_is_the_field_of_its_inputs_built_once() {
        let scales = [30.0, 15.0, 15.0];
        let a = FrozenTurbulence::shared(SpectrumForm::VonKarman, scales, 300.0, 0.1, 424_242);
        let b = FrozenTurbulence::shared(SpectrumForm::VonKarman, scales, 300.0, 0.1, 424_242);
        assert!(Arc::ptr_eq(&a, &b));
        let fresh = FrozenTurbulence::new(SpectrumForm::VonKarman, scales, 300.0, 0.1, 424_242);
        assert_eq!(a.nodes, fresh.nodes);
        // any other input is another field
        let c = FrozenTurbulence::shared(SpectrumForm::VonKarman, scales, 300.0, 0.1, 424_243);
        let d = FrozenTurbulence::shared(SpectrumForm::Dryden, scales, 300.0, 0.1, 424_242);
        assert!(!Arc::ptr_eq(&a, &c) && !Arc::ptr_eq(&a, &d) && a.nodes != c.nodes);
        // the cache stays bounded: after SHARED_FIELDS others, the first is built anew
        for seed in 0..SHARED_FIELDS as u64 + 1 {
            let _ = FrozenTurbulence::shared(SpectrumForm::Dryden, scales, 300.0, 0.1, seed);
        }
        let again = FrozenTurbulence::shared(SpectrumForm::VonKarman, scales, 300.0, 0.1, 424_242);
        assert!(!Arc::ptr_eq(&a, &again) && again.nodes == a.nodes);
    }

    use super::*;
    use rustfft::FftPlannerScalar;

    const FORMS: [SpectrumForm; 2] = [SpectrumForm::Dryden, SpectrumForm::VonKarman];

    /// The test scale lengths: MIL-F-8785C low altitude at 10 m (L_u = L_v = 67.37 m,
    /// L_w = 10 m).
    fn test_scales() -> [f64; 3] {
        low_altitude(10.0, 7.7).1
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn turbulence_spectrum_integrates_to_one() {
        // k = e^s: the integrand Phi(e^s) e^s decays exponentially at both ends, so the
        // trapezoid rule on s in [-40, 60] converges fast.
        for form in FORMS {
            for c in 0..3 {
                for l in [1.0, 10.0, 67.0, 533.4] {
                    let h = 1e-3;
                    let n = (100.0 / h) as usize;
                    let mut sum = 0.0;
                    for i in 0..=n {
                        let s = -40.0 + i as f64 * h;
                        let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                        sum += w * spectrum(form, c, l, s.exp()) * s.exp();
                    }
                    let integral = sum * h;
                    // 1.339 is a rounding of 1.33898..., so von Kármán is 1 within ~1e-5.
                    assert!(
                        (integral - 1.0).abs() < 2e-5,
                        "{form:?} c={c} L={l}: {integral}"
                    );
                }
            }
        }
    }

    #[test]
    fn turbulence_spectrum_at_zero_gives_integral_scale() {
        for form in FORMS {
            for c in 0..3 {
                let l = 67.0;
                let from_spectrum = 0.5 * PI * spectrum(form, c, l, 0.0);
                assert!(rel(from_spectrum, integral_scale(c, l)) < 1e-12);
                assert_eq!(spectrum(form, c, l, -0.3), spectrum(form, c, l, 0.3));
            }
            assert!(spectrum(form, 3, 1.0, 0.1).is_nan());
        }
        assert!(integral_scale(3, 1.0).is_nan());
    }

    #[test]
    fn turbulence_low_altitude_hand_values() {
        // Severities: 15, 30, 45 kt x 0.514444 m/s per kt.
        assert!(rel(Severity::Light.wind_20ft_m_s(), 7.716_667) < 1e-6);
        assert!(rel(Severity::Moderate.wind_20ft_m_s(), 15.433_333) < 1e-6);
        assert!(rel(Severity::Severe.wind_20ft_m_s(), 23.15) < 1e-6);

        // h = 50 ft = 15.24 m, W20 = 15 kt (light):
        //   sigma_w = 1.5 kt = 0.77167 m/s;
        //   d = 0.177 + 0.000823 * 50 = 0.21815; d^0.4 = 0.54388; d^1.2 = 0.16088;
        //   sigma_u = sigma_v = 0.77167 / 0.54388 = 1.41882 m/s;
        //   L_w = 50 ft = 15.24 m; L_u = L_v = 50 / 0.16088 = 310.79 ft = 94.728 m.
        let (s, l) = low_altitude(50.0 * 0.3048, Severity::Light.wind_20ft_m_s());
        assert!(rel(s[2], 0.77167) < 1e-4, "{s:?}");
        assert!(rel(s[0], 1.41882) < 1e-4, "{s:?}");
        assert_eq!(s[0], s[1]);
        assert!(rel(l[2], 15.24) < 1e-9, "{l:?}");
        assert!(rel(l[0], 94.728) < 1e-4, "{l:?}");
        assert_eq!(l[0], l[1]);

        // h = 10 m = 32.808 ft, W20 = 7.7 m/s: d = 0.20400; L_u = 32.808 / 0.14903 ft
        //   = 220.15 ft = 67.366 m; sigma_u / sigma_w = 1 / 0.52948 = 1.88863.
        let (s, l) = low_altitude(10.0, 7.7);
        assert!(rel(l[0], 67.366) < 1e-4, "{l:?}");
        assert!(rel(l[2], 10.0) < 1e-12, "{l:?}");
        assert!(rel(s[2], 0.77) < 1e-12);
        assert!(rel(s[0] / s[2], 1.88863) < 1e-4, "{s:?}");

        // At 1000 ft (304.8 m) d = 1: isotropic, L = 1000 ft = 304.8 m; above it is clamped.
        for h in [304.8, 1000.0] {
            let (s, l) = low_altitude(h, 10.0);
            for c in 0..3 {
                assert!(rel(s[c], 1.0) < 1e-12, "{s:?}");
                assert!(rel(l[c], 304.8) < 1e-12, "{l:?}");
            }
        }
        // Below 10 ft (3.048 m) it is clamped to 10 ft: L_w = 3.048 m,
        //   L_u = 10 / (0.18523)^1.2 ft = 75.64 ft = 23.055 m.
        for h in [0.0, 1.0, 3.048] {
            let (_, l) = low_altitude(h, 10.0);
            assert!(rel(l[2], 3.048) < 1e-12, "{l:?}");
            assert!(rel(l[0], 23.055) < 1e-4, "{l:?}");
        }
    }

    #[test]
    fn turbulence_validate_names_the_bad_input() {
        assert!(validate([1.0, 2.0, 3.0], 10.0, 0.1).is_ok());
        let e = validate([1.0, f64::NAN, 3.0], 10.0, 0.1).unwrap_err();
        assert!(e.contains("scales_m[1]"), "{e}");
        let e = validate([1.0, 2.0, 0.0], 10.0, 0.1).unwrap_err();
        assert!(e.contains("scales_m[2]"), "{e}");
        let e = validate([1.0, 2.0, 3.0], -1.0, 0.1).unwrap_err();
        assert!(e.contains("length_m"), "{e}");
        let e = validate([1.0, 2.0, 3.0], 10.0, f64::INFINITY).unwrap_err();
        assert!(e.contains("dx_m"), "{e}");
    }

    /// Release builds: bad input does not panic; the field is NaN.
    #[cfg(not(debug_assertions))]
    #[test]
    fn turbulence_bad_input_gives_nan_without_panic() {
        for (scales, length, dx) in [
            ([1.0, -1.0, 1.0], 10.0, 0.1),
            ([1.0, 1.0, 1.0], f64::NAN, 0.1),
            ([1.0, 1.0, 1.0], 10.0, 0.0),
        ] {
            let f = FrozenTurbulence::new(SpectrumForm::Dryden, scales, length, dx, 1);
            assert_eq!(f.len(), MIN_POINTS);
            let (v, d) = f.at(1.0);
            assert!(v.iter().chain(&d).all(|x| x.is_nan()));
        }
    }

    #[test]
    fn turbulence_grid_sizes() {
        let l = test_scales();
        // 20 s at 7.7 m/s = 154 m < 8 L_u = 538.9 m: 10779 cells -> 2^14, period 819.2 m.
        assert_eq!(grid_points(l, 20.0 * 7.7, 0.05), 1 << 14);
        // 3600 s at 7.7 m/s = 27720 m: 554400 cells -> 2^20, period 52428.8 m.
        assert_eq!(grid_points(l, 3600.0 * 7.7, 0.05), 1 << 20);
        // An exact power of two of cells is not rounded up.
        assert_eq!(
            grid_points(l, 77_000.0, 77_000.0 / (1 << 18) as f64),
            1 << 18
        );
        // Minimum and cap.
        assert_eq!(grid_points([0.1; 3], 0.1, 0.1), MIN_POINTS);
        assert_eq!(grid_points(l, 1e9, 0.05), MAX_POINTS);
        let f = FrozenTurbulence::new(SpectrumForm::Dryden, l, 154.0, 0.05, 3);
        assert_eq!(f.len(), 1 << 14);
        assert!(rel(f.period_m(), 819.2) < 1e-12);
        assert_eq!(f.memory_bytes(), 24 << 14);
        // A period of only 12 L_u: the wavelengths beyond it hold (2/pi) atan(pi L / P) of
        // the Dryden u variance (~ 16 %); w (L = 10 m) loses little at either end.
        let frac = f.resolved_variance_fraction();
        println!("20 s flight, Dryden, resolved fractions {frac:?}");
        let low_u = 2.0 / PI * (PI * l[0] / f.period_m()).atan();
        assert!(
            (frac[0] - (1.0 - low_u)).abs() < 0.01,
            "{frac:?} vs {low_u}"
        );
        assert!(frac[2] > 0.97 && frac[2] < 1.0, "{frac:?}");
        for form in FORMS {
            for (length, label) in [(154.0, "20 s"), (27_720.0, "3600 s"), (4288.0, "64 L_u")] {
                let f = FrozenTurbulence::new(form, l, length, 0.05, 3);
                println!(
                    "{form:?} {label}: N = {}, period {:.1} m, resolved {:?}",
                    f.len(),
                    f.period_m(),
                    f.resolved_variance_fraction()
                );
            }
        }
    }

    /// The normalised circular autocorrelation of a record (lag step = sample step).
    fn autocorrelation(x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let mean = x.iter().sum::<f64>() / n as f64;
        let mut buf: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
        let mut planner = FftPlannerScalar::<f64>::new();
        planner.plan_fft_forward(n).process(&mut buf);
        for z in buf.iter_mut() {
            *z = Complex::new(z.norm_sqr(), 0.0);
        }
        planner.plan_fft_inverse(n).process(&mut buf);
        let r0 = buf[0].re;
        buf.iter().map(|z| z.re / r0).collect()
    }

    /// Trapezoid integral of the autocorrelation up to its first zero crossing (interpolated)
    /// or up to `max_lag_m`, whichever comes first.
    fn integrate_autocorrelation(
        r: &[f64],
        step_m: f64,
        max_lag_m: f64,
        stop_at_zero: bool,
    ) -> f64 {
        let mut sum = 0.0;
        let max_i = (max_lag_m / step_m).round() as usize;
        for i in 0..max_i.min(r.len() - 1) {
            let (a, b) = (r[i], r[i + 1]);
            if stop_at_zero && b <= 0.0 {
                // Linear to the crossing.
                return sum + 0.5 * a * (a / (a - b)) * step_m;
            }
            sum += 0.5 * (a + b) * step_m;
        }
        sum
    }

    #[test]
    fn turbulence_record_statistics_match_the_model() {
        // A 10^4 s record at U = 7.7 m/s, dt = 0.05 s, through `at` at xi = U t: 77 km of
        // air = exactly one period (2^19 points, dx = 0.147 m), so the record's second-order
        // statistics are those of the deterministic amplitudes, whatever the seed.
        // Known biases of the integral scale (deterministic): the variance missing beyond
        // the grid's Nyquist wavenumber and below pi / period is redistributed over the
        // resolved bins by the unit-variance renormalisation, raising Phi(0) by that fraction
        // (von Kármán w: 2.2 % at this dx, 3.5 % at 2x dx); the interpolant loses a little
        // high-wavenumber variance (+0.1..0.8 %); the empty mean bin lowers the integral to
        // 10 L by about 20 L / period (1.7 % for u and v).
        let u = 7.7;
        let dt = 0.05;
        let samples = 200_000;
        let length = u * dt * samples as f64;
        let l = test_scales();
        let dx = length / (1 << 19) as f64;
        for form in FORMS {
            let field = FrozenTurbulence::new(form, l, length, dx, 20_240_611);
            assert_eq!(field.len(), 1 << 19);
            assert!(rel(field.period_m(), length) < 1e-12);
            let mut rec: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(samples)).collect();
            for n in 0..samples {
                let t = n as f64 * dt;
                let (v, _) = field.at(u * t);
                for c in 0..3 {
                    rec[c].push(v[c]);
                }
            }
            for (c, x) in rec.iter().enumerate() {
                let mean = x.iter().sum::<f64>() / samples as f64;
                let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (samples - 1) as f64;
                let std = var.sqrt();
                let r = autocorrelation(x);
                let step = u * dt;
                let theory = integral_scale(c, l[c]);
                // Integral over all lags (to 10 L, where the correlation has died out).
                let full = integrate_autocorrelation(&r, step, 10.0 * l[c], false);
                // Integral to the first zero crossing.
                let to_zero = integrate_autocorrelation(&r, step, 0.5 * length, true);
                println!(
                    "{form:?} c={c}: std {std:.4}, integral scale to 10 L {full:.3} m, \
                     to first zero {to_zero:.3} m, theory {theory:.3} m, resolved {:.4}",
                    field.resolved_variance_fraction()[c]
                );
                assert!((std - 1.0).abs() < 0.05, "{form:?} c={c}: std {std}");
                assert!(
                    rel(full, theory) < 0.05,
                    "{form:?} c={c}: {full} vs {theory}"
                );
                if c == 0 {
                    // Positive correlation all the way: the zero-crossing integral is L too.
                    assert!(
                        rel(to_zero, theory) < 0.05,
                        "{form:?}: {to_zero} vs {theory}"
                    );
                } else if form == SpectrumForm::Dryden {
                    // Dryden transverse correlation (1 - r/2L) e^{-r/L} crosses zero at 2L
                    // and has a negative lobe: its integral to the crossing is
                    // (L/2)(1 + e^-2) = 0.5677 L, not L/2.
                    let lobe = 0.5 * l[c] * (1.0 + (-2.0f64).exp());
                    assert!(rel(to_zero, lobe) < 0.05, "c={c}: {to_zero} vs {lobe}");
                }
            }
        }
    }

    #[test]
    fn turbulence_periodogram_matches_the_target_spectrum() {
        let l = test_scales();
        let dx = 0.25;
        for form in FORMS {
            let field = FrozenTurbulence::new(form, l, 16_384.0, dx, 99);
            let n = field.len();
            assert_eq!(n, 1 << 16);
            let dk = 2.0 * PI / field.period_m();
            let fft = FftPlannerScalar::<f64>::new().plan_fft_forward(n);
            for c in 0..3 {
                let mut buf: Vec<Complex<f64>> = field
                    .grid()
                    .iter()
                    .map(|p| Complex::new(p[c], 0.0))
                    .collect();
                let var_grid = buf.iter().map(|z| z.re * z.re).sum::<f64>() / n as f64;
                assert!((var_grid - 1.0).abs() < 1e-12, "{form:?} c={c}: {var_grid}");
                fft.process(&mut buf);
                // One-sided periodogram: bin j holds variance 2 |X_j|^2 / N^2; per rad/m
                // divide by dk. Compare band sums over log-spaced bands (4 per decade).
                let mut band_start = 1usize;
                let mut bands = 0;
                while band_start < n / 2 {
                    let band_end = ((band_start as f64 * 10f64.powf(0.25)).ceil() as usize)
                        .max(band_start + 1)
                        .min(n / 2);
                    let (mut est, mut target) = (0.0, 0.0);
                    for (j, x) in buf.iter().enumerate().take(band_end).skip(band_start) {
                        est += 2.0 * x.norm_sqr() / (n as f64).powi(2) / dk;
                        target += spectrum(form, c, l[c], j as f64 * dk);
                    }
                    let ratio = est / target;
                    assert!(
                        (ratio - 1.0).abs() < 0.10,
                        "{form:?} c={c} bins {band_start}..{band_end}: ratio {ratio}"
                    );
                    band_start = band_end;
                    bands += 1;
                }
                assert!(bands > 15);
                // Nothing at the mean or the Nyquist bin.
                assert!(buf[0].norm() < 1e-9 && buf[n / 2].norm() < 1e-9);
            }
        }
    }

    #[test]
    fn turbulence_is_deterministic_per_seed() {
        let l = test_scales();
        let a = FrozenTurbulence::new(SpectrumForm::VonKarman, l, 1000.0, 0.1, 42);
        let b = FrozenTurbulence::new(SpectrumForm::VonKarman, l, 1000.0, 0.1, 42);
        let c = FrozenTurbulence::new(SpectrumForm::VonKarman, l, 1000.0, 0.1, 43);
        let mut max_diff: f64 = 0.0;
        for i in 0..10_000 {
            let xi = -3000.0 + 0.617 * i as f64;
            let (va, da) = a.at(xi);
            let (vb, db) = b.at(xi);
            let (vc, _) = c.at(xi);
            for k in 0..3 {
                assert_eq!(va[k].to_bits(), vb[k].to_bits());
                assert_eq!(da[k].to_bits(), db[k].to_bits());
                max_diff = max_diff.max((va[k] - vc[k]).abs());
            }
        }
        assert!(
            max_diff > 1.0,
            "seeds 42 and 43 give near-identical fields: {max_diff}"
        );
    }

    #[test]
    fn turbulence_components_are_uncorrelated() {
        // A long period (2^20 points, 524 km, ~7800 L_u) so that chance correlations between
        // random-phase series are small (std ~ sqrt(L / period) ~ 0.01).
        let l = test_scales();
        for form in FORMS {
            let field = FrozenTurbulence::new(form, l, 524_288.0, 0.5, 7);
            let g = field.grid();
            let n = g.len() as f64;
            for (a, b) in [(0, 1), (0, 2), (1, 2)] {
                let cov = g.iter().map(|p| p[a] * p[b]).sum::<f64>() / n;
                println!("{form:?} corr({a},{b}) = {cov:.4}");
                assert!(cov.abs() < 0.05, "{form:?} corr({a},{b}) = {cov}");
            }
        }
    }

    #[test]
    fn turbulence_derivative_matches_finite_difference() {
        let l = test_scales();
        let field = FrozenTurbulence::new(SpectrumForm::Dryden, l, 500.0, 0.25, 5);
        let dx = field.spacing_m();
        let h = 1e-6;
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut xs: Vec<f64> = (0..2000)
            .map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 4000.0 - 2000.0)
            .collect();
        // Nodes and points near them, negative too.
        xs.extend([-2.0 * dx, -dx, 0.0, dx, 7.0 * dx + 1e-3]);
        for xi in xs {
            let (_, d) = field.at(xi);
            let (vp, _) = field.at(xi + h);
            let (vm, _) = field.at(xi - h);
            for c in 0..3 {
                let fd = (vp[c] - vm[c]) / (2.0 * h);
                assert!(
                    (d[c] - fd).abs() < 1e-5 * (1.0 + d[c].abs()),
                    "xi={xi} c={c}: {} vs {fd}",
                    d[c]
                );
            }
        }
        // C1 at a node; values continuous; periodic (also for negative xi).
        let node = 123.0 * dx;
        let (v_lo, d_lo) = field.at(node - 1e-9);
        let (v_hi, d_hi) = field.at(node + 1e-9);
        let (v_p, d_p) = field.at(node - 17.3 - field.period_m());
        let (v_0, d_0) = field.at(node - 17.3);
        for c in 0..3 {
            assert!((v_lo[c] - v_hi[c]).abs() < 1e-6);
            assert!((d_lo[c] - d_hi[c]).abs() < 1e-5 * (1.0 + d_lo[c].abs()));
            assert!((v_p[c] - v_0[c]).abs() < 1e-9);
            assert!((d_p[c] - d_0[c]).abs() < 1e-7);
            // At a node the interpolant equals the grid value.
            assert_eq!(field.at(5.0 * dx).0[c], field.grid()[5][c]);
        }
        // Huge and non-finite xi do not panic.
        let _ = field.at(1e300);
        let _ = field.at(-1e300);
        assert!(field.at(f64::NAN).0[0].is_nan());
    }

    /// The cost of `at`: `cargo test --release -p samara --lib turbulence -- --ignored
    /// --nocapture`.
    #[test]
    #[ignore]
    fn turbulence_at_cost() {
        use std::time::Instant;
        let l = test_scales();
        for (length, label) in [(154.0, "20 s flight"), (27_720.0, "3600 s flight")] {
            let field = FrozenTurbulence::new(SpectrumForm::VonKarman, l, length, 0.05, 1);
            let t0 = Instant::now();
            let _ = FrozenTurbulence::new(SpectrumForm::VonKarman, l, length, 0.05, 2);
            let gen = t0.elapsed();
            let n = 20_000_000;
            let mut acc = 0.0;
            let t0 = Instant::now();
            for i in 0..n {
                let xi = std::hint::black_box(0.385 * i as f64 - 1000.0);
                let (v, d) = field.at(xi);
                acc += v[0] + v[1] + v[2] + d[2];
            }
            let el = t0.elapsed();
            std::hint::black_box(acc);
            println!(
                "{label}: N = {}, {:.1} MiB, generated in {:.1} ms, {:.2} ns per at()",
                field.len(),
                field.memory_bytes() as f64 / (1 << 20) as f64,
                gen.as_secs_f64() * 1e3,
                el.as_secs_f64() * 1e9 / n as f64
            );
        }
    }
}
