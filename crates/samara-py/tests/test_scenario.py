"""Scenarios: presets, TOML and dicts, key-path overrides, the typed validation error."""

import copy
import math
import pickle
import subprocess

import pytest

import samara


def test_presets_are_the_command_lines():
    names = list(samara.presets())
    assert names == ["baseline", "reduced", "case1", "case2", "case3", "case4"]
    assert samara.Scenario.preset("reduced").formulation == "reduced"


def test_toml_round_trip_is_exact_for_every_preset():
    for name in samara.presets():
        s = samara.Scenario.preset(name)
        assert samara.Scenario.from_toml(s.to_toml()) == s
        assert samara.Scenario.from_dict(s.to_dict()) == s


def test_a_partial_file_starts_from_its_preset():
    s = samara.Scenario.from_toml('preset = "case2"\n[vehicle]\nmoving_mass_fraction = 0.5\n')
    base = samara.Scenario.preset("case2")
    assert s.to_dict()["vehicle"]["moving_mass_fraction"] == 0.5
    assert s.to_dict()["actuator"] == base.to_dict()["actuator"]
    assert samara.Scenario.from_dict({"preset": "case2", "vehicle": {"moving_mass_fraction": 0.5}}) == s


def test_set_changes_one_key_and_returns_the_scenario():
    s = samara.Scenario.preset("case2")
    assert s.set("actuator.t1_s", 4.0) is s
    assert s.to_dict()["actuator"]["t1_s"] == 4.0
    s.set("environment.wind", [{"kind": "steady", "velocity_m_s": [1.0, 0.0, 0.0]}])
    s.set("environment.wind[0].velocity_m_s", [2.0, 0.5, 0.0])
    assert s.to_dict()["environment"]["wind"][0]["velocity_m_s"] == [2.0, 0.5, 0.0]


def test_an_invalid_value_raises_the_typed_error_and_leaves_the_scenario_unchanged():
    s = samara.Scenario.preset("case1")
    before = s.to_toml()
    with pytest.raises(samara.ValidationError) as info:
        s.set("vehicle.moving_mass_fraction", 0.9)
    e = info.value
    assert isinstance(e, ValueError)
    assert (e.key, e.value) == ("vehicle.moving_mass_fraction", "0.9")
    assert e.allowed.startswith("[0, 0.85)")
    assert s.to_toml() == before


def test_the_message_is_the_command_lines(cli):
    with pytest.raises(samara.ValidationError) as info:
        samara.Scenario.preset("case1").set("vehicle.moving_mass_fraction", 0.9)
    p = subprocess.run(
        [str(cli), "run", "--preset", "case1", "--set", "vehicle.moving_mass_fraction=0.9", "--out", "/dev/null/x"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2
    assert str(info.value) in p.stderr


@pytest.mark.parametrize(
    "key, value, named",
    [
        ("vehicle.mass_gramms", 1.0, "mass_gramms"),
        ("run.duration_s", "long", "run.duration_s"),
        ("integrator.rtol", -1.0, "integrator.rtol"),
        ("run.duration_s", math.nan, "run.duration_s"),
        ("environment.wind[3].velocity_m_s", [1.0, 0.0, 0.0], "environment.wind[3]"),
    ],
)
def test_bad_keys_types_and_values_name_the_key(key, value, named):
    with pytest.raises(samara.ValidationError) as info:
        samara.Scenario.preset("baseline").set(key, value)
    assert named in str(info.value)


def test_unknown_presets_and_bad_toml_are_validation_errors():
    with pytest.raises(samara.ValidationError, match="case2"):
        samara.Scenario.preset("case9")
    with pytest.raises(samara.ValidationError):
        samara.Scenario.from_toml("[vehicle\n")
    with pytest.raises(TypeError):
        samara.Scenario.preset("baseline").set("run.duration_s", object())


def test_numpy_scalars_are_values():
    np = pytest.importorskip("numpy")
    s = samara.Scenario.preset("case2").set("actuator.t1_s", np.float64(4.5))
    s.set("initial.z_m", np.int64(3))
    assert s.to_dict()["actuator"]["t1_s"] == 4.5


def test_scenarios_pickle_and_copy_as_their_text():
    s = samara.Scenario.preset("case3").set("run.duration_s", 2.0)
    assert pickle.loads(pickle.dumps(s)) == s
    c = copy.deepcopy(s)
    c.set("run.duration_s", 3.0)
    assert s.to_dict()["run"]["duration_s"] == 2.0
    assert "case3" in repr(s)


def test_a_file_reads_its_planform_beside_it(tmp_path):
    (tmp_path / "wing.csv").write_text("r_over_R,w_over_b\n0.0,0.5\n1.0,0.5\n")
    (tmp_path / "s.toml").write_text('preset = "case2"\n[aero]\nplanform = "wing.csv"\n')
    s = samara.Scenario.from_file(tmp_path / "s.toml")
    assert s.to_dict()["aero"]["planform"] == {"r_over_radius": [0.0, 1.0], "w_over_b": [0.5, 0.5]}
    with pytest.raises(samara.ValidationError) as info:
        samara.Scenario.from_toml('[aero]\nplanform = "nowhere.csv"\n', base_dir=str(tmp_path))
    assert info.value.key == "aero.planform"
