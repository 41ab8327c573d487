//! The laws' phase offsets against the moving-mass fraction, as calibrated by
//! `examples/guidance_calibration.rs` (far targets at 8 bearings, 30-m drop, still air,
//! perfect sensing, default rail limits; `docs/guidance.md`). Between the tabulated fractions
//! the offset is interpolated along the shorter arc; outside them it is the nearest end's.
//! Rows whose directions scattered by more than 45 deg between bearings (the law found no
//! consistent direction there) are kept as measured and flagged in the documentation.

pub use crate::scenario::{
    calibrated_offset_deg, FRACTIONS, RIGID_BODY_PHASE_PULSE_DEG, RIGID_BODY_PREDICTIVE_DEG,
    THESIS_PHASE_PULSE_DEG, THESIS_PREDICTIVE_DEG,
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{ControllerKind, FormulationKind};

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
