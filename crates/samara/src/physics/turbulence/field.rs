//! The turbulence field itself ([`TurbulenceField`]): random Fourier modes over the 3-D
//! spectrum, each with its own frequency, their amplitudes tabulated against height, evaluated
//! four modes to an AVX2 register (or the same steps on arrays), and shared between flights.

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::standard::*;

/// Heights of a [`TurbulenceField`]'s amplitude table: uniform in ln h over
/// [[`H_MIN_M`], [`H_MAX_M`]] (ln 100 / 32: one level every 15 % of height); the amplitudes are
/// linear in ln h between them.
pub const LEVELS: usize = 33;
/// Modes evaluated side by side (an AVX2 register of f64, [`crate::trig::sin_cos_short_avx2`];
/// the portable build does the same steps on arrays); the mode counts are rounded up to a
/// multiple of it.
pub const LANES: usize = 4;
/// The default number of Fourier modes per mode set (one set for the horizontal components,
/// one for the vertical).
pub const DEFAULT_MODES: usize = 32;
/// The allowed numbers of modes per set: at most 4096 (a field of about 3.7 MB: 904 bytes a
/// mode, `limits::tests`).
pub const MODES_RANGE: (usize, usize) = (8, 4096);
/// The default smallest eddy (m): the wavelength 2 pi / k_max of the shortest mode.
pub const DEFAULT_SMALLEST_EDDY_M: f64 = 1.0;
/// The allowed smallest eddies (m).
pub const SMALLEST_EDDY_RANGE_M: (f64, f64) = (0.05, 10.0);
/// The longest mode has k_min = this / (largest scale length): the Dryden and von Kármán
/// energy spectra hold about 1e-4 of their energy below it.
pub const K_MIN_TIMES_L: f64 = 0.2;
/// 4 / (3 pi): for isotropic turbulence the longitudinal integral scale L is
/// (3 pi / 4) int E(k)/k dk / int E(k) dk (Pope 2000, eq. 6.213), so the energy-weighted mean
/// of 1/k is this times L, for the Dryden and the von Kármán forms alike.
pub const MEAN_INVERSE_K_PER_L: f64 = 4.0 / (3.0 * PI);
/// Hanna (1982), neutral surface layer: T_L = 0.5 z / sigma_w for each component.
pub const HANNA_T_L_COEFF: f64 = 0.5;

/// What a [`TurbulenceField`] is built from; two equal specifications give the same field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldSpec {
    /// Spectrum form.
    pub form: SpectrumForm,
    /// The wind at 20 ft (m/s), which sets the intensities; it also carries the field
    /// (Taylor's hypothesis for the eddies, with their own evolution on top).
    pub w20_m_s: f64,
    /// Direction the field is carried towards (rad from +x towards +y).
    pub toward_rad: f64,
    /// None: the scale lengths of the height of each sample (MIL-F-8785C low altitude). Some(h):
    /// those of height h everywhere (a homogeneous field but for the intensities).
    pub scale_height_m: Option<f64>,
    /// Fourier modes per set (horizontal, vertical); rounded up to a multiple of [`LANES`].
    pub modes: usize,
    /// Wavelength of the shortest mode (m).
    pub smallest_eddy_m: f64,
    /// Seed of the modes' random wavevectors, directions, phases and frequencies.
    pub seed: u64,
}

impl FieldSpec {
    /// A field of `form` and wind at 20 ft `w20_m_s`, carried towards +x, with height-dependent
    /// scales, [`DEFAULT_MODES`] and [`DEFAULT_SMALLEST_EDDY_M`].
    pub fn new(form: SpectrumForm, w20_m_s: f64, seed: u64) -> Self {
        FieldSpec {
            form,
            w20_m_s,
            toward_rad: 0.0,
            scale_height_m: None,
            modes: DEFAULT_MODES,
            smallest_eddy_m: DEFAULT_SMALLEST_EDDY_M,
            seed,
        }
    }

    /// Checks the values: `w20_m_s` finite and >= 0, `toward_rad` finite, `scale_height_m`
    /// finite and > 0, `modes` in [`MODES_RANGE`], `smallest_eddy_m` in
    /// [`SMALLEST_EDDY_RANGE_M`]. The error names the first bad field.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.w20_m_s.is_finite() && self.w20_m_s >= 0.0) {
            return Err(format!(
                "w20_m_s must be finite and >= 0, got {}",
                self.w20_m_s
            ));
        }
        if !self.toward_rad.is_finite() {
            return Err(format!(
                "toward_rad must be finite, got {}",
                self.toward_rad
            ));
        }
        if let Some(h) = self.scale_height_m {
            if !(h.is_finite() && h > 0.0) {
                return Err(format!("scale_height_m must be finite and > 0, got {h}"));
            }
        }
        if !(MODES_RANGE.0..=MODES_RANGE.1).contains(&self.modes) {
            return Err(format!(
                "modes must be in [{}, {}], got {}",
                MODES_RANGE.0, MODES_RANGE.1, self.modes
            ));
        }
        let (lo, hi) = SMALLEST_EDDY_RANGE_M;
        if !(self.smallest_eddy_m >= lo && self.smallest_eddy_m <= hi) {
            return Err(format!(
                "smallest_eddy_m must be in [{lo}, {hi}] m, got {}",
                self.smallest_eddy_m
            ));
        }
        Ok(())
    }

    fn key(&self) -> [u64; 7] {
        [
            self.form as u64,
            self.w20_m_s.to_bits(),
            self.toward_rad.to_bits(),
            self.scale_height_m.map_or(u64::MAX, f64::to_bits),
            self.modes as u64,
            self.smallest_eddy_m.to_bits(),
            self.seed,
        ]
    }
}

/// Four modes' wavevectors (rad/m), phase rates (rad/s) and phases (rad), side by side.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Chunk {
    kx: [f64; LANES],
    ky: [f64; LANES],
    kz: [f64; LANES],
    /// omega_n - U k_n . e: the mode's own frequency, and its being carried by the mean wind.
    rate: [f64; LANES],
    phase: [f64; LANES],
}

/// A lane-wise step on [`LANES`] modes.
type Lanes = [f64; LANES];
#[inline(always)]
fn splat(x: f64) -> Lanes {
    [x; LANES]
}
#[inline(always)]
fn add(a: Lanes, b: Lanes) -> Lanes {
    std::array::from_fn(|i| a[i] + b[i])
}
#[inline(always)]
fn sub(a: Lanes, b: Lanes) -> Lanes {
    std::array::from_fn(|i| a[i] - b[i])
}
#[inline(always)]
fn mul(a: Lanes, b: Lanes) -> Lanes {
    std::array::from_fn(|i| a[i] * b[i])
}

/// One set of modes and its amplitudes: `C` inertial components per mode.
#[derive(Clone, Debug, PartialEq)]
struct ModeSet<const C: usize> {
    chunks: Vec<Chunk>,
    /// `amp[level * chunks.len() + chunk][c]`: the amplitude (m/s) of component c of the
    /// chunk's modes at table level `level`.
    amp: Vec<[[f64; LANES]; C]>,
    /// Each mode's wavenumber |k| (rad/m), Gaussian frequency std (rad/s) and 1-D time scale
    /// T_n (s), for the record.
    k: Vec<f64>,
    freq_sd: Vec<f64>,
}

/// A three-dimensional, time-evolving turbulence field of MIL-F-8785C's low-altitude model:
/// random Fourier modes (Kraichnan 1970; Smirnov, Shi & Celik 2001; Huang, Li & Wu 2010) with
/// height-dependent amplitudes.
///
/// u(x, t) = sum_n a_n(h) cos(k_n . x + (omega_n - U k_n . e) t + phi_n), in two sets of
/// modes: one for the horizontal components (scale L_u = L_v), one for the vertical (L_w).
/// - wavenumbers |k_n| log-spaced over [[`K_MIN_TIMES_L`] / L_max, 2 pi / smallest eddy], one
///   per shell at a random place in it; directions uniform on the sphere; each mode's velocity
///   direction zeta_n random in the plane normal to k_n (divergence-free per mode);
/// - amplitudes a_n(h) from the isotropic 3-D energy spectrum E(k; L(h)) of the form
///   (Dryden: (Lk)^4 / (1 + (Lk)^2)^3, von Kármán: (aLk)^4 / (1 + (aLk)^2)^(17/6)), times the
///   shell width, then each component renormalised at each table height so that its variance
///   is exactly sigma(h)^2 of [`low_altitude`] (the one-dimensional spectra along any line are
///   then the standard's longitudinal and transverse forms, in expectation);
/// - the field is carried at U = W20 along e (Taylor), and each mode evolves with a random
///   frequency omega_n ~ N(0, s_n^2) (Smirnov et al. 2001), so a probe carried by the mean wind
///   sees mode n decorrelate as exp(-s_n^2 tau^2 / 2), time scale T_n = sqrt(pi/2) / s_n; T_n is
///   set so that the energy-weighted time scale at height h is Hanna's (1982) Lagrangian time
///   scale 0.5 h / sigma_w: T_n = 0.5 h*(k_n) / sigma_w with h* the height whose scale length
///   L satisfies (4 / 3 pi) L k_n = 1 (the energy-weighted mean of 1/k is (4 / 3 pi) L).
///   Exact for w (L_w = h); not for u and v, whose L_u(h) is not proportional to h: their
///   energy-weighted time scale ([`TurbulenceField::time_scales`]) is 1.1-3.2 T_L at 3-100 m
///   (largest at 30-50 m), which one frequency per mode cannot avoid (`docs/model.md`).
///
/// Evaluation is allocation-free and costs O(modes); memory is O(modes x [`LEVELS`]),
/// independent of the flight's length and of the wind speed.
#[derive(Clone, Debug, PartialEq)]
pub struct TurbulenceField {
    spec: FieldSpec,
    horizontal: ModeSet<2>,
    vertical: ModeSet<1>,
    ln_h0: f64,
    inv_dln: f64,
    /// Whether this CPU runs the AVX2 build of the sums (the same operations four at a time,
    /// no fused multiply-add, so the same bits as the portable build).
    avx2: bool,
}

/// The fields [`TurbulenceField::shared`] keeps, newest last.
static SHARED: Mutex<Vec<([u64; 7], Arc<TurbulenceField>)>> = Mutex::new(Vec::new());

/// The most fields [`TurbulenceField::shared`] keeps (each at most about 3.7 MB).
pub const SHARED_FIELDS: usize = 16;

/// Whether the CPU has AVX2 (cached by std).
fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// A uniform [0, 1) number from 53 random bits (explicit, so the mapping is ours to keep).
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The shape of the isotropic 3-D energy spectrum E(k) of scale length `l` (unnormalised).
fn energy_shape(form: SpectrumForm, l: f64, k: f64) -> f64 {
    match form {
        // Dryden: f(r) = exp(-r/L) <=> E ~ (Lk)^4 / (1 + (Lk)^2)^3
        SpectrumForm::Dryden => {
            let x2 = (l * k).powi(2);
            x2 * x2 / (1.0 + x2).powi(3)
        }
        // von Kármán (MIL-HDBK-1797): E ~ (aLk)^4 / (1 + (aLk)^2)^(17/6)
        SpectrumForm::VonKarman => {
            let x2 = (VON_KARMAN_A * l * k).powi(2);
            x2 * x2 / (1.0 + x2).powf(17.0 / 6.0)
        }
    }
}

/// Scale lengths (L_uv, L_w) and intensities (sigma_uv, sigma_w) of `spec` at height `h`
/// (with `wrong`'s height factors; both 1 for every field but the tests' wrong ones).
fn scales_at(spec: &FieldSpec, wrong: &WrongField, h: f64) -> ([f64; 2], [f64; 2]) {
    let (sigma, _) = low_altitude(h * wrong.intensity_height_times, spec.w20_m_s);
    let (_, l) = low_altitude(
        spec.scale_height_m.unwrap_or(h) * wrong.scale_height_times,
        spec.w20_m_s,
    );
    ([l[0], l[2]], [sigma[0], sigma[2]])
}

/// Which way a [`WrongField`]'s waves vary.
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Waves {
    /// In three dimensions, as in every real field.
    ThreeD,
    /// Horizontally only (k_z = 0 in the phases): a falling probe crosses no eddies.
    HeightFree,
    /// Along the wind only (the wavevectors projected on it): the geometry of the old 1-D
    /// field, where vehicles across the wind from each other see the same air.
    AlongWindOnly,
}

/// A deliberately wrong field, for `tests/turbulence.rs` to show that each statistical check
/// fails against the mistake it guards against ([`TurbulenceField::wrong`]). Not for flights:
/// no scenario can name one. [`WrongField::NONE`] builds the right field, bit for bit.
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrongField {
    /// Each mode's own frequency times this (0: frozen in the air and carried by the wind).
    pub frequency_times: f64,
    /// The intensities of this multiple of the sample's height.
    pub intensity_height_times: f64,
    /// The scale lengths (and the time scales built on them) of this multiple of the height.
    pub scale_height_times: f64,
    /// Which way the waves vary.
    pub waves: Waves,
}

impl WrongField {
    /// Nothing wrong: the field of [`TurbulenceField::new`].
    pub const NONE: WrongField = WrongField {
        frequency_times: 1.0,
        intensity_height_times: 1.0,
        scale_height_times: 1.0,
        waves: Waves::ThreeD,
    };
}

impl TurbulenceField {
    /// [`TurbulenceField::new`], shared: the field of the same specification (bit for bit)
    /// built earlier in this process if it is among the last [`SHARED_FIELDS`] asked for, else
    /// a new one. A field is a pure function of its specification, so sharing changes no value;
    /// every flight naming the same field and seed flies in the same air.
    pub fn shared(spec: FieldSpec) -> Arc<Self> {
        let key = spec.key();
        let lock = || {
            SHARED
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner())
        };
        if let Some((_, f)) = lock().iter().find(|(k, _)| *k == key) {
            return Arc::clone(f);
        }
        // built outside the lock: two threads may build the same field once each
        let field = Arc::new(Self::new(spec));
        let mut kept = lock();
        if !kept.iter().any(|(k, _)| *k == key) {
            if kept.len() >= SHARED_FIELDS {
                kept.remove(0);
            }
            kept.push((key, Arc::clone(&field)));
        }
        field
    }

    /// The field of `spec` (see the type's notes). Valid input: see [`FieldSpec::validate`];
    /// debug builds assert it, release builds return a field whose values are all NaN.
    ///
    /// Deterministic: the horizontal set draws from `ChaCha8Rng::seed_from_u64(seed)` stream 0,
    /// the vertical set from stream 1, so the same specification gives the same bits.
    pub fn new(spec: FieldSpec) -> Self {
        Self::wrong(spec, WrongField::NONE)
    }

    /// The field of `spec` made wrong in the ways `wrong` says, for the tests (see
    /// [`WrongField`]); `WrongField::NONE` gives [`TurbulenceField::new`]'s field.
    #[doc(hidden)]
    pub fn wrong(spec: FieldSpec, wrong: WrongField) -> Self {
        let valid = spec.validate();
        debug_assert!(
            valid.is_ok(),
            "TurbulenceField::new: {}",
            valid.unwrap_err()
        );
        let modes = if valid.is_ok() { spec.modes } else { LANES };
        let ln_h0 = H_MIN_M.ln();
        let inv_dln = (LEVELS - 1) as f64 / (H_MAX_M / H_MIN_M).ln();
        let mut field = TurbulenceField {
            spec,
            horizontal: Self::mode_set::<2>(&spec, &wrong, modes, 0),
            vertical: Self::mode_set::<1>(&spec, &wrong, modes, 1),
            ln_h0,
            inv_dln,
            avx2: avx2_available(),
        };
        if valid.is_err() {
            for a in field.horizontal.amp.iter_mut() {
                *a = [[f64::NAN; LANES]; 2];
            }
            for a in field.vertical.amp.iter_mut() {
                *a = [[f64::NAN; LANES]; 1];
            }
        }
        field
    }

    /// The table height of level `j` (m).
    fn level_height(j: usize) -> f64 {
        H_MIN_M * (H_MAX_M / H_MIN_M).powf(j as f64 / (LEVELS - 1) as f64)
    }

    /// One mode set: `C` = 2 for the horizontal components (scale L_u = L_v, components along
    /// and across the wind), 1 for the vertical (scale L_w).
    fn mode_set<const C: usize>(
        spec: &FieldSpec,
        wrong: &WrongField,
        modes: usize,
        stream: u64,
    ) -> ModeSet<C> {
        let which = if C == 2 { 0 } else { 1 };
        let n = modes.div_ceil(LANES) * LANES;
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        rng.set_stream(stream);
        let w20 = if spec.w20_m_s.is_finite() {
            spec.w20_m_s
        } else {
            0.0
        };
        let l_of = |h: f64| scales_at(spec, wrong, h).0[which];
        let l_max = (0..LEVELS)
            .map(|j| l_of(Self::level_height(j)))
            .fold(0.0, f64::max)
            .max(1e-3);
        let eddy = spec
            .smallest_eddy_m
            .clamp(SMALLEST_EDDY_RANGE_M.0, SMALLEST_EDDY_RANGE_M.1);
        let k_max = 2.0 * PI / eddy;
        let k_min = (K_MIN_TIMES_L / l_max).min(0.01 * k_max);
        let ratio = (k_max / k_min).powf(1.0 / n as f64);
        let sigma_w = 0.1 * w20;
        let (e_x, e_y) = (spec.toward_rad.cos(), spec.toward_rad.sin());
        let (mut k, mut width, mut freq_sd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut zeta = vec![[0.0; 3]; n];
        let mut chunks = vec![
            Chunk {
                kx: [0.0; LANES],
                ky: [0.0; LANES],
                kz: [0.0; LANES],
                rate: [0.0; LANES],
                phase: [0.0; LANES],
            };
            n / LANES
        ];
        for m in 0..n {
            // shell m: [k_min r^m, k_min r^(m+1)], the mode at a random place in it (log-uniform)
            let lo = k_min * ratio.powi(m as i32);
            let km = lo * ratio.powf(uniform(&mut rng));
            k[m] = km;
            width[m] = lo * (ratio - 1.0);
            // direction uniform on the sphere
            let mu = 2.0 * uniform(&mut rng) - 1.0;
            let az = 2.0 * PI * uniform(&mut rng);
            let st = (1.0 - mu * mu).max(0.0).sqrt();
            let d = [st * az.cos(), st * az.sin(), mu];
            // an orthonormal pair normal to d, and zeta at a random angle between them
            let p = if d[2].abs() < 0.9 {
                let n = (d[0] * d[0] + d[1] * d[1]).sqrt();
                [-d[1] / n, d[0] / n, 0.0]
            } else {
                let n = (d[1] * d[1] + d[2] * d[2]).sqrt();
                [0.0, -d[2] / n, d[1] / n]
            };
            let q = [
                d[1] * p[2] - d[2] * p[1],
                d[2] * p[0] - d[0] * p[2],
                d[0] * p[1] - d[1] * p[0],
            ];
            let psi = 2.0 * PI * uniform(&mut rng);
            let (sp, cp) = psi.sin_cos();
            zeta[m] = std::array::from_fn(|i| cp * p[i] + sp * q[i]);
            let phase = 2.0 * PI * uniform(&mut rng);
            // Box-Muller: a standard normal for the frequency
            let (u1, u2) = (uniform(&mut rng), uniform(&mut rng));
            let gauss = (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * PI * u2).cos();
            // T_n = 0.5 h* / sigma_w (Hanna 1982) with (4 / 3 pi) L(h*) k = 1; the decorrelation
            // exp(-s^2 tau^2 / 2) of a N(0, s^2) frequency integrates to sqrt(pi/2) / s
            let t_n = HANNA_T_L_COEFF * Self::eddy_height(spec, wrong, which, km) / sigma_w;
            let s = (PI / 2.0).sqrt() / t_n;
            freq_sd[m] = s * wrong.frequency_times;
            let mut kv = [km * d[0], km * d[1], km * d[2]];
            match wrong.waves {
                Waves::ThreeD => {}
                Waves::HeightFree => kv[2] = 0.0,
                Waves::AlongWindOnly => {
                    let along = kv[0] * e_x + kv[1] * e_y;
                    kv = [along * e_x, along * e_y, 0.0];
                }
            }
            let c = &mut chunks[m / LANES];
            let i = m % LANES;
            c.kx[i] = kv[0];
            c.ky[i] = kv[1];
            c.kz[i] = kv[2];
            c.rate[i] = s * gauss * wrong.frequency_times - w20 * (kv[0] * e_x + kv[1] * e_y);
            c.phase[i] = phase;
        }
        // the components' directions in the inertial frame: along and across the wind for the
        // horizontal set, up for the vertical
        let along = [e_x, e_y, 0.0];
        let across = [-e_y, e_x, 0.0];
        let proj = |z: &[f64; 3], a: &[f64; 3]| z[0] * a[0] + z[1] * a[1] + z[2] * a[2];
        let mut amp = vec![[[0.0; LANES]; C]; LEVELS * (n / LANES)];
        for j in 0..LEVELS {
            let h = Self::level_height(j);
            let (l, sigma) = scales_at(spec, wrong, h);
            let (l, sigma) = (l[which], sigma[which]);
            let energy: Vec<f64> = (0..n)
                .map(|m| energy_shape(spec.form, l, k[m]) * width[m])
                .collect();
            // per component: raw amplitude sqrt(2 E dk) zeta . axis, renormalised to sigma^2
            let axes: Vec<[f64; 3]> = if C == 2 {
                vec![along, across]
            } else {
                vec![[0.0, 0.0, 1.0]]
            };
            let mut raw = vec![[0.0; 3]; n];
            for (a, axis) in axes.iter().enumerate() {
                let mut var = 0.0;
                for m in 0..n {
                    raw[m][a] = (2.0 * energy[m]).sqrt() * proj(&zeta[m], axis);
                    var += 0.5 * raw[m][a] * raw[m][a];
                }
                let scale = if var > 0.0 { sigma / var.sqrt() } else { 0.0 };
                for r in raw.iter_mut() {
                    r[a] *= scale;
                }
            }
            for m in 0..n {
                let cell = &mut amp[j * (n / LANES) + m / LANES];
                for (c, comp) in cell.iter_mut().enumerate() {
                    // inertial component c: x, y from the along/across amplitudes; z
                    comp[m % LANES] = if C == 2 {
                        raw[m][0] * along[c] + raw[m][1] * across[c]
                    } else {
                        raw[m][0]
                    };
                }
            }
        }
        ModeSet {
            chunks,
            amp,
            k,
            freq_sd,
        }
    }

    /// The height h* (m) whose scale length L of set `which` (0 horizontal, 1 vertical)
    /// satisfies (4 / 3 pi) L k = 1, within [[`H_MIN_M`], [`H_MAX_M`]]; with a fixed scale
    /// height h_s, h_s / ((4 / 3 pi) L(h_s) k) (the same ratio of height to scale).
    fn eddy_height(spec: &FieldSpec, wrong: &WrongField, which: usize, k: f64) -> f64 {
        let target = 1.0 / (MEAN_INVERSE_K_PER_L * k);
        let l_of = |h: f64| scales_at(spec, wrong, h).0[which];
        if let Some(h_s) = spec.scale_height_m {
            return h_s * target / l_of(h_s);
        }
        // L grows with h in the low-altitude model: bisect in ln h
        let (mut lo, mut hi) = (H_MIN_M.ln(), H_MAX_M.ln());
        if l_of(H_MIN_M) >= target {
            return H_MIN_M * target / l_of(H_MIN_M);
        }
        if l_of(H_MAX_M) <= target {
            return H_MAX_M * target / l_of(H_MAX_M);
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if l_of(mid.exp()) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (0.5 * (lo + hi)).exp()
    }

    /// The air velocity of the turbulence (m/s, inertial x, y, z) at time `t` (s), horizontal
    /// position (`x`, `y`) (m) and height `h` above ground (m), and its derivative along the
    /// unit vector `dir` (1/s). No allocation; O(modes). Heights outside
    /// [[`H_MIN_M`], [`H_MAX_M`]] take the amplitudes of the nearest end (the wave phases use
    /// the true height). NaN input gives NaN.
    #[inline]
    pub fn at(&self, t: f64, x: f64, y: f64, h: f64, dir: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is true only if the CPU has AVX2 (`avx2_available`).
            return unsafe { self.at_avx2(t, x, y, h, dir) };
        }
        self.at_any(t, x, y, h, dir)
    }

    /// [`TurbulenceField::at`] with the sums in AVX2 registers ([`TurbulenceField::sum_avx2`]:
    /// the portable sums' operations in the same order, no FMA, so the same bits).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn at_avx2(&self, t: f64, x: f64, y: f64, h: f64, dir: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
        let (j, f, dlevel_ds) = self.level(h, dir);
        let pos = [x, y, h];
        let (wh, dh) = Self::sum_avx2(&self.horizontal, j, f, dlevel_ds, t, &pos, dir);
        let (wv, dv) = Self::sum_avx2(&self.vertical, j, f, dlevel_ds, t, &pos, dir);
        ([wh[0], wh[1], wv[0]], [dh[0], dh[1], dv[0]])
    }

    /// The table level below `h`, the fraction of the way to the next, and the rate of change
    /// of that position along `dir` (zero where the height is clamped).
    #[inline(always)]
    fn level(&self, h: f64, dir: &[f64; 3]) -> (usize, f64, f64) {
        // level position, uniform in ln h; the amplitude slope d/ds is zero where clamped
        let hc = h.clamp(H_MIN_M, H_MAX_M);
        let inside = (h > H_MIN_M && h < H_MAX_M) as u8 as f64;
        let s = (hc.ln() - self.ln_h0) * self.inv_dln;
        let j = (s.floor().max(0.0) as usize).min(LEVELS - 2);
        let f = s - j as f64;
        (j, f, inside * dir[2] * self.inv_dln / hc)
    }

    /// The portable sums, which [`TurbulenceField::at`] runs on CPUs without AVX2 (the same
    /// bits as the AVX2 build; the unit tests compare them).
    #[inline(always)]
    pub fn at_any(&self, t: f64, x: f64, y: f64, h: f64, dir: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
        let (j, f, dlevel_ds) = self.level(h, dir);
        let pos = [x, y, h];
        let (wh, dh) = Self::sum(&self.horizontal, j, f, dlevel_ds, t, &pos, dir);
        let (wv, dv) = Self::sum(&self.vertical, j, f, dlevel_ds, t, &pos, dir);
        ([wh[0], wh[1], wv[0]], [dh[0], dh[1], dv[0]])
    }

    /// [`TurbulenceField::sum`] in AVX2 registers, four modes to a register: each step is the
    /// portable step's operation on the same operands, in the same order.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn sum_avx2<const C: usize>(
        set: &ModeSet<C>,
        j: usize,
        f: f64,
        dlevel_ds: f64,
        t: f64,
        pos: &[f64; 3],
        dir: &[f64; 3],
    ) -> ([f64; C], [f64; C]) {
        use std::arch::x86_64::*;
        const { assert!(LANES == 4) };
        // SAFETY (every load and store below): each is of a [f64; 4], the register's width.
        let ld = |a: &[f64; LANES]| unsafe { _mm256_loadu_pd(a.as_ptr()) };
        let (add, sub, mul, sp) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_set1_pd);
        let nc = set.chunks.len();
        let lo = &set.amp[j * nc..(j + 1) * nc];
        let hi = &set.amp[(j + 1) * nc..(j + 2) * nc];
        let (p0, p1, p2, tt) = (sp(pos[0]), sp(pos[1]), sp(pos[2]), sp(t));
        let (d0, d1, d2) = (sp(dir[0]), sp(dir[1]), sp(dir[2]));
        let (ff, dl) = (sp(f), sp(dlevel_ds));
        let mut w = [_mm256_setzero_pd(); C];
        let mut d = [_mm256_setzero_pd(); C];
        for ((ch, a0), a1) in set.chunks.iter().zip(lo).zip(hi) {
            let (kx, ky, kz) = (ld(&ch.kx), ld(&ch.ky), ld(&ch.kz));
            let theta = add(
                add(
                    add(add(mul(kx, p0), mul(ky, p1)), mul(kz, p2)),
                    mul(ld(&ch.rate), tt),
                ),
                ld(&ch.phase),
            );
            let kd = add(add(mul(kx, d0), mul(ky, d1)), mul(kz, d2));
            let (sn, cs) = crate::trig::sin_cos_short_avx2(theta);
            let (ksn, lcs) = (mul(kd, sn), mul(dl, cs));
            for c in 0..C {
                let (b0, b1) = (ld(&a0[c]), ld(&a1[c]));
                let slope = sub(b1, b0);
                let a = add(b0, mul(ff, slope));
                w[c] = add(w[c], mul(a, cs));
                d[c] = add(d[c], sub(mul(slope, lcs), mul(a, ksn)));
            }
        }
        // the portable sum's fixed pairwise order over the lanes: (m0 + m2) + (m1 + m3)
        let reduce = |v: __m256d| {
            let mut m = [0.0; LANES];
            // SAFETY: as above.
            unsafe { _mm256_storeu_pd(m.as_mut_ptr(), v) };
            (m[0] + m[2]) + (m[1] + m[3])
        };
        (
            std::array::from_fn(|c| reduce(w[c])),
            std::array::from_fn(|c| reduce(d[c])),
        )
    }

    /// The sum over one mode set, four modes side by side, each lane's partial sums added in
    /// a fixed order (the same bits with or without wider vector units).
    #[inline(always)]
    fn sum<const C: usize>(
        set: &ModeSet<C>,
        j: usize,
        f: f64,
        dlevel_ds: f64,
        t: f64,
        pos: &[f64; 3],
        dir: &[f64; 3],
    ) -> ([f64; C], [f64; C]) {
        let nc = set.chunks.len();
        let lo = &set.amp[j * nc..(j + 1) * nc];
        let hi = &set.amp[(j + 1) * nc..(j + 2) * nc];
        // whole-lane steps (one simple loop each, which the compiler keeps in vector registers)
        let (p0, p1, p2, tt) = (splat(pos[0]), splat(pos[1]), splat(pos[2]), splat(t));
        let (d0, d1, d2) = (splat(dir[0]), splat(dir[1]), splat(dir[2]));
        let (ff, dl) = (splat(f), splat(dlevel_ds));
        let mut w = [[0.0; LANES]; C];
        let mut d = [[0.0; LANES]; C];
        for ((ch, a0), a1) in set.chunks.iter().zip(lo).zip(hi) {
            let theta = add(
                add(
                    add(add(mul(ch.kx, p0), mul(ch.ky, p1)), mul(ch.kz, p2)),
                    mul(ch.rate, tt),
                ),
                ch.phase,
            );
            let kd = add(add(mul(ch.kx, d0), mul(ch.ky, d1)), mul(ch.kz, d2));
            let (sn, cs) = crate::trig::sin_cos_short_lanes(theta);
            // shared by the components: the waves' and the amplitudes' parts of d/ds
            let (ksn, lcs) = (mul(kd, sn), mul(dl, cs));
            for c in 0..C {
                let slope = sub(a1[c], a0[c]);
                let a = add(a0[c], mul(ff, slope));
                w[c] = add(w[c], mul(a, cs));
                d[c] = add(d[c], sub(mul(slope, lcs), mul(a, ksn)));
            }
        }
        // a fixed pairwise order over the lanes
        let reduce = |v: &[f64; LANES]| {
            let mut m = *v;
            let mut width = LANES;
            while width > 1 {
                width /= 2;
                for i in 0..width {
                    m[i] += m[i + width];
                }
            }
            m[0]
        };
        (
            std::array::from_fn(|c| reduce(&w[c])),
            std::array::from_fn(|c| reduce(&d[c])),
        )
    }

    /// The specification the field was built from.
    pub fn spec(&self) -> &FieldSpec {
        &self.spec
    }

    /// Modes per set (horizontal, vertical), after rounding up to a multiple of [`LANES`].
    pub fn modes(&self) -> usize {
        self.horizontal.k.len()
    }

    /// The wavenumbers |k_n| (rad/m) of the horizontal (`vertical` false) or vertical set.
    pub fn wavenumbers(&self, vertical: bool) -> &[f64] {
        if vertical {
            &self.vertical.k
        } else {
            &self.horizontal.k
        }
    }

    /// Each mode's frequency standard deviation s_n (rad/s): a probe carried by the mean wind
    /// sees mode n decorrelate as exp(-s_n^2 tau^2 / 2).
    pub fn frequency_sd(&self, vertical: bool) -> &[f64] {
        if vertical {
            &self.vertical.freq_sd
        } else {
            &self.horizontal.freq_sd
        }
    }

    /// The integral time scale (s) of each inertial component (x, y, z) of the velocity a
    /// probe carried by the mean wind at height `h` sees, in expectation over the modes' random
    /// frequencies: sum_n a_n(h)^2 T_n / sum_n a_n(h)^2 with T_n = sqrt(pi/2) / s_n, from this
    /// field's own amplitudes at h. The frequencies are set so that it is Hanna's
    /// 0.5 h / sigma_w where one time scale per mode can give it (see `docs/model.md`).
    pub fn time_scales(&self, h: f64) -> [f64; 3] {
        let hc = h.clamp(H_MIN_M, H_MAX_M);
        let s = (hc.ln() - self.ln_h0) * self.inv_dln;
        let j = (s.floor().max(0.0) as usize).min(LEVELS - 2);
        let f = s - j as f64;
        fn weighted<const C: usize>(set: &ModeSet<C>, j: usize, f: f64, c: usize) -> f64 {
            let nc = set.chunks.len();
            let (mut num, mut den) = (0.0, 0.0);
            for m in 0..set.k.len() {
                let (a0, a1) = (
                    set.amp[j * nc + m / LANES][c][m % LANES],
                    set.amp[(j + 1) * nc + m / LANES][c][m % LANES],
                );
                let a = a0 + f * (a1 - a0);
                num += a * a * (PI / 2.0).sqrt() / set.freq_sd[m];
                den += a * a;
            }
            num / den
        }
        [
            weighted(&self.horizontal, j, f, 0),
            weighted(&self.horizontal, j, f, 1),
            weighted(&self.vertical, j, f, 0),
        ]
    }

    /// The memory the field holds (bytes), without the struct itself.
    pub fn memory_bytes(&self) -> usize {
        let set = |chunks: &[Chunk], amp: usize, k: &[f64]| {
            std::mem::size_of_val(chunks) + amp + 2 * std::mem::size_of_val(k)
        };
        set(
            &self.horizontal.chunks,
            std::mem::size_of_val(self.horizontal.amp.as_slice()),
            &self.horizontal.k,
        ) + set(
            &self.vertical.chunks,
            std::mem::size_of_val(self.vertical.amp.as_slice()),
            &self.vertical.k,
        )
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
