//! The laws' phase offsets against the moving-mass fraction, as calibrated by
//! `examples/guidance_calibration.rs` (far targets at 8 bearings, 30-m drop, still air,
//! perfect sensing, default rail limits; `docs/guidance.md`). Between the tabulated fractions
//! the offset is interpolated along the shorter arc; outside them it is the nearest end's.
//! Rows whose directions scattered by more than 45 deg between bearings (the law found no
//! consistent direction there) are kept as measured and flagged in the documentation.

use super::ControllerKind;
use crate::scenario::FormulationKind;

/// The tabulated moving-mass fractions.
pub const FRACTIONS: [f64; 8] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];

/// `thesis`, phase-pulse: offset (deg) at [`FRACTIONS`].
pub const THESIS_PHASE_PULSE_DEG: [f64; 8] =
    [-172.0, 169.0, 139.0, 150.0, 165.0, 165.0, 142.0, 116.0];
/// `thesis`, predictive.
pub const THESIS_PREDICTIVE_DEG: [f64; 8] = [79.0, 79.0, 75.0, 71.0, 82.0, 75.0, 98.0, 86.0];
/// `rigid-body`, phase-pulse (consistent at 0.1-0.3 only).
pub const RIGID_BODY_PHASE_PULSE_DEG: [f64; 8] =
    [128.0, 112.0, 105.0, 142.0, -60.0, 0.0, 30.0, -90.0];
/// `rigid-body`, predictive (consistent at 0.1-0.2 only).
pub const RIGID_BODY_PREDICTIVE_DEG: [f64; 8] =
    [75.0, 105.0, 82.0, 15.0, -120.0, -94.0, -180.0, -172.0];

fn wrap_deg(a: f64) -> f64 {
    let r = a.to_radians();
    r.sin().atan2(r.cos()).to_degrees()
}

/// The calibrated offset (deg, in (-180, 180]) of law `kind` flown with `formulation` at
/// moving-mass fraction `fraction`; 0 for the passive law, which fires nothing.
pub fn calibrated_offset_deg(
    kind: ControllerKind,
    formulation: FormulationKind,
    fraction: f64,
) -> f64 {
    let table = match (kind, formulation) {
        (ControllerKind::Passive, _) => return 0.0,
        (ControllerKind::PhasePulse, FormulationKind::RigidBody) => &RIGID_BODY_PHASE_PULSE_DEG,
        (ControllerKind::Predictive, FormulationKind::RigidBody) => &RIGID_BODY_PREDICTIVE_DEG,
        (ControllerKind::PhasePulse, _) => &THESIS_PHASE_PULSE_DEG,
        (ControllerKind::Predictive, _) => &THESIS_PREDICTIVE_DEG,
    };
    let f = fraction.clamp(FRACTIONS[0], FRACTIONS[FRACTIONS.len() - 1]);
    let i = FRACTIONS
        .windows(2)
        .position(|w| f <= w[1])
        .unwrap_or(FRACTIONS.len() - 2);
    let u = (f - FRACTIONS[i]) / (FRACTIONS[i + 1] - FRACTIONS[i]);
    wrap_deg(table[i] + u * wrap_deg(table[i + 1] - table[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabulated_values_are_returned_and_interpolated_along_the_short_arc() {
        let k = ControllerKind::PhasePulse;
        let t = FormulationKind::Thesis;
        assert!((calibrated_offset_deg(k, t, 0.6) - 165.0).abs() < 1e-9);
        // 0.1 -> 0.2 crosses +-180: the short arc from -172 (= 188) to 169 passes 178.5
        assert!((calibrated_offset_deg(k, t, 0.15) - 178.5).abs() < 1e-9);
        // clamped outside the table
        assert!((calibrated_offset_deg(k, t, 0.95) - 116.0).abs() < 1e-9);
        assert!((calibrated_offset_deg(k, t, 0.01) + 172.0).abs() < 1e-9);
        assert_eq!(calibrated_offset_deg(ControllerKind::Passive, t, 0.4), 0.0);
    }
}
