//! The points kept of 1-pixel lines, of bands and of wide lines, and the pieces of a path
//! inside a frame.

use super::stream;
use crate::figures::frame::Frame;
use crate::figures::outline::wide_line_points;
use crate::figures::pixels::Pixel;
use crate::figures::pixels::{column_ends, column_extremes};

/// The maximal runs of consecutive points in one pixel column.
fn runs(v: &[Pixel]) -> Vec<&[Pixel]> {
    v.chunk_by(|a, b| a.0 == b.0).collect()
}

#[test]
fn column_extremes_keep_each_columns_ends_and_extremes_in_order() {
    // a noisy curve of 5000 points over 300 columns, some of them revisited
    let ys = stream(5000, 400, 2);
    let pts: Vec<Pixel> = (0..5000_i32)
        .map(|i| {
            let x = i * 300 / 5000 - i32::from(i % 97 < 3);
            (x, ys[i as usize] - 100)
        })
        .collect();
    let kept: Vec<Pixel> = column_extremes(&pts).iter().map(|&i| pts[i]).collect();
    assert!(
        kept.len() < pts.len() / 2,
        "{} of {}",
        kept.len(),
        pts.len()
    );
    let (before, after) = (runs(&pts), runs(&kept));
    assert_eq!(before.len(), after.len());
    for (a, b) in before.iter().zip(&after) {
        let ys = |r: &[Pixel]| r.iter().map(|p| p.1).collect::<Vec<_>>();
        assert_eq!((a[0], a[a.len() - 1]), (b[0], b[b.len() - 1]));
        assert_eq!(ys(a).iter().min(), ys(b).iter().min());
        assert_eq!(ys(a).iter().max(), ys(b).iter().max());
        assert!(b.len() <= 4 && b.len() <= a.len());
        // a run of several points keeps at least two: the segment that draws its column
        assert!(a.len() == 1 || b.len() >= 2);
        // in their order: b is a subsequence of a
        let mut it = a.iter();
        assert!(b.iter().all(|q| it.any(|p| p == q)), "{a:?} -> {b:?}");
    }
    assert!(column_extremes(&[]).is_empty());
    assert_eq!(column_extremes(&[(3, 4)]), [0]);
    assert_eq!(column_extremes(&[(3, 4), (3, 4)]), [0, 1]);
    // kept again, the points kept are all kept: the SVG, drawn from the PNG's points, draws
    // what the PNG drew
    assert_eq!(column_extremes(&kept), (0..kept.len()).collect::<Vec<_>>());
}

#[test]
fn column_ends_keep_every_edge_between_columns() {
    let edges_across = |v: &[Pixel]| -> Vec<(Pixel, Pixel)> {
        let closing = [(v[v.len() - 1], v[0])];
        v.windows(2)
            .map(|w| (w[0], w[1]))
            .chain(closing)
            .filter(|(a, b)| a.0 != b.0)
            .collect()
    };
    // a band 400 pixels wide and 60 high: upper edge forward, lower edge back
    let n = 1500;
    let hi = stream(n, 30, 3);
    let lo = stream(n, 30, 4);
    let band: Vec<Pixel> = (0..n)
        .map(|i| (i as i32 * 400 / n as i32, 10 + hi[i]))
        .chain(
            (0..n)
                .rev()
                .map(|i| (i as i32 * 400 / n as i32, 40 + lo[i])),
        )
        .collect();
    let kept: Vec<Pixel> = column_ends(&band).iter().map(|&i| band[i]).collect();
    assert!(kept.len() < band.len() * 2 / 3, "{}", kept.len());
    assert_eq!(edges_across(&kept), edges_across(&band));
    // a polygon taller than wide is kept whole
    let tall: Vec<Pixel> = band.iter().map(|&(x, y)| (y, x)).collect();
    assert_eq!(column_ends(&tall), (0..tall.len()).collect::<Vec<_>>());
    assert_eq!(column_ends(&kept), (0..kept.len()).collect::<Vec<_>>());
}

#[test]
fn a_path_is_split_where_it_leaves_the_frame() {
    let f = Frame {
        x0: 10,
        y0: 10,
        x1: 20,
        y1: 20,
    };
    // in, out through the top, back in, across a corner region, and a pass straight
    // through with both ends outside
    let path = [
        (12, 12),
        (14, 0),
        (16, 14),
        (18, 16),
        (30, 16),
        (40, 40),
        (15, 0),
        (15, 30),
    ];
    assert_eq!(
        f.pieces(&path),
        [
            vec![(12, 12), (12, 10)],
            vec![(15, 10), (16, 14), (18, 16), (20, 16)],
            vec![(15, 10), (15, 20)],
        ]
    );
    assert!(f.pieces(&[(0, 0), (5, 30), (0, 40)]).is_empty());
    assert_eq!(f.pieces(&[(11, 11), (19, 19)]), [vec![(11, 11), (19, 19)]]);
    // the points kept: repeats and points beyond one side between neighbours beyond it go,
    // and the pieces of what is kept are the pieces of the whole
    let path = [
        (12, 12),
        (12, 12),
        (14, 0),
        (16, -5),
        (18, -3),
        (19, 5),
        (19, 15),
        (30, 15),
        (40, 16),
        (50, 50),
    ];
    let kept = wide_line_points(&path, &f);
    assert_eq!(kept, [0, 2, 5, 6, 7, 9]);
    let kept: Vec<Pixel> = kept.iter().map(|&i| path[i]).collect();
    assert_eq!(f.pieces(&kept), f.pieces(&path));
    assert_eq!(
        wide_line_points(&kept, &f),
        (0..kept.len()).collect::<Vec<_>>()
    );
}
