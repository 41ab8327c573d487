//! The wind study's table and text: medians and interquartile ranges over the flights that
//! kept autorotation and landed, the others counted apart.

use crate::footprint::percentile_sorted;

use super::air::{DURATION_S, VEHICLES};
use super::drift::{Drift, Outcome};

/// Median and quartiles of a sample (linear interpolation between order statistics, the
/// default of R and numpy), and its extremes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quartiles {
    /// Smallest value.
    pub min: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Largest value.
    pub max: f64,
}

/// The [`Quartiles`] of `v` (NaN values dropped); None when nothing is left.
pub fn quartiles(v: &[f64]) -> Option<Quartiles> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
    if s.is_empty() {
        return None;
    }
    s.sort_by(f64::total_cmp);
    let at = |p: f64| percentile_sorted(&s, p);
    Some(Quartiles {
        min: s[0],
        q1: at(0.25),
        median: at(0.5),
        q3: at(0.75),
        max: s[s.len() - 1],
    })
}

/// One number of a flight, for a row of the table.
type Quantity = fn(&Drift) -> f64;

/// The columns (condition groups), in the order they first appear.
fn groups(drifts: &[Drift]) -> Vec<String> {
    let mut groups: Vec<String> = Vec::new();
    for d in drifts {
        if !groups.contains(&d.group) {
            groups.push(d.group.clone());
        }
    }
    groups
}

fn of<'a>(drifts: &'a [Drift], v: &'a str, g: &'a str) -> impl Iterator<Item = &'a Drift> {
    drifts
        .iter()
        .filter(move |d| d.vehicle == v && d.group == g)
}

/// The outcome of `vehicle` in still air (the first group).
fn still_outcome(drifts: &[Drift], vehicle: &str) -> Option<Outcome> {
    let first = &drifts.first()?.group;
    drifts
        .iter()
        .find(|d| d.vehicle == vehicle && d.group == *first)
        .map(|d| d.outcome)
}

/// Whether a flight enters the statistics: it landed and kept autorotation, or lost it as its
/// vehicle does in still air too (Case 4's resonance tumbles it by design).
fn counted(d: &Drift, still: Option<Outcome>) -> bool {
    match d.outcome {
        Outcome::Autorotating => true,
        Outcome::LostAutorotation => still == Some(Outcome::LostAutorotation),
        Outcome::NotLanded | Outcome::Failed => false,
    }
}

/// A cell: the single value of a condition without seeds, else median [q1, q3].
fn cell(v: &[f64], digits: usize) -> String {
    match quartiles(v) {
        None => "n/a (no flight counted)".into(),
        Some(q) if v.len() == 1 => format!("{:.digits$}", q.median),
        Some(q) => format!(
            "{:.digits$} [{:.digits$}, {:.digits$}]",
            q.median, q.q1, q.q3
        ),
    }
}

/// The table of the report. Rows: the uncontrolled vehicle's flight time and its drift from
/// the release point downwind (x) and across the wind (y); for each case the part of its
/// displacement from the uncontrolled vehicle (at the first of the two landings) that lies
/// along its still-air displacement, its share of the still-air value and the scatter across
/// that direction; then for every vehicle how its flights ended. A column with seeds gives
/// median [first quartile, third quartile] over the flights counted: landed and kept
/// autorotation (or lost it as in still air), the baseline in the same air too for a case's
/// steering; the others are counted in the last rows, not averaged in.
pub fn table(drifts: &[Drift]) -> (Vec<String>, Vec<Vec<String>>) {
    let groups = groups(drifts);
    let mut head = vec!["vehicle: quantity (median [interquartile range] over seeds)".to_string()];
    head.extend(groups.iter().cloned());
    let base = VEHICLES[0];
    let base_still = still_outcome(drifts, base);
    let mut rows = Vec::new();
    let baseline_rows: [(&str, Quantity); 3] = [
        ("baseline: flight time (s)", |d| d.t_end),
        ("baseline: drift downwind, x (m)", |d| d.end[0]),
        ("baseline: drift across the wind, y (m)", |d| d.end[1]),
    ];
    for (name, f) in baseline_rows {
        let mut row = vec![name.to_string()];
        for g in &groups {
            let v: Vec<f64> = of(drifts, base, g)
                .filter(|d| counted(d, base_still))
                .map(f)
                .collect();
            row.push(cell(&v, 1));
        }
        rows.push(row);
    }
    for v in &VEHICLES[1..] {
        let Some(still) = of(drifts, v, &groups[0]).next().map(|d| d.steered) else {
            continue;
        };
        let vs = still_outcome(drifts, v);
        let len = still[0].hypot(still[1]);
        let dir = [still[0] / len, still[1] / len];
        let mut row = vec![format!(
            "{v}: along its still-air steering (m; share of still air; median across, m)"
        )];
        for g in &groups {
            let pairs: Vec<&Drift> = of(drifts, v, g)
                .filter(|d| counted(d, vs) && counted_baseline(d, base_still))
                .collect();
            let along: Vec<f64> = pairs
                .iter()
                .map(|d| d.steered[0] * dir[0] + d.steered[1] * dir[1])
                .collect();
            let across: Vec<f64> = pairs
                .iter()
                .map(|d| (d.steered[1] * dir[0] - d.steered[0] * dir[1]).abs())
                .collect();
            row.push(match (quartiles(&along), quartiles(&across)) {
                (Some(a), Some(c)) => format!(
                    "{} ({:.0} %; {:.2})",
                    cell(&along, 2),
                    100.0 * a.median / len,
                    c.median
                ),
                _ => cell(&along, 2),
            });
        }
        rows.push(row);
    }
    for v in VEHICLES {
        let vs = still_outcome(drifts, v);
        let mut row = vec![format!(
            "{v}: flights counted / lost autorotation / not landed in {DURATION_S:.0} s or failed"
        )];
        for g in &groups {
            let all: Vec<&Drift> = of(drifts, v, g).collect();
            let n = |o: &[Outcome]| all.iter().filter(|d| o.contains(&d.outcome)).count();
            let lost = n(&[Outcome::LostAutorotation]);
            let mut s = format!(
                "{} / {lost} / {}",
                all.iter().filter(|d| counted(d, vs)).count(),
                n(&[Outcome::NotLanded, Outcome::Failed])
            );
            if vs == Some(Outcome::LostAutorotation) && lost > 0 {
                s.push_str(" (tumbles in still air too: counted)");
            }
            row.push(s);
        }
        rows.push(row);
    }
    (head, rows)
}

/// Whether the baseline in a case's air enters its steering's statistics.
fn counted_baseline(d: &Drift, base_still: Option<Outcome>) -> bool {
    match d.baseline_outcome {
        Outcome::Autorotating => true,
        Outcome::LostAutorotation => base_still == Some(Outcome::LostAutorotation),
        Outcome::NotLanded | Outcome::Failed => false,
    }
}

/// The measured numbers of the report's text, one sentence per turbulence severity: the
/// uncontrolled vehicle's flight times (median, interquartile range, extremes), its drift
/// downwind and across the wind, and how many of its flights lost autorotation or did not
/// land, against its still-air flight.
pub fn summary(drifts: &[Drift]) -> Vec<String> {
    let groups = groups(drifts);
    let base = VEHICLES[0];
    let base_still = still_outcome(drifts, base);
    let still_t = groups
        .first()
        .and_then(|g| of(drifts, base, g).next())
        .map(|d| d.t_end)
        .unwrap_or(f64::NAN);
    let mut out = Vec::new();
    for g in &groups {
        let all: Vec<&Drift> = of(drifts, base, g).collect();
        if all.len() < 2 {
            continue;
        }
        let name = g.split(" (").next().unwrap_or(g);
        let kept: Vec<&Drift> = all
            .iter()
            .copied()
            .filter(|d| counted(d, base_still))
            .collect();
        let q = |f: fn(&Drift) -> f64| quartiles(&kept.iter().map(|d| f(d)).collect::<Vec<_>>());
        let (Some(t), Some(x), Some(y)) = (q(|d| d.t_end), q(|d| d.end[0]), q(|d| d.end[1])) else {
            out.push(format!(
                "In {name}, no uncontrolled flight kept autorotation and landed."
            ));
            continue;
        };
        let y_max = kept.iter().map(|d| d.end[1].abs()).fold(0.0, f64::max);
        let lost = all
            .iter()
            .filter(|d| d.outcome == Outcome::LostAutorotation)
            .count();
        let aloft = all
            .iter()
            .filter(|d| matches!(d.outcome, Outcome::NotLanded | Outcome::Failed))
            .count();
        out.push(format!(
            "In {name} ({n} seeds), the uncontrolled vehicle's flight time is {:.1} s \
             (interquartile range {:.1}-{:.1} s, {:.1}-{:.1} s in all; {still_t:.1} s in still \
             air); it lands {:.0} m downwind ({:.0}-{:.0} m) and {:.1} m across the wind \
             ({:.1} to {:.1} m, at most {y_max:.1} m from the wind's line); {lost} of its \
             flights lost autorotation and {aloft} were still aloft after {DURATION_S:.0} s or \
             failed.",
            t.median,
            t.q1,
            t.q3,
            t.min,
            t.max,
            x.median,
            x.q1,
            x.q3,
            y.median,
            y.q1,
            y.q3,
            n = all.len(),
        ));
    }
    out
}
