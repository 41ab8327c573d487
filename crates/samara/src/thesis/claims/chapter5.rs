//! The claims of chapter 5 that need more than the mass sweeps: the terminal velocity restated
//! and how long the moving mass may stay extended (Figure 5-1).

use crate::actuator::MovingMassProfile;
use crate::analysis;
use crate::column::{Column, MissingColumn};
use crate::thesis::studies::{chosen_run, CASES};

use super::claim::{Claim, ClaimInputs, Verdict};
use super::measure::{wrap_deg, SmoothVelocity};

/// Chapter 5: the terminal velocity restated, and how long the mass may stay extended.
pub(super) fn chapter5(inp: &ClaimInputs, out: &mut Vec<Claim>) -> Result<(), MissingColumn> {
    if let Some(c4) = chosen_run(&CASES[3], inp.case_mass_sweeps[3]) {
        let tr = c4.trajectory();
        let t = tr.column(Column::T)?;
        let vz = tr.column(Column::Vz)?;
        let v = -analysis::window_mean(t, vz, 15.0, 20.0).unwrap_or(f64::NAN);
        let accel = analysis::window_slope(t, vz, 15.0, 20.0).unwrap_or(f64::NAN);
        let g = inp.baseline_60s.scenario.environment.gravity_m_s2;
        out.push(
            Claim::new(
                "case4-terminal-1g",
                "chapter 5",
                "Case 4: terminal velocity 'nearly 1g' (against section 4.3.4.1's 'near 7 m/s')",
                "The Case 4 simulation indicated that the extremely rapid oscillation of the moving mass likely caused the samara to tumble, reaching a terminal velocity that was nearly 1g.",
            )
            .value(
                v,
                "m/s",
                format!("{v:.2} m/s, mean vertical acceleration {accel:+.3} m/s^2"),
            )
            .window("Case 4 at 0.4m, 15-20 s")
            .note(&format!(
                "the thesis contradicts itself: a velocity of 'nearly 1g' read as {g} m/s is not 'near 7m/s' (section 4.3.4.1), and read as an acceleration it is not a terminal velocity (samara's mean a_z over 15-20 s is {accel:+.3} m/s^2); samara's {v:.2} m/s is closer to 7 than to {g}"
            )),
        );
        if let Some(last) = out.last_mut() {
            last.verdict = Verdict::ThesisInconsistent;
            last.criterion = "none: the thesis's two statements disagree".into();
        }
    }

    // "roughly 5 to 8 seconds in the extended position before ... significant deviation".
    let long = inp.case2_long;
    let reached = match long.scenario.actuator {
        MovingMassProfile::Case2 {
            t1_s, ramp_up_s, ..
        } => t1_s + ramp_up_s,
        _ => f64::NAN,
    };
    let t_p = inp.baseline.t_p;
    let v = SmoothVelocity::of(long.trajectory(), t_p)?;
    let (t, heading) = (v.t, |i: usize| v.heading(i));
    let i_ref = t.partition_point(|&s| s < reached + t_p / 2.0);
    let dev_at = (i_ref..t.len())
        .find(|&i| {
            wrap_deg((heading(i) - heading(i_ref.min(t.len() - 1))).to_degrees()).abs() > 45.0
        })
        .map_or(f64::NAN, |i| t[i] - reached);
    out.push(
        Claim::new(
            "case2-extended-5-8s",
            "chapter 5, Figure 5-1",
            "The mass can stay extended roughly 5 to 8 s before the path deviates significantly",
            "it was found with the specific samara design used in this study that the moving mass could last roughly 5 to 8 seconds in the extended position before the samara saw significant deviation in direction.",
        )
        .value(
            dev_at,
            "s",
            format!("the heading turns 45 deg from its value half a precession cycle into the hold {dev_at:.2} s after the mass reaches R_ub"),
        )
        .window("Case 2 held 18 s (Figure 5-1), heading of the velocity smoothed over one precession period")
        .test(
            "time to a 45-deg deviation within 5-8 s".into(),
            Some(6.5),
            Some(1.5),
            (5.0..=8.0).contains(&dev_at),
        )
        .note("'significant deviation' is not quantified; samara takes a 45-deg turn of the smoothed heading"),
    );
    Ok(())
}
