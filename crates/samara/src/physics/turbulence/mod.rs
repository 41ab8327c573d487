//! Atmospheric turbulence: a three-dimensional field that evolves in time, with the intensities
//! and scale lengths of MIL-F-8785C's low-altitude model at the height of each sample.
//!
//! [`TurbulenceField`] is a sum of random Fourier modes (Kraichnan 1970; the random flow
//! generation of Smirnov, Shi & Celik 2001 and its height-dependent form in Huang, Li & Wu
//! 2010): wavevectors drawn over the 3-D energy spectrum of the Dryden or von Kármán form, each
//! mode with its own random frequency so that the air a vehicle is carried along with
//! decorrelates on Hanna's (1982) Lagrangian time scale 0.5 z / sigma_w (the vertical
//! component; the horizontal ones up to 3x more slowly, see below), and carried by the
//! wind at 20 ft. It can be evaluated anywhere in space and time, costs O(modes) per
//! evaluation, allocates nothing, and its memory does not depend on the flight. See
//! `docs/model.md` (turbulence) for the choice and its limits.
//!
//! Sources: MIL-F-8785C §3.7 (continuous random turbulence: Dryden and von Kármán forms, the
//! low-altitude model for h < 1000 ft) and MIL-HDBK-1797 (the von Kármán forms with the
//! constant 1.339). The standards give the low-altitude formulas in feet and knots; everything
//! here is SI, converted at the edges with [`FT_TO_M`] and [`KT_TO_M_S`].
//!
//! ```
//! use samara::turbulence::{FieldSpec, Severity, SpectrumForm, TurbulenceField};
//! let spec = FieldSpec::new(SpectrumForm::VonKarman, Severity::Light.wind_20ft_m_s(), 7);
//! let field = TurbulenceField::new(spec);
//! // at t = 2 s, (x, y) = (-12.3, 4) m, 10 m above ground; derivative along the vertical
//! let (gust_m_s, _d_ds) = field.at(2.0, -12.3, 4.0, 10.0, &[0.0, 0.0, 1.0]);
//! assert!(gust_m_s.iter().all(|g| g.is_finite()));
//! ```

mod field;
mod standard;

pub use field::*;
pub use standard::*;
