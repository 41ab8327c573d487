//! MIL-F-8785C's low-altitude turbulence model (h < 1000 ft) and MIL-HDBK-1797's von Kármán
//! constant: the intensities and scale lengths against height, the Dryden and von Kármán
//! spectra and their integral scales, in SI (the standards' feet and knots converted at the
//! edges with [`FT_TO_M`] and [`KT_TO_M_S`]).

use std::f64::consts::PI;

/// One international foot in metres (exact).
pub const FT_TO_M: f64 = 0.3048;
/// One knot in m/s (1852 m per hour, exact).
pub const KT_TO_M_S: f64 = 1852.0 / 3600.0;
/// The von Kármán constant `a` in `(1 + (a L k)^2)` (MIL-HDBK-1797): the rounding of
/// Γ(1/3) / (√π Γ(5/6)) = 1.33898..., so the von Kármán spectra integrate to 1 within 1e-5.
pub const VON_KARMAN_A: f64 = 1.339;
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

/// The lowest height of the low-altitude model (m): 10 ft. Below it [`low_altitude`] holds its
/// values, and so does a [`super::TurbulenceField`]'s amplitude table.
pub const H_MIN_M: f64 = 10.0 * FT_TO_M;
/// The highest height of the low-altitude model (m): 1000 ft, where it meets the isotropic
/// medium-altitude values. Above it the values are held.
pub const H_MAX_M: f64 = 1000.0 * FT_TO_M;
