//! Vehicles in SIMD lanes for studies: [`LANES`] flights integrated in lock-step, each lane
//! with its own vehicle, state, step size and error control, so one vector instruction
//! advances four vehicles.
//!
//! - [`thesis`]: the thesis right-hand side over the lanes (structure of arrays);
//! - [`stepper`]: DOP853 in lock-step with per-lane t, h, accept/reject and FSAL, the ground
//!   and coning-limit events located on each lane's dense output, and a
//!   [`crate::summary::SummaryObserver`] per lane;
//! - [`summarize_batch`], [`simulate_batch`] and [`case_rows`]: the batch entry points the
//!   study runners use.
//!
//! Only [`batchable`] scenarios go through the lanes; any other falls back to the scalar
//! [`crate::simulation::summarize`], decided per scenario, so a case's result never depends on
//! its companions. See `docs/lanes.md` for what is batched and how well it agrees with the
//! scalar path.

/// A function of the lanes built twice, for the baseline target and for AVX2 with FMA, and
/// the build chosen at run time: `fn name / name_avx2(args) -> ret => body;` defines `name`,
/// which runs `body(args)` (a method with `self: ...`, `self.body(args)`) in the AVX2 build
/// `name_avx2` when the CPU has it. `body` must be `#[inline(always)]`, so it is compiled
/// into each build; no fused operation is written and Rust does not contract `a * b + c`, so
/// both builds give the same bits.
macro_rules! avx2_dispatch {
    ($(#[$attr:meta])* fn $name:ident / $avx2:ident (self: $recv:ty $(, $arg:ident: $ty:ty)* $(,)?)
        $(-> $ret:ty)? => $body:ident;) => {
        $(#[$attr])*
        fn $name(self: $recv $(, $arg: $ty)*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                if $crate::lanes::thesis::avx2_available() {
                    // SAFETY: the CPU has AVX2 and FMA (checked just above).
                    return unsafe { self.$avx2($($arg),*) };
                }
            }
            self.$body($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn $avx2(self: $recv $(, $arg: $ty)*) $(-> $ret)? {
            self.$body($($arg),*)
        }
    };
    ($(#[$attr:meta])* fn $name:ident / $avx2:ident ($($arg:ident: $ty:ty),* $(,)?)
        $(-> $ret:ty)? => $body:ident;) => {
        $(#[$attr])*
        fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                if $crate::lanes::thesis::avx2_available() {
                    // SAFETY: the CPU has AVX2 and FMA (checked just above).
                    return unsafe { $avx2($($arg),*) };
                }
            }
            $body($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn $avx2($($arg: $ty),*) $(-> $ret)? {
            $body($($arg),*)
        }
    };
}

pub mod stepper;
pub mod thesis;

pub use thesis::{Lane, LaneModel, LaneState, LANES};

use crate::environment::{AtmosphereModel, GravityModel};
use crate::integrator::Method;
use crate::scenario::{FormulationKind, Scenario};

/// True if `scenario` can fly in a lane: the thesis formulation with DOP853, any wind (still
/// air, steady, shear, gusts, tables, turbulence), constant gravity and density, the wing
/// enabled, and no events besides the ground and the coning limit. The mass follows
/// the scenario's moving-mass profile or, with a `[controller]`, the controller reading its
/// `[sensors]` ([`crate::guidance::GuidedActuator`], as the scalar path drives it).
pub fn batchable(scenario: &Scenario) -> bool {
    let env = &scenario.environment;
    scenario.formulation == FormulationKind::Thesis
        && scenario.integrator.method == Method::Dop853
        && scenario.events.is_empty()
        && env.atmosphere == AtmosphereModel::Constant
        && env.gravity_model == GravityModel::Constant
        && scenario.aero.enabled
}

use rayon::prelude::*;

use crate::study::{RunError, RunSpec, Study};
use crate::summary::FlightSummary;
use crate::summary_record::CaseRow;
use crate::validate::SetupError;

/// Scenarios flown by one task of the rayon pool: a few per lane, so lanes refill from the
/// chunk while the pool still balances the load.
pub const CHUNK: usize = 4 * LANES;

/// Summaries of `scenarios`, in order, as [`crate::simulation::summarize`] gives them:
/// [`batchable`] scenarios fly in lanes, chunks of [`CHUNK`] in parallel on the current rayon
/// pool; every other one through the scalar path. A scenario's result depends on nothing but
/// the scenario (not its lane, its chunk, the thread count or the order).
pub fn summarize_batch(scenarios: &[&Scenario]) -> Vec<Result<FlightSummary, SetupError>> {
    summarize_batch_with(scenarios, &|| {})
}

/// [`summarize_batch`] calling `on_done` once per flight, after its chunk or its scalar run.
pub fn summarize_batch_with(
    scenarios: &[&Scenario],
    on_done: &(dyn Fn() + Sync),
) -> Vec<Result<FlightSummary, SetupError>> {
    split(
        scenarios,
        CHUNK,
        stepper::fly,
        crate::simulation::summarize,
        on_done,
    )
}

/// Recorded flights flown by one task of [`simulate_batch`]: two per lane, so a study of a
/// few runs still spreads over the pool's threads.
pub const RECORDED_CHUNK: usize = 2 * LANES;

/// Run outputs of `scenarios`, in order, as [`crate::simulation::simulate`] gives them
/// (trajectories kept): [`batchable`] scenarios fly in lanes ([`stepper::fly_recorded`],
/// chunks of [`RECORDED_CHUNK`] in parallel on the current rayon pool), every other one
/// through the scalar path; `on_done` is called after each flight's chunk or scalar run, once
/// per flight. A scenario's output depends on nothing but the scenario.
pub fn simulate_batch(
    scenarios: &[&Scenario],
    on_done: &(dyn Fn() + Sync),
) -> Vec<Result<crate::simulation::RunOutput, SetupError>> {
    split(
        scenarios,
        RECORDED_CHUNK,
        stepper::fly_recorded,
        crate::simulation::simulate,
        on_done,
    )
}

/// The results of `scenarios`, in order: the [`batchable`] ones flown by `in_lanes`, chunks of
/// `chunk` in parallel on the current rayon pool, beside every other one flown alone by
/// `alone`; `on_done` once per scenario, after its chunk or its own run.
fn split<T: Send>(
    scenarios: &[&Scenario],
    chunk: usize,
    in_lanes: impl Fn(&[&Scenario]) -> Vec<T> + Sync,
    alone: impl Fn(&Scenario) -> T + Sync,
    on_done: &(dyn Fn() + Sync),
) -> Vec<T> {
    let (lanes, scalar): (Vec<usize>, Vec<usize>) =
        (0..scenarios.len()).partition(|&i| batchable(scenarios[i]));
    let (batched, flown_alone) = rayon::join(
        || {
            lanes
                .par_chunks(chunk)
                .flat_map_iter(|chunk| {
                    let group: Vec<&Scenario> = chunk.iter().map(|&i| scenarios[i]).collect();
                    let out = in_lanes(&group);
                    chunk.iter().for_each(|_| on_done());
                    out
                })
                .collect::<Vec<T>>()
        },
        || {
            scalar
                .par_iter()
                .map(|&i| {
                    let out = alone(scenarios[i]);
                    on_done();
                    out
                })
                .collect::<Vec<T>>()
        },
    );
    let mut out: Vec<Option<T>> = (0..scenarios.len()).map(|_| None).collect();
    for (i, r) in lanes
        .iter()
        .chain(&scalar)
        .zip(batched.into_iter().chain(flown_alone))
    {
        out[*i] = Some(r);
    }
    out.into_iter()
        .map(|r| r.expect("every scenario was flown"))
        .collect()
}

/// The summaries-table rows of cases `indices` of `study`, as
/// [`crate::summary_record::case_row`] builds them one at a time, with the batchable cases
/// flown in lanes ([`summarize_batch`]); None for an index past the end.
pub fn case_rows(study: &Study, indices: &[usize]) -> Vec<Option<CaseRow>> {
    let specs: Vec<Option<RunSpec>> = indices.iter().map(|&i| study.spec(i)).collect();
    let present: Vec<bool> = specs.iter().map(Option::is_some).collect();
    let mut rows = spec_rows(specs.into_iter().flatten().collect()).into_iter();
    present
        .into_iter()
        .map(|p| p.then(|| rows.next().expect("one row per spec")))
        .collect()
}

/// The rows of `specs`, in order, as [`crate::summary_record::spec_row`] gives them one by one,
/// with the [`batchable`] ones flown in lanes (a pure function of each spec, as
/// [`case_rows`]).
pub fn spec_rows(specs: Vec<RunSpec>) -> Vec<CaseRow> {
    let flyable: Vec<&Scenario> = specs
        .iter()
        .filter_map(|s| s.scenario.as_ref().ok())
        .collect();
    let mut flown = summarize_batch(&flyable).into_iter();
    let results: Vec<Result<FlightSummary, RunError>> = specs
        .iter()
        .map(|spec| match &spec.scenario {
            Ok(_) => flown
                .next()
                .expect("one summary per scenario")
                .map_err(RunError::from),
            Err(e) => Err(RunError::from(e.clone())),
        })
        .collect();
    specs
        .into_iter()
        .zip(results)
        .map(|(spec, result)| crate::summary_record::row_of(spec, result))
        .collect()
}
