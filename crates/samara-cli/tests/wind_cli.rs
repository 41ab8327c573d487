//! Wind through the command line: bad input exits 2 naming the key; a wind table file is read.

mod common;
use common::{samara, scratch};

#[test]
fn bad_wind_input_exits_2_naming_the_key() {
    let dir = scratch("windcli");
    let out = dir.to_str().unwrap();
    for (wind, key) in [
        (
            r#"environment.wind=[{kind="log-law", velocity_ref_m_s=[3.0, 0.0], roughness_length_m=-0.1}]"#,
            "environment.wind[0].roughness_length_m",
        ),
        (
            r#"environment.wind=[{kind="turbulence", severity="violent"}]"#,
            "environment.wind[0]",
        ),
        // bad turbulence input fails before flying: an absurd mode count (a billion modes
        // would need hundreds of GB), a negative scale height, a NaN eddy size
        (
            r#"environment.wind=[{kind="turbulence", wind_20ft_m_s=3.0, modes=1000000000}]"#,
            "environment.wind[0].modes",
        ),
        (
            r#"environment.wind=[{kind="turbulence", severity="light", reference_height_m=-10.0}]"#,
            "environment.wind[0].reference_height_m",
        ),
        (
            r#"environment.wind=[{kind="turbulence", wind_20ft_m_s=3.0, smallest_eddy_m=nan}]"#,
            "environment.wind[0].smallest_eddy_m",
        ),
        (
            r#"environment.wind=[{kind="turbulence", wind_20ft_m_s=-3.0}]"#,
            "environment.wind[0].wind_20ft_m_s",
        ),
        (
            r#"environment.wind=[{kind="table", at=[0.0, 1.0], velocity_m_s=[[1.0, 0.0, 0.0]]}]"#,
            "environment.wind[0].at",
        ),
        (
            r#"environment.wind=[{kind="steady", velocity_m_s=[nan, 0.0, 0.0]}]"#,
            "environment.wind[0].velocity_m_s[0]",
        ),
    ] {
        let (code, err) = samara(&["run", "--preset", "baseline", "--set", wind, "--out", out]);
        assert_eq!(code, 2, "{wind}: {err}");
        assert!(err.contains(key), "{wind}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
