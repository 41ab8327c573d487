//! The one runner: every batch of flights samara flies (a study's cases, the report's thesis
//! runs, footprints, the optimiser's candidates, reachable sets, guidance studies, the command
//! line's sweeps and Python's `run_batch`) goes through a [`Fleet`].
//!
//! A fleet alone decides how each flight is flown: scenarios the SIMD lanes can fly
//! ([`crate::lanes::batchable`]) go four to a set of lanes, in chunks spread over the current
//! rayon pool; every other one flies alone through [`crate::simulation`]. A scenario's result
//! depends on nothing but the scenario (not its lane, its chunk, its companions, the thread
//! count or the order), so the fleet may also fly a scenario that several callers list once
//! and hand out copies ([`Fleet::flights`], [`Fleet::summaries`]). A flight that panics
//! becomes that flight's [`RunError::Panicked`], never an abort: a chunk of lanes that panics
//! is flown again one scenario at a time, each inside its own guard. Results come back in the
//! order given; [`Fleet::progress`] is told as flights land.
//!
//! ```
//! use samara::fleet::Fleet;
//! use samara::scenario::Scenario;
//! let base = Scenario::preset("baseline").unwrap()
//!     .with_overrides(&["initial.z_m=5", "run.ground_altitude_m=0", "run.duration_s=30"])
//!     .unwrap();
//! let heavier = base.clone().with("vehicle.moving_mass_fraction", 0.5).unwrap();
//! let flown = Fleet::new().summaries(&[&base, &heavier, &base]);
//! assert_eq!(flown.len(), 3);
//! let t = |i: usize| flown[i].as_ref().unwrap().impact_t_s.unwrap();
//! assert_eq!(t(0), t(2)); // one scenario, one flight
//! ```

use std::collections::HashMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

use rayon::prelude::*;

use crate::lanes::{self, LANES};
use crate::scenario::Scenario;
use crate::simulation::{self, RunOutput, SetupError};
use crate::study::{RunError, RunSpec, Study};
use crate::summary::FlightSummary;
use crate::summary_record::{self, CaseRow};

/// Summaries flown by one task of the rayon pool: a few per lane, so lanes refill from the
/// chunk while the pool still balances the load.
pub const CHUNK: usize = 4 * LANES;

/// Recorded flights (trajectories kept) flown by one task of the pool: two per lane, so a
/// batch of a few runs still spreads over the pool's threads.
pub const RECORDED_CHUNK: usize = 2 * LANES;

/// The runner of many flights; see the [module documentation](self).
#[derive(Clone, Copy, Default)]
pub struct Fleet<'a> {
    progress: Option<&'a (dyn Fn(usize) + Sync)>,
}

impl std::fmt::Debug for Fleet<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fleet")
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

impl<'a> Fleet<'a> {
    /// A fleet on the current rayon pool (size it with `rayon::ThreadPoolBuilder`, or call the
    /// fleet inside `pool.install`), reporting no progress.
    pub fn new() -> Self {
        Self::default()
    }

    /// Calls `landed(n)` each time `n` more flights have landed (from worker threads; the
    /// counts add up to the number of scenarios or jobs given).
    pub fn progress(mut self, landed: &'a (dyn Fn(usize) + Sync)) -> Self {
        self.progress = Some(landed);
        self
    }

    fn landed(&self, n: usize) {
        if let Some(p) = self.progress {
            p(n);
        }
    }

    /// The flight summaries of `scenarios`, in order, as [`simulation::summarize`] gives
    /// them (no trajectory kept, so no sample is interpolated); a scenario listed more than
    /// once is flown once.
    pub fn summaries(&self, scenarios: &[&Scenario]) -> Vec<Result<FlightSummary, RunError>> {
        self.deduplicated(scenarios, |unique| {
            self.split(
                unique,
                CHUNK,
                |group| in_lanes(unique, group),
                |i| simulation::summarize(unique[i]),
            )
        })
    }

    /// The run outputs of `scenarios` (trajectories sampled every `run.output_interval_s`),
    /// in order, as [`simulation::simulate`] gives them; a scenario listed more than once is
    /// flown once and its output copied (a flight is a pure function of its scenario; the
    /// copies' wall time is the one flight's).
    pub fn flights(&self, scenarios: &[&Scenario]) -> Vec<Result<RunOutput, RunError>> {
        self.deduplicated(scenarios, |unique| {
            self.split(
                unique,
                RECORDED_CHUNK,
                |group| {
                    let group = pick(unique, group);
                    let flown =
                        lanes::stepper::fly_recorded(&group, &simulation::own_actuators(&group));
                    flown
                },
                |i| simulation::simulate(unique[i]),
            )
        })
    }

    /// Every run of `study`, in order, trajectories kept ([`Fleet::flights`] of its
    /// scenarios; a refused case keeps its [`RunError::Invalid`]).
    pub fn study(&self, study: &Study) -> Vec<Result<RunOutput, RunError>> {
        let specs = study.runs();
        let flyable: Vec<&Scenario> = specs
            .iter()
            .filter_map(|s| s.scenario.as_ref().ok())
            .collect();
        let refused = specs.len() - flyable.len();
        let mut flown = self.flights(&flyable).into_iter();
        self.landed(refused);
        specs
            .iter()
            .map(|spec| match &spec.scenario {
                Ok(_) => flown.next().expect("one output per scenario"),
                Err(e) => Err(RunError::Invalid(e.clone())),
            })
            .collect()
    }

    /// The summaries-table rows of cases `indices` of `study`, in order, keeping no
    /// trajectory (the rows [`summary_record::case_row`] builds one at a time); None for an
    /// index past the end.
    pub fn case_rows(&self, study: &Study, indices: &[usize]) -> Vec<Option<CaseRow>> {
        let specs: Vec<Option<RunSpec>> = indices.iter().map(|&i| study.spec(i)).collect();
        let present: Vec<bool> = specs.iter().map(Option::is_some).collect();
        self.landed(present.iter().filter(|p| !**p).count());
        let mut rows = self
            .spec_rows(specs.into_iter().flatten().collect())
            .into_iter();
        present
            .into_iter()
            .map(|p| p.then(|| rows.next().expect("one row per spec")))
            .collect()
    }

    /// The rows of the runs `specs`, in order, keeping no trajectory (each the row
    /// [`summary_record::spec_row`] gives: a pure function of its spec). Cases are not
    /// deduplicated: a study's cases are distinct flights.
    pub fn spec_rows(&self, specs: Vec<RunSpec>) -> Vec<CaseRow> {
        let flyable: Vec<&Scenario> = specs
            .iter()
            .filter_map(|s| s.scenario.as_ref().ok())
            .collect();
        let refused = specs.len() - flyable.len();
        let mut flown = self
            .split(
                &flyable,
                CHUNK,
                |group| in_lanes(&flyable, group),
                |i| simulation::summarize(flyable[i]),
            )
            .into_iter();
        self.landed(refused);
        specs
            .into_iter()
            .map(|spec| {
                let result = match &spec.scenario {
                    Ok(_) => flown.next().expect("one summary per scenario"),
                    Err(e) => Err(RunError::Invalid(e.clone())),
                };
                summary_record::row_of(spec, result)
            })
            .collect()
    }

    /// `work` on every job in parallel, results in job order, for flights a caller flies
    /// itself (with its own observer or actuator, say, or writing files as it goes): each job
    /// inside a guard (a panic becomes its [`RunError::Panicked`]), progress told after each.
    pub fn each<J, T, W>(&self, jobs: &[J], work: W) -> Vec<Result<T, RunError>>
    where
        J: Sync,
        T: Send,
        W: Fn(&J) -> T + Sync + Send,
    {
        jobs.par_iter()
            .map(|j| {
                let out = guarded(|| work(j));
                self.landed(1);
                out
            })
            .collect()
    }

    /// `fly` over the distinct scenarios of `scenarios` (told apart by their resolved data, as
    /// text, so two scenarios that differ in any bit are two flights), the results handed out
    /// in the order of `scenarios` (the last user of each flight takes it, the others a copy).
    fn deduplicated<T: Clone>(
        &self,
        scenarios: &[&Scenario],
        fly: impl FnOnce(&[&Scenario]) -> Vec<T>,
    ) -> Vec<T> {
        let mut first: HashMap<String, usize> = HashMap::with_capacity(scenarios.len());
        let mut unique: Vec<&Scenario> = Vec::with_capacity(scenarios.len());
        let source: Vec<usize> = scenarios
            .iter()
            .map(|&s| {
                *first.entry(s.to_value().to_string()).or_insert_with(|| {
                    unique.push(s);
                    unique.len() - 1
                })
            })
            .collect();
        let repeated = scenarios.len() - unique.len();
        let flown = fly(&unique);
        self.landed(repeated);
        let mut last = vec![0; unique.len()];
        for (i, &u) in source.iter().enumerate() {
            last[u] = i;
        }
        let mut flown: Vec<Option<T>> = flown.into_iter().map(Some).collect();
        source
            .iter()
            .enumerate()
            .map(|(i, &u)| {
                let out = if last[u] == i {
                    flown[u].take()
                } else {
                    flown[u].clone()
                };
                out.expect("a flight is taken by its last user only")
            })
            .collect()
    }

    /// The results of `scenarios`, in order: the batchable ones flown by `in_lanes` (given
    /// their indices), chunks of `chunk` in parallel on the current rayon pool, beside every
    /// other one flown alone by `alone` (given its index); each chunk and each lone flight
    /// inside a guard.
    fn split<T: Send>(
        &self,
        scenarios: &[&Scenario],
        chunk: usize,
        in_lanes: impl Fn(&[usize]) -> Vec<Result<T, SetupError>> + Sync,
        alone: impl Fn(usize) -> Result<T, SetupError> + Sync,
    ) -> Vec<Result<T, RunError>> {
        let fly_alone = |i: usize| guarded(|| alone(i)).and_then(|r| r.map_err(RunError::from));
        let (batched, lone): (Vec<usize>, Vec<usize>) =
            (0..scenarios.len()).partition(|&i| lanes::batchable(scenarios[i]));
        let (from_lanes, flown_alone) = rayon::join(
            || {
                batched
                    .par_chunks(chunk)
                    .flat_map_iter(|chunk| {
                        let out: Vec<Result<T, RunError>> =
                            match catch_unwind(AssertUnwindSafe(|| in_lanes(chunk))) {
                                Ok(out) => {
                                    out.into_iter().map(|r| r.map_err(RunError::from)).collect()
                                }
                                // a panic in the lanes: each flight again, alone in its guard
                                Err(_) => chunk.iter().map(|&i| fly_alone(i)).collect(),
                            };
                        self.landed(chunk.len());
                        out
                    })
                    .collect::<Vec<_>>()
            },
            || {
                lone.par_iter()
                    .map(|&i| {
                        let out = fly_alone(i);
                        self.landed(1);
                        out
                    })
                    .collect::<Vec<_>>()
            },
        );
        let mut out: Vec<Option<Result<T, RunError>>> =
            (0..scenarios.len()).map(|_| None).collect();
        for (&i, r) in batched
            .iter()
            .chain(&lone)
            .zip(from_lanes.into_iter().chain(flown_alone))
        {
            out[i] = Some(r);
        }
        out.into_iter()
            .map(|r| r.expect("every scenario was flown"))
            .collect()
    }
}

/// Summaries of the scenarios `indices` of `scenarios` flown in lanes, each with its own
/// actuator.
fn in_lanes(scenarios: &[&Scenario], indices: &[usize]) -> Vec<Result<FlightSummary, SetupError>> {
    let group = pick(scenarios, indices);
    let flown = lanes::stepper::fly(&group, &simulation::own_actuators(&group));
    flown
}

/// The scenarios of `indices`.
fn pick<'s>(scenarios: &[&'s Scenario], indices: &[usize]) -> Vec<&'s Scenario> {
    indices.iter().map(|&i| scenarios[i]).collect()
}

/// `work()` inside a guard: a panic becomes [`RunError::Panicked`] with its message.
fn guarded<T>(work: impl FnOnce() -> T) -> Result<T, RunError> {
    catch_unwind(AssertUnwindSafe(work)).map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_string());
        RunError::Panicked(message)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{Mode, StudyDefinition, Sweep};
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn study(sweep: Sweep) -> Study {
        Study::new(&StudyDefinition {
            name: "t".into(),
            base: Scenario::preset("case1").unwrap(),
            overrides: vec![("run.duration_s".into(), 0.2.into())],
            mode: Mode::Grid,
            sweep: vec![sweep],
            dispersion: None,
        })
        .unwrap()
    }

    #[test]
    fn the_runner_returns_results_in_order_and_reports_each() {
        let study = study(Sweep::new("run.duration_s", [0.3, 0.1, 0.2]));
        let count = AtomicUsize::new(0);
        let landed = |n: usize| {
            count.fetch_add(n, Ordering::Relaxed);
        };
        let out = Fleet::new().progress(&landed).study(&study);
        let ends: Vec<f64> = out
            .iter()
            .map(|r| r.as_ref().unwrap().summary().t_final_s)
            .collect();
        assert_eq!(ends, vec![0.3, 0.1, 0.2]);
        assert_eq!(count.into_inner(), 3);
    }

    #[test]
    fn a_refused_case_keeps_its_error_and_is_counted() {
        let study = study(Sweep::new("vehicle.moving_mass_fraction", [0.4, 2.0]));
        let count = AtomicUsize::new(0);
        let landed = |n: usize| {
            count.fetch_add(n, Ordering::Relaxed);
        };
        let out = Fleet::new().progress(&landed).study(&study);
        assert!(out[0].is_ok());
        assert!(matches!(out[1], Err(RunError::Invalid(_))), "{:?}", out[1]);
        let rows = Fleet::new().progress(&landed).case_rows(&study, &[1, 0, 7]);
        assert!(rows[0].as_ref().unwrap().invalid.is_some());
        assert!(rows[1].as_ref().unwrap().summary.is_some());
        assert!(rows[2].is_none());
        assert_eq!(count.into_inner(), 2 + 3);
    }

    #[test]
    fn a_shared_scenario_flies_once_and_every_user_gets_its_output() {
        // thesis flights in lanes and a DOPRI5 one alone, one of each listed twice
        let a = Scenario::preset("case2")
            .unwrap()
            .with("run.duration_s", 0.4)
            .unwrap();
        let b = a.clone().with("integrator.method", "dopri5").unwrap();
        let c = a.clone().with("vehicle.moving_mass_fraction", 0.3).unwrap();
        let count = AtomicUsize::new(0);
        let landed = |n: usize| {
            count.fetch_add(n, Ordering::Relaxed);
        };
        let out = Fleet::new()
            .progress(&landed)
            .flights(&[&a, &b, &a, &c, &b]);
        assert_eq!(count.into_inner(), 5);
        let run = |i: usize| out[i].as_ref().unwrap();
        for (i, j) in [(0, 2), (1, 4)] {
            assert_eq!(run(i).final_row, run(j).final_row);
            assert_eq!(run(i).steps, run(j).steps);
            // flown once: the users share one flight's measured wall time (two flights of
            // the same scenario would not measure the same nanoseconds)
            assert_eq!(run(i).wall_time_s.to_bits(), run(j).wall_time_s.to_bits());
        }
        assert_ne!(run(0).final_row, run(3).final_row);
        // each as it flies alone
        for (i, s) in [(0, &a), (1, &b), (3, &c)] {
            let alone = simulation::simulate(s).unwrap();
            if lanes::batchable(s) {
                // the lanes' kernel agrees with the scalar one to round-off (docs/lanes.md)
                for (x, y) in run(i).final_row.iter().zip(&alone.final_row) {
                    assert!((x - y).abs() <= 1e-7 * (1.0 + y.abs()), "{x} vs {y}");
                }
            } else {
                assert_eq!(run(i).final_row, alone.final_row);
            }
        }
    }

    #[test]
    fn a_panic_becomes_that_jobs_error_and_the_others_finish() {
        let jobs = [1, 2, 3, 4];
        let out = Fleet::new().each(&jobs, |&j| {
            if j == 3 {
                panic!("job {j} broke");
            }
            j * 10
        });
        assert_eq!(out[0], Ok(10));
        assert_eq!(out[3], Ok(40));
        assert_eq!(out[2], Err(RunError::Panicked("job 3 broke".into())));
        assert_eq!(
            out[2].as_ref().unwrap_err().to_string(),
            "panic: job 3 broke"
        );
    }
}
