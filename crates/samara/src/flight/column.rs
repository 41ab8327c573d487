//! Typed output columns: every quantity a trajectory can hold, with its name and SI unit.

use std::fmt;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// One output quantity. Names are those of the trajectory files; units are SI and radians.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Column {
    /// Time t (s).
    T,
    /// Inertial X of the tracked point (m).
    X,
    /// Inertial Y of the tracked point (m).
    Y,
    /// Inertial Z (altitude) of the tracked point (m).
    Z,
    /// Inertial velocity along X (m/s).
    Vx,
    /// Inertial velocity along Y (m/s).
    Vy,
    /// Inertial velocity along Z (m/s).
    Vz,
    /// Coning angle theta (rad).
    Theta,
    /// Revolution angle phi (rad, counting revolutions).
    Phi,
    /// Roll angle psi (rad).
    Psi,
    /// theta_dot (rad/s).
    ThetaDot,
    /// phi_dot (rad/s).
    PhiDot,
    /// psi_dot (rad/s).
    PsiDot,
    /// Moving-mass rail position s (m from Q).
    S,
    /// Moving-mass rail velocity s' (m/s).
    SDot,
    /// X of the system centre of mass C (m).
    XC,
    /// Y of the system centre of mass C (m).
    YC,
    /// Z of the system centre of mass C (m).
    ZC,
    /// Air velocity along X at the tracked point (m/s).
    WindX,
    /// Air velocity along Y at the tracked point (m/s).
    WindY,
    /// Air velocity along Z at the tracked point (m/s).
    WindZ,
    /// Speed of the tracked point relative to the air there (m/s).
    Airspeed,
}

impl Column {
    /// Every column, in file order.
    pub const ALL: [Column; 22] = [
        Column::T,
        Column::X,
        Column::Y,
        Column::Z,
        Column::Vx,
        Column::Vy,
        Column::Vz,
        Column::Theta,
        Column::Phi,
        Column::Psi,
        Column::ThetaDot,
        Column::PhiDot,
        Column::PsiDot,
        Column::S,
        Column::SDot,
        Column::XC,
        Column::YC,
        Column::ZC,
        Column::WindX,
        Column::WindY,
        Column::WindZ,
        Column::Airspeed,
    ];

    /// The column's name in trajectory files, e.g. `theta_dot`.
    pub const fn name(self) -> &'static str {
        match self {
            Column::T => "t",
            Column::X => "x",
            Column::Y => "y",
            Column::Z => "z",
            Column::Vx => "vx",
            Column::Vy => "vy",
            Column::Vz => "vz",
            Column::Theta => "theta",
            Column::Phi => "phi",
            Column::Psi => "psi",
            Column::ThetaDot => "theta_dot",
            Column::PhiDot => "phi_dot",
            Column::PsiDot => "psi_dot",
            Column::S => "s",
            Column::SDot => "s_dot",
            Column::XC => "x_c",
            Column::YC => "y_c",
            Column::ZC => "z_c",
            Column::WindX => "wind_x",
            Column::WindY => "wind_y",
            Column::WindZ => "wind_z",
            Column::Airspeed => "airspeed",
        }
    }

    /// The SI unit, e.g. `rad/s`.
    pub const fn unit(self) -> &'static str {
        match self {
            Column::T => "s",
            Column::X
            | Column::Y
            | Column::Z
            | Column::S
            | Column::XC
            | Column::YC
            | Column::ZC => "m",
            Column::Vx
            | Column::Vy
            | Column::Vz
            | Column::SDot
            | Column::WindX
            | Column::WindY
            | Column::WindZ
            | Column::Airspeed => "m/s",
            Column::Theta | Column::Phi | Column::Psi => "rad",
            Column::ThetaDot | Column::PhiDot | Column::PsiDot => "rad/s",
        }
    }

    /// The column called `name`, if any.
    pub fn from_name(name: &str) -> Option<Column> {
        Column::ALL.into_iter().find(|c| c.name() == name)
    }
}

impl fmt::Display for Column {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A trajectory asked for a column it does not hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[error("the trajectory has no column `{0}` (this formulation does not output it)")]
pub struct MissingColumn(pub Column);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_round_trip() {
        for c in Column::ALL {
            assert_eq!(Column::from_name(c.name()), Some(c));
        }
        assert_eq!(Column::from_name("nope"), None);
    }
}
