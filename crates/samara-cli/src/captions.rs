//! The thesis's own captions of the figures `samara reproduce` redraws, verbatim (citation
//! marks included), for the report's figure index.

/// `(figure number, caption)` as printed in the thesis.
const CAPTIONS: &[(&str, &str)] = &[
    ("3-5", "Normalized samara width data [1]."),
    ("4-1", "Model comparison with reduced order model [1] [2] [3] and Norberg experimental results [36]: (a) coning angle over time; (b) coning angle rate of change over time; (c) rate of revolution over time; (d) vertical velocity over time."),
    ("4-2", "Baseline case trajectory: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-3", "Baseline case inertial kinematics over time: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-4", "Baseline case rotational kinematics over time: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-5", "Temporal analysis of baseline case precession cycle: (a) number of precession cycles over time; (b) trajectory speed over time; (c) distance between precession cycles over time."),
    ("4-6", "Baseline case trajectory with varying of size of moving mass: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-7", "Baseline case inertial kinematics over time with varying of size of moving mass: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-8", "Baseline case rotational kinematics over time with varying of size of moving mass: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-9", "Functions used to modulate the moving mass along rail: (a) Cases 1; Simple Sinusoidal; (b) Case 2: Optimal Positional Displacement; (c) Two-Step Mass Shift; (d) Sinusoidal Resonance with Samara Rotation."),
    ("4-10", "Case 1 trajectory with varying of size of moving mass: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-11", "Case 1 inertial kinematics over time with varying size of moving mass: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-12", "Case 1 rotational kinematics over time with varying of size of moving mass: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-13", "Case 1 trajectory with varying of moving mass trigger time about samara autorotation revolution: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-14", "Case 1 inertial kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-15", "Case 1 rotational kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-16", "Case 1 trajectory with varying of moving mass trigger time about the precession cycle: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-17", "Case 1 inertial kinematics over time with varying of moving mass trigger time about the precession cycle: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-18", "Case 1 rotational kinematics over time with varying of moving mass trigger time about the precession cycle: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-19", "Case 2 trajectory with varying of size of moving mass: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-20", "Case 2 inertial kinematics over time with varying of size of moving mass: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-21", "Case 2 rotational kinematics over time with varying of size of moving mass: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-22", "Case 2 trajectory with varying of moving mass trigger time about samara autorotation revolution: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-23", "Case 2 inertial kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-24", "Case 2 rotational kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-25", "Case 2 trajectory with varying of moving mass trigger time about the precession cycle: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-26", "Case 2 inertial kinematics over time with varying of moving mass trigger time about the precession cycle: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-27", "Case 2 rotational kinematics over time with varying of moving mass trigger time about the precession cycle: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-28", "Case 3 trajectory with varying of size of moving mass: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-29", "Case 3 inertial kinematics over time with varying of size of moving mass: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-30", "Case 3 rotational kinematics over time with varying of size of moving mass: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-31", "Case 3 trajectory with varying of moving mass trigger time about samara autorotation revolution: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-32", "Case 3 inertial kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-33", "Case 3 rotational kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-34", "Case 3 trajectory with varying of moving mass trigger time about the precession cycle: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-35", "Case 3 inertial kinematics over time with varying of moving mass trigger time about the precession cycle: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-36", "Case 3 rotational kinematics over time with varying of moving mass trigger time about the precession cycle: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-37", "Case 4 trajectory with varying of size of moving mass: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-38", "Case 4 inertial kinematics over time with varying of size of moving mass: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-39", "Case 4 rotational kinematics over time with varying of size of moving mass: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-40", "Case 4 trajectory with varying of moving mass trigger time about samara autorotation revolution: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-41", "Case 4 inertial kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-42", "Case 4 rotational kinematics over time with varying of moving mass trigger time about samara autorotation revolution: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("4-43", "Case 4 trajectory with varying of moving mass trigger time about the precession cycle: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("4-44", "Case 4 inertial kinematics over time with varying of moving mass trigger time about the precession cycle: (a) x position; (b) y position; (c) z position; (d) x velocity component; (e) y velocity component; (f) z velocity component."),
    ("4-45", "Case 4 rotational kinematics over time with varying of moving mass trigger time about the precession cycle: (a) coning angle; (b) autorotational revolutions; (c) roll angle; (d) coning angle rate; (e) rotation frequency; (f) roll rate."),
    ("5-1", "Case 2 trajectory with moving mass in extended position for 6x longer duration: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
    ("5-2", "Example programmed time function that navigates samara vehicle through a series of obstacles: (a) 3-dimensional view; (b) overhead view of lateral displacement."),
];

/// The thesis's caption of figure `number` ("4-2"), if samara redraws one by that number.
pub fn thesis_caption(number: &str) -> Option<&'static str> {
    CAPTIONS.iter().find(|(n, _)| *n == number).map(|(_, c)| *c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_redrawn_thesis_figure_has_its_caption() {
        // Figures 3-5, 4-1 to 4-45, 5-1 and 5-2, each once
        let mut wanted = vec!["3-5".to_string(), "5-1".into(), "5-2".into()];
        wanted.extend((1..=45).map(|k| format!("4-{k}")));
        for n in &wanted {
            let c = thesis_caption(n).unwrap_or_else(|| panic!("no caption for {n}"));
            assert!(c.len() > 20, "{n}: {c}");
        }
        assert_eq!(CAPTIONS.len(), wanted.len());
        assert!(thesis_caption("4-2")
            .unwrap()
            .starts_with("Baseline case trajectory"));
        assert_eq!(thesis_caption("4-46"), None);
    }
}
