//! What `samara run` says on the terminal when a flight ends: how and when it ended, where it
//! landed, its descent, rotation and coning, and its miss when guided, read from the run's
//! `summary.json` document (degrees and revolutions at this edge only, labelled).

use serde_json::Value;

/// The lines that say what happened in the flight whose `summary.json` is `summary`: the
/// first names the run, how it ended and the work done; the others give what was measured
/// (each only where the flight has it).
pub fn what_happened(name: &str, summary: &Value, samples: u64, folder: &str) -> Vec<String> {
    let num = |k: &str| summary.get(k).and_then(Value::as_f64);
    let text = |k: &str| summary.get(k).and_then(Value::as_str);
    let t_final = num("t_final_s").unwrap_or(f64::NAN);
    let ended = match (text("termination"), text("event")) {
        (Some("event"), Some(event)) => format!("event `{event}`"),
        (Some("failed"), _) => format!(
            "failed: {}",
            text("error").unwrap_or("the integration could not go on")
        ),
        (Some("end-time"), _) => "end of run.duration_s".to_string(),
        (Some(other), _) => other.to_string(),
        (None, _) => "unknown".to_string(),
    };
    let mut lines = vec![format!(
        "{name}: ended at t = {t_final:.4} s ({ended}); {samples} samples, {} RHS evaluations, \
         {:.1} ms; wrote {folder}",
        num("rhs_evaluations").unwrap_or(f64::NAN),
        1e3 * num("wall_time_s").unwrap_or(f64::NAN),
    )];
    if let (Some(x), Some(y), Some(t)) = (num("impact_x_m"), num("impact_y_m"), num("impact_t_s")) {
        let speed = num("impact_speed_m_s")
            .map(|v| format!(" at {v:.3} m/s"))
            .unwrap_or_default();
        lines.push(format!(
            "  landed at (x, y) = ({x:.3}, {y:.3}) m, t = {t:.3} s{speed}"
        ));
    }
    let mut flight = Vec::new();
    if let Some(v) = num("descent_rate_m_s") {
        flight.push(format!("descent {v:.3} m/s"));
    }
    if let Some(v) = num("mean_rotation_rate_rev_s") {
        flight.push(format!("rotation {v:.2} rev/s"));
    }
    if let Some(v) = num("mean_coning_angle_deg") {
        flight.push(format!("coning {v:.1} deg"));
    }
    if !flight.is_empty() {
        lines.push(format!("  {}", flight.join(", ")));
    }
    if let Some(m) = num("miss_distance_m") {
        lines.push(format!("  miss {m:.3} m from the controller's target"));
    }
    for note in summary
        .get("notes")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
    {
        lines.push(format!("  note: {note}"));
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_landed_guided_flight_says_where_and_how_far_from_its_target() {
        let s = json!({
            "termination": "event", "event": "ground", "t_final_s": 37.42,
            "impact_x_m": 3.0021, "impact_y_m": -2.0022, "impact_t_s": 37.42,
            "impact_speed_m_s": 0.827, "mean_rotation_rate_rev_s": 12.606,
            "mean_coning_angle_deg": 14.04, "descent_rate_m_s": 0.798,
            "miss_distance_m": 0.00305, "rhs_evaluations": 325491, "wall_time_s": 0.605,
        });
        let lines = what_happened("guided", &s, 0, "out/guided");
        assert_eq!(
            lines[0],
            "guided: ended at t = 37.4200 s (event `ground`); 0 samples, 325491 RHS \
             evaluations, 605.0 ms; wrote out/guided"
        );
        assert_eq!(
            lines[1],
            "  landed at (x, y) = (3.002, -2.002) m, t = 37.420 s at 0.827 m/s"
        );
        assert_eq!(
            lines[2],
            "  descent 0.798 m/s, rotation 12.61 rev/s, coning 14.0 deg"
        );
        assert_eq!(lines[3], "  miss 0.003 m from the controller's target");
        assert_eq!(lines.len(), 4);
        let mut noted = s.clone();
        noted["notes"] = json!(["mpc: no plan"]);
        assert_eq!(
            what_happened("guided", &noted, 0, "out/guided")[4],
            "  note: mpc: no plan"
        );
    }

    #[test]
    fn a_flight_that_failed_says_why_and_one_still_airborne_has_no_landing() {
        let s = json!({
            "termination": "failed", "error": "the coning angle passed run.max_coning_deg",
            "t_final_s": 0.648, "rhs_evaluations": 1000, "wall_time_s": 0.001,
        });
        let lines = what_happened("case2", &s, 65, "out/case2");
        assert!(lines[0].contains("failed: the coning angle passed run.max_coning_deg"));
        assert_eq!(lines.len(), 1, "{lines:?}");
        let s = json!({"termination": "end-time", "t_final_s": 2.0, "descent_rate_m_s": 0.81});
        let lines = what_happened("case2", &s, 201, "out/case2");
        assert!(lines[0].contains("(end of run.duration_s)"), "{lines:?}");
        assert_eq!(lines[1], "  descent 0.810 m/s");
    }
}
