//! Tick labels: compact numbers, log10 axes and whole decades.

/// A compact tick label: at most four significant figures, no trailing zeros.
pub(super) fn tick(v: &f64) -> String {
    if *v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    // a tick a rounding error below zero
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// A tick label on a log10 axis: the value 10^v.
pub(super) fn log_tick(v: &f64) -> String {
    let x = 10f64.powf(*v);
    if (-2.0..=3.0).contains(v) {
        tick(&x)
    } else {
        format!("{x:.0e}")
    }
}

/// A tick label on a log10 axis that spans whole decades: 10^v at a whole v, nothing between
/// (a half-decade tick would read 0.3162).
pub(super) fn decade_tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        log_tick(&v.round())
    } else {
        String::new()
    }
}

/// Whole decades inside the log10 range [y0, y1] (as counted on the axis: 10^-2 to 10^0 is 3).
pub(super) fn whole_decades(y0: f64, y1: f64) -> f64 {
    y1.floor() - y0.ceil() + 1.0
}
