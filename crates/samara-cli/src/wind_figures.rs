//! The wind study's figures (`samara::thesis::wind`): what steering survives, and where the
//! uncontrolled vehicle drifts and lands.

use samara::thesis::wind::{AirCondition, Drift, Outcome, VEHICLES};
use samara::thesis::Run;

use crate::figures::{thin, Curve, Figure, Panel};
use crate::thesis_figures::{col, PLOT_POINTS};

/// Wind figures of the drift study, runs in its order (five vehicles per condition) and their
/// drifts: 1, each case's path relative to the uncontrolled vehicle in the same air until the
/// first of the two lands, one panel per column (the first seed of each turbulent one);
/// 2, the uncontrolled vehicle's drift in each column (the first seed of a turbulent one) and
/// its landing points over every seed. Every label names its mean wind and W20.
pub fn wind(runs: &[Run], conditions: &[AirCondition], drifts: &[Drift]) -> [Figure; 2] {
    let n = VEHICLES.len();
    let mut shown = Vec::new();
    let mut paths = Vec::new();
    let mut groups_seen: Vec<&AirCondition> = Vec::new();
    for (c, group) in conditions.iter().zip(runs.chunks(n)) {
        if groups_seen.iter().any(|g| g.group == c.group) {
            continue;
        }
        groups_seen.push(c);
        let base = group[0].trajectory();
        let (bx, by) = (col(base, "x"), col(base, "y"));
        let curves: Vec<Curve> = group[1..]
            .iter()
            .map(|r| {
                let t = r.trajectory();
                let (x, y) = (col(t, "x"), col(t, "y"));
                // same sample times from t = 0, until the first of the two lands
                let m = x.len().min(bx.len());
                let pts: Vec<(f64, f64)> = (0..m).map(|i| (x[i] - bx[i], y[i] - by[i])).collect();
                Curve {
                    label: r.label.clone(),
                    points: thin(&pts, PLOT_POINTS),
                }
            })
            .collect();
        let mut p = Panel::new(
            &short(c, true),
            "x − x_baseline (m)",
            "y − y_baseline (m)",
            curves,
        );
        p.equal_aspect = true;
        shown.push(p);
        let pts: Vec<(f64, f64)> = bx.iter().zip(by).map(|(a, b)| (*a, *b)).collect();
        paths.push(Curve {
            label: short(c, true),
            points: thin(&pts, PLOT_POINTS),
        });
    }
    let mut overhead = Panel::new(
        "the uncontrolled vehicle: drift (lines: the first seed of each column) and landing points (dots: every seed)",
        "x (m)",
        "y (m)",
        paths,
    );
    overhead.equal_aspect = true;
    // cloud i takes the colour of curve i: the columns without seeds get empty clouds
    for c in groups_seen {
        let of: Vec<&Drift> = drifts
            .iter()
            .filter(|d| d.vehicle == VEHICLES[0] && d.group == c.group && d.seed.is_some())
            .collect();
        let count = |o: Outcome| of.iter().filter(|d| d.outcome == o).count();
        overhead.scatter.push(Curve {
            label: if of.is_empty() {
                String::new()
            } else {
                format!(
                    "landings, {}: {} of {} (after losing autorotation: {})",
                    short(c, false),
                    count(Outcome::Autorotating) + count(Outcome::LostAutorotation),
                    of.len(),
                    count(Outcome::LostAutorotation),
                )
            },
            points: of
                .iter()
                .filter(|d| matches!(d.outcome, Outcome::Autorotating | Outcome::LostAutorotation))
                .map(|d| (d.end[0], d.end[1]))
                .collect(),
        });
    }
    [
        Figure {
            title: "Wind 1. Steering that survives: each case relative to the uncontrolled vehicle in the same air, until the first lands (rigid-body, 20 m drop)".into(),
            view3d: None,
            panels: shown,
            columns: 3,
            size: (1650, 900),
        },
        Figure::single(
            "Wind 2. Drift and landing points of the uncontrolled vehicle (20 m drop to the ground; mean wind towards +x)",
            overhead,
            (1500, 900),
        ),
    ]
}

/// A label short enough for a panel title or a legend entry, built from the condition and
/// keeping its mean wind and W20: "light turbulence, seed 1: W20 and 20-ft mean wind 7.72 m/s"; a condition without turbulence keeps its column label, which names its mean wind.
fn short(c: &AirCondition, with_seed: bool) -> String {
    let Some(w20) = c.w20_m_s else {
        return c.group.clone();
    };
    let name = c.group.split(" (").next().unwrap_or(&c.group);
    let seed = match (with_seed, c.seed) {
        (true, Some(s)) => format!(", seed {s}"),
        _ => String::new(),
    };
    if (w20 - c.mean_wind_20ft_m_s).abs() < 1e-9 {
        format!("{name}{seed}: W20 and 20-ft mean wind {w20:.2} m/s")
    } else {
        format!(
            "{name}{seed}: W20 {w20:.2} m/s, 20-ft mean wind {:.2} m/s",
            c.mean_wind_20ft_m_s
        )
    }
}
