//! Tick labels, the 3-D axes' label counts and the legend's rows.

use crate::figures::legend::{legend_layout, LegendEntry};
use crate::figures::ticks::{decade_tick, log_tick, tick, whole_decades};
use crate::figures::view3d::labels_for;

#[test]
fn tick_labels_are_compact() {
    assert_eq!(tick(&-20000.0), "-20000");
    assert_eq!(tick(&0.05), "0.05");
    assert_eq!(tick(&2.5), "2.5");
    assert_eq!(tick(&0.0), "0");
    assert_eq!(tick(&1234.5678), "1235");
    // a tick a rounding error below zero reads 0, never -0
    assert_eq!(tick(&-1.0e-17), "0");
    assert_eq!(tick(&-0.0), "0");
    assert_eq!(tick(&-0.00004), "-0.00004");
    assert_eq!(log_tick(&-2.0), "0.01");
    assert_eq!(log_tick(&-4.0), "1e-4");
    // a log axis over whole decades labels 10^k only, never a half decade
    assert_eq!(decade_tick(&-1.0), "0.1");
    assert_eq!(decade_tick(&(-2.0 + 1e-12)), "0.01");
    assert_eq!(decade_tick(&-0.5), "");
    assert_eq!(decade_tick(&-1.5), "");
    assert_eq!(whole_decades(-2.3, 0.4), 3.0);
    assert_eq!(whole_decades(-0.9, -0.2), 0.0);
}

#[test]
fn a_3d_axis_asks_for_enough_labels_for_three_ticks() {
    use plotters::coord::ranged1d::Ranged;
    let ticks = |r: std::ops::Range<f64>, n: usize| {
        plotters::coord::types::RangedCoordf64::from(r)
            .key_points(n)
            .len()
    };
    // four asked over -41 to 48 tick 0 alone
    assert!(ticks(-41.0..48.0, 4) < 3);
    let n = labels_for(-41.0..48.0, 4);
    assert!(n > 4 && ticks(-41.0..48.0, n) >= 3, "{n}");
    // enough already: as asked
    assert_eq!(labels_for(-0.1..0.12, 4), 4);
    assert!(ticks(-0.1..0.12, 4) >= 3);
}

#[test]
fn legend_entries_wrap_within_the_figure_width() {
    let e = |l: &str| LegendEntry {
        label: l.into(),
        colour: 0,
        dot: false,
    };
    let entries: Vec<LegendEntry> = (0..8)
        .map(|k| e(&format!("run {k}: m_m = 0.{k}m")))
        .collect();
    let one_row = legend_layout(&entries, 2000);
    assert!(one_row.iter().all(|&(_, r)| r == 0));
    assert!(one_row.windows(2).all(|w| w[1].0 > w[0].0));
    let wrapped = legend_layout(&entries, 600);
    assert!(wrapped.last().unwrap().1 >= 2, "{wrapped:?}");
    for (k, &(x, _)) in wrapped.iter().enumerate() {
        let w = 40 + 7 * entries[k].label.chars().count() as i32;
        assert!(x + w <= 600 - 12 || x == 12, "entry {k} at {x} overflows");
    }
}
