//! The two drawings of a figure (the SVG's from what the PNG's kept) and the files they write.

use plotters::prelude::*;

use super::{helix, stream};
use crate::figures::files::rgb;
use crate::figures::layout::draw_figure;
use crate::figures::memo::Pass;
use crate::figures::style::register_fonts;
use crate::figures::{save, Curve, Figure, Panel};

/// The SVG is drawn from what the PNG's drawing kept (axis ranges, the points of lines and
/// bands): drawn that way into a bitmap, it is the PNG to the pixel, from fewer points,
/// also where a line leaves its panel.
#[test]
fn the_second_drawing_from_the_memo_is_the_first() {
    let noise = stream(8000, 1000, 7);
    let wobbly = |k: usize| -> Vec<(f64, f64)> {
        (0..8000)
            .map(|i| {
                (
                    i as f64 * 1e-3,
                    (i as f64 * 3e-3).sin() + (noise[i] - 500 + k as i32) as f64 * 1e-3,
                )
            })
            .collect()
    };
    let curve = |k: usize| Curve {
        label: format!("run {k}"),
        points: wobbly(k),
    };
    // its 2-pixel lines swing far beyond the y-range (set from 1 s) in the first second
    let swinging = |k: usize| Curve {
        label: format!("run {k}"),
        points: wobbly(k)
            .into_iter()
            .zip(&noise)
            .enumerate()
            .map(|(i, ((x, y), &n))| {
                (
                    x,
                    y + f64::from(u8::from(i < 1000)) * (n - 500) as f64 * 1e-2,
                )
            })
            .collect(),
    };
    let mut banded = Panel::new("(c) banded", "t (s)", "y", vec![swinging(0), swinging(1)]);
    banded.envelopes = (0..2)
        .map(|k| {
            wobbly(k)
                .iter()
                .map(|&(x, y)| (x, y - 0.2, y + 0.3))
                .collect()
        })
        .collect();
    banded.y_from_x = Some(1.0);
    let mut dots = Panel::new("(d) dots", "t (s)", "y", vec![curve(2)]);
    dots.markers = true;
    dots.log_y = true;
    let fig = Figure {
        title: "Figure T-2. Memo".into(),
        view3d: Some(vec![helix(6000, 0.01)]),
        panels: vec![
            Panel::new("(b) lines", "t (s)", "y", vec![curve(0), curve(1)]),
            banded,
            dots,
        ],
        columns: 2,
        size: (900, 700),
    };
    register_fonts();
    let (first, memo) = rgb(&fig).unwrap();
    let mut again = vec![0u8; first.len()];
    let area = BitMapBackend::with_buffer(&mut again, fig.size).into_drawing_area();
    draw_figure(area, &fig, Pass::Again(&memo)).unwrap();
    let differ = first
        .chunks(3)
        .zip(again.chunks(3))
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(differ, 0, "{differ} pixels differ");
    let kept: usize = memo
        .panels
        .iter()
        .flat_map(|p| p.curves.iter().chain(&p.bands))
        .map(Vec::len)
        .sum();
    assert!(kept > 1000 && kept < 5 * 8000, "{kept}");
    assert!(memo.paths3d[0].len() < 6000, "{}", memo.paths3d[0].len());
}

#[test]
fn figure_files_are_valid_png_and_svg_with_the_title() {
    let dir = std::env::temp_dir().join(format!("samara-fig-test-{}", std::process::id()));
    let pts: Vec<(f64, f64)> = (0..200)
        .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
        .collect();
    let fig = Figure {
        title: "Figure T-1. A test figure".into(),
        view3d: Some(vec![helix(300, 0.1)]),
        panels: vec![Panel::new(
            "(b) sine",
            "time t (s)",
            "y (m)",
            vec![Curve {
                label: "run 1".into(),
                points: pts,
            }],
        )],
        columns: 2,
        size: (900, 400),
    };
    save(&dir, "fig-test", &fig).unwrap();
    let png = std::fs::read(dir.join("fig-test.png")).unwrap();
    assert!(png.len() > 5_000);
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.join("fig-test.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
    assert!(svg.contains("Figure T-1. A test figure"));
    assert!(svg.contains("time t (s)"));
    std::fs::remove_dir_all(&dir).ok();
}
