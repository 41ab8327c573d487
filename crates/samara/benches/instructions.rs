//! Instruction counts (gungraun, under valgrind's callgrind): one thesis and one rigid-body
//! right-hand side and whole 20-s baseline flights. Unlike the wall-clock benchmarks of
//! `rhs.rs`, the counts do not drift with the machine's load, so a change of a few per cent is
//! visible in one run.
//!
//! Run with `cargo bench -p samara --bench instructions` after a one-time
//! `cargo install gungraun-runner --version 0.20.0` (the runner's version must match the
//! `gungraun` dev-dependency).
//!
//! Every call into samara is in the two setup functions below: each builds its inputs outside
//! the measured region and returns the work to count as a boxed closure (the indirect call
//! costs a few instructions, negligible beside one right-hand side).

use gungraun::{library_benchmark, library_benchmark_group, main};
use samara::formulation::rigid_body::RigidBody;
use samara::formulation::thesis::Thesis;
use samara::formulation::{Dynamics, Formulation};
use samara::scenario::Scenario;
use samara::simulation::simulate;
use std::hint::black_box;

/// `rhs/thesis` of `rhs.rs`: the Case 2 preset, a mid-flight state with the mass moving (the
/// ramp law of the segment [4, 5) s) at t = 4.5 s. The closure is one evaluation.
fn thesis_rhs() -> Box<dyn FnMut() -> f64> {
    let s = Scenario::preset("case2").unwrap();
    let model = Thesis::build(&s).unwrap();
    let law = s.actuator.law_on(4.0, 5.0, 0.0);
    let y = [
        0.3, -0.2, -3.0, 0.2, -0.1, -0.85, 0.25, 260.0, 0.02, 0.4, 75.0, -0.3,
    ];
    let mut dy = [0.0; 12];
    Box::new(move || {
        model.derivative(black_box(4.5), black_box(&y), &law, &mut dy);
        dy[11]
    })
}

/// `rhs/rigid-body` of `rhs.rs`: the same Case 2 state carried over to the centre of mass.
fn rigid_body_rhs() -> Box<dyn FnMut() -> f64> {
    let s = Scenario::preset("case2").unwrap();
    let model = RigidBody::build(&s).unwrap();
    let law = s.actuator.law_on(4.0, 5.0, 0.0);
    let y = [
        0.3, -0.2, -3.0, 0.2, -0.1, -0.85, 0.25, 260.0, 0.02, 0.4, 75.0, -0.3,
    ];
    let y13 = model.state_from_q(&y, 0.018, 0.009);
    let mut dy = [0.0; 13];
    Box::new(move || {
        model.derivative(black_box(4.5), black_box(&y13), &law, &mut dy);
        dy[12]
    })
}

/// `flight/baseline_20s` of `rhs.rs`: the baseline preset for 20 s with DOP853 at
/// rtol = atol = `rtol`, output off. The closure is one flight; it returns the number of
/// right-hand-side evaluations.
fn baseline_20s(rtol: f64) -> Box<dyn FnMut() -> u64> {
    let mut s = Scenario::preset("baseline").unwrap();
    s.integrator.rtol = rtol;
    s.integrator.atol = rtol;
    s.run.output_interval_s = 0.0; // output off
    Box::new(move || simulate(black_box(&s)).unwrap().rhs_evaluations)
}

#[library_benchmark]
#[bench::thesis(setup = thesis_rhs)]
#[bench::rigid_body(setup = rigid_body_rhs)]
fn rhs(mut evaluate: Box<dyn FnMut() -> f64>) -> f64 {
    black_box(evaluate())
}

#[library_benchmark]
#[bench::rtol_1e_6(args = (1e-6), setup = baseline_20s)]
#[bench::rtol_1e_10(args = (1e-10), setup = baseline_20s)]
fn flight(mut fly: Box<dyn FnMut() -> u64>) -> u64 {
    black_box(fly())
}

library_benchmark_group!(name = instructions, benchmarks = [rhs, flight]);

main!(library_benchmark_groups = instructions);
