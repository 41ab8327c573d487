//! The names a scenario chooses between that more than one part of it needs: the formulation
//! and the thesis's trigger time.

use serde::{Deserialize, Serialize};

/// The trigger time the thesis uses for every case study (s): about one precession cycle.
pub const THESIS_TRIGGER_S: f64 = 3.4263;

/// Which equations of motion to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FormulationKind {
    /// The thesis's 6-DoF model as printed.
    #[default]
    Thesis,
    /// The McConnell & Das reduced-order model (appendix D.2).
    Reduced,
    /// A physically consistent rigid-body model about the centre of mass, with quaternion
    /// attitude (model notes section 3).
    RigidBody,
}
