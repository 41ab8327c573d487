//! Beyond the thesis: its baseline and four cases in real air. The thesis flew every case in
//! still air and named wind as future work; this study drops each vehicle from 20 m, released
//! drifting with the air, in still air, a steady breeze, a log-law shear and MIL-F-8785C light
//! and moderate turbulence ([`SEEDS_PER_SEVERITY`] seeds each), with the physically consistent
//! `rigid-body` formulation (gusts tumble vehicles past the thesis formulation's Euler-angle
//! singularity), every flight to the ground, and asks how much of each case's lateral
//! displacement survives: the displacement of a case's vehicle relative to the uncontrolled
//! vehicle in the same air. Turbulent flights are summarised by medians and interquartile
//! ranges over the flights that kept autorotation and landed; the others are counted apart
//! ([`Outcome`]), so one flight that tumbled cannot move a column.

mod air;
mod drift;
mod table;

pub use air::*;
pub use drift::*;
pub use table::{quartiles, summary, table, Quartiles};
