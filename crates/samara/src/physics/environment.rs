//! The air and gravity the vehicle flies in (Table 4-2): the environment seam.
//!
//! [`Environment`] is the scenario's description; [`Air`] is what the formulations consult on
//! every right-hand-side evaluation: gravity and air density at the vehicle's position and the
//! wind ([`crate::wind`]) at its time and position. The blade elements take the density as an
//! argument and work on the air-relative velocity. By default the air is still, of constant
//! density, and gravity is constant, as in the thesis.

use serde::{Deserialize, Serialize};

use crate::kinematics::Vec3;
use crate::validate::{finite, finite_at_least, InvalidValue};
use crate::wind::{FlightSpan, WindField, WindSpec};

/// How air density varies with altitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AtmosphereModel {
    /// `air_density_kg_m3` everywhere (the thesis).
    #[default]
    Constant,
    /// The ISA troposphere (ICAO standard atmosphere, valid to 11 km): density
    /// `air_density_kg_m3` x (T / T0)^(g0 / (R L) - 1) with T = T0 - L H, T0 = 288.15 K,
    /// L = 0.0065 K/m, g0 / (R L) = 5.25588, at the geopotential altitude H of the geometric
    /// h = `origin_altitude_m` + z above mean sea level.
    Isa,
}

/// How gravity varies with altitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GravityModel {
    /// `gravity_m_s2` everywhere (the thesis).
    #[default]
    Constant,
    /// `gravity_m_s2` x (R_E / (R_E + h))^2 with R_E = 6,356,766 m, h as for the atmosphere.
    InverseSquare,
}

/// Gravity and air, as a scenario gives them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Gravitational acceleration g (m/s^2), acting along -Z (at mean sea level for the
    /// inverse-square model). Table 4-2: 9.81.
    pub gravity_m_s2: f64,
    /// Air density rho_air (kg/m^3) (at mean sea level for the ISA model). Table 4-2: 1.225.
    pub air_density_kg_m3: f64,
    /// Density with altitude: `constant` (default) or `isa`.
    #[serde(default)]
    pub atmosphere: AtmosphereModel,
    /// Gravity with altitude: `constant` (default) or `inverse-square`.
    #[serde(default)]
    pub gravity_model: GravityModel,
    /// Altitude of z = 0 above mean sea level (m), for the ISA and inverse-square models.
    #[serde(default)]
    pub origin_altitude_m: f64,
    /// Wind components that add up (`[[environment.wind]]`); none is still air.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wind: Vec<WindSpec>,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            gravity_m_s2: 9.81,
            air_density_kg_m3: 1.225,
            atmosphere: AtmosphereModel::Constant,
            gravity_model: GravityModel::Constant,
            origin_altitude_m: 0.0,
            wind: Vec::new(),
        }
    }
}

/// ISA sea-level temperature T0 (K).
pub const ISA_T0_K: f64 = 288.15;
/// ISA troposphere lapse rate L (K/m).
pub const ISA_LAPSE_K_M: f64 = 0.0065;
/// ISA exponent g0 / (R L) of the pressure law (R = 287.05287 J/(kg K), g0 = 9.80665 m/s^2).
pub const ISA_EXPONENT: f64 = 5.255_88;
/// Earth radius for the inverse-square gravity model (m).
pub const EARTH_RADIUS_M: f64 = 6_356_766.0;

impl Environment {
    /// Checks the values, naming the key.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        finite_at_least("environment.gravity_m_s2", self.gravity_m_s2, 0.0)?;
        finite_at_least("environment.air_density_kg_m3", self.air_density_kg_m3, 0.0)?;
        finite("environment.origin_altitude_m", self.origin_altitude_m)?;
        let mut modes = 0usize;
        for (i, w) in self.wind.iter().enumerate() {
            w.validate(i)?;
            if let crate::wind::WindSpec::Turbulence { modes: m, .. } = w {
                modes = modes.saturating_add(m.unwrap_or(crate::turbulence::DEFAULT_MODES));
            }
        }
        // the fields' memory, bounded before any is built
        crate::limits::TURBULENCE_MODES.check("environment.wind (turbulence modes in all)", modes)
    }
}

/// The air of a run, built from an [`Environment`]: what the right-hand sides consult.
#[derive(Debug, Clone, PartialEq)]
pub struct Air {
    gravity: f64,
    density: f64,
    atmosphere: AtmosphereModel,
    gravity_model: GravityModel,
    origin: f64,
    /// The wind field.
    pub wind: WindField,
}

impl Air {
    /// The air an environment describes (validated by the caller).
    ///
    /// # Errors
    /// A wind table whose file was not read (this library does no I/O).
    pub fn try_new(env: &Environment, span: FlightSpan) -> Result<Self, InvalidValue> {
        for (i, w) in env.wind.iter().enumerate() {
            w.unresolved_file(i)?;
        }
        Ok(Self::new(env, span))
    }

    /// The air an environment describes (validated, with every wind table read) for a flight
    /// of `span`.
    pub fn new(env: &Environment, span: FlightSpan) -> Self {
        Self {
            gravity: env.gravity_m_s2,
            density: env.air_density_kg_m3,
            atmosphere: env.atmosphere,
            gravity_model: env.gravity_model,
            origin: env.origin_altitude_m,
            wind: WindField::new(&env.wind, span),
        }
    }

    /// Gravitational acceleration (m/s^2) at position `pos`.
    #[inline(always)]
    pub fn gravity(&self, pos: &Vec3) -> f64 {
        match self.gravity_model {
            GravityModel::Constant => self.gravity,
            GravityModel::InverseSquare => {
                let r = EARTH_RADIUS_M / (EARTH_RADIUS_M + self.origin + pos[2]);
                self.gravity * r * r
            }
        }
    }

    /// Air density (kg/m^3) at position `pos`.
    #[inline(always)]
    pub fn density(&self, pos: &Vec3) -> f64 {
        match self.atmosphere {
            AtmosphereModel::Constant => self.density,
            AtmosphereModel::Isa => {
                // geopotential altitude H = R_E h / (R_E + h) of the geometric h
                let h = self.origin + pos[2];
                let geopotential = EARTH_RADIUS_M * h / (EARTH_RADIUS_M + h);
                let theta = 1.0 - ISA_LAPSE_K_M * geopotential / ISA_T0_K;
                self.density * theta.max(0.0).powf(ISA_EXPONENT - 1.0)
            }
        }
    }

    /// True for still air.
    #[inline(always)]
    pub fn still(&self) -> bool {
        self.wind.is_still()
    }

    /// Air velocity (m/s) at time `t` and position `pos` and its derivative along the unit
    /// vector `dir` (1/s).
    #[inline(always)]
    pub fn wind_at(&self, t: f64, pos: &Vec3, dir: &Vec3) -> (Vec3, Vec3) {
        self.wind.at(t, pos, dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isa_density_and_inverse_square_gravity_match_the_standard_tables() {
        let env = Environment {
            atmosphere: AtmosphereModel::Isa,
            gravity_model: GravityModel::InverseSquare,
            origin_altitude_m: 1000.0,
            gravity_m_s2: 9.80665,
            ..Environment::default()
        };
        let span = FlightSpan {
            duration_s: 1.0,
            release: [0.0; 3],
        };
        let air = Air::new(&env, span);
        // ICAO standard atmosphere by geometric altitude: 1.2250 (0 m), 1.1117 (1000 m),
        // 0.7364 (5000 m), 0.4135 (10000 m) kg/m^3
        for (h, rho) in [
            (0.0, 1.2250),
            (1000.0, 1.1117),
            (5000.0, 0.7364),
            (10000.0, 0.4135),
        ] {
            let got = air.density(&[0.0, 0.0, h - 1000.0]);
            assert!((got - rho).abs() < 1e-4, "{h} m: {got}");
        }
        let g = air.gravity(&[0.0, 0.0, 9000.0]);
        assert!((g - 9.80665 * (6_356_766.0f64 / 6_366_766.0).powi(2)).abs() < 1e-12);
        let still = Air::new(&Environment::default(), span);
        assert_eq!(still.density(&[0.0, 0.0, 5000.0]), 1.225);
        assert_eq!(still.gravity(&[0.0, 0.0, 5000.0]), 9.81);
        assert!(still.still());
    }
}
