"""ptv.simulate against `ptv simulate` on the small demo scene (deterministic for one thread)."""
import json

import numpy as np
import pytest

import ptv
from conftest import SOURCE, read_csv_table, run_ptv

SCENE = SOURCE / "sample_data" / "scenes" / "demo_small.toml"


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    out = tmp_path_factory.mktemp("simulate") / "run"
    run_ptv("simulate", SCENE, "--max-time-s", "0.4", "-q", "-o", out)
    return ptv.simulate(SCENE, max_time_s=0.4, quiet=True), out


def test_simulate_equals_the_commands_run(both):
    (traj, result), out = both
    stored = ptv.read_h5md(out / "trajectories.h5")
    assert len(traj) == len(stored) > 1000
    for name in ("frame", "particle", "time_s", "x_mm", "y_mm", "r_mm", "vx_instantaneous_mm_s",
                 "vy_instantaneous_mm_s"):
        np.testing.assert_array_equal(traj[name].to_numpy(), stored[name].to_numpy(), err_msg=name)
    lc = read_csv_table(out / "loadcell.csv")
    np.testing.assert_array_equal(result["loadcell_time_s"], lc["time_s"])
    np.testing.assert_array_equal(result["loadcell_mass_g"], lc["mass_g"])
    exits = read_csv_table(out / "exit_counts.csv")
    if len(result["exit_times_s"]):
        np.testing.assert_array_equal(result["exit_times_s"], exits["time_s"])
    summary = json.loads((out / "summary.json").read_text())
    assert result["end_reason"] == summary["end_reason"]
    assert result["frames"] == summary["frames"] and result["steps"] == summary["steps"]
    for key in ("source_kind", "obstacle_shape", "exit_width_mm", "obstacle_height_mm", "seed"):
        assert traj.run.get(key) == stored.run.get(key), key
    assert traj.calibration == stored.calibration


def test_stats_of_a_simulation_equal_the_command_on_its_file(both, tmp_path):
    (traj, _), out = both
    run_ptv("stats", out / "trajectories.h5", "-q", "-o", tmp_path / "stats")
    theirs = json.loads((tmp_path / "stats" / "stats.json").read_text())
    ours = ptv.stats(traj, quiet=True)
    for key in ("n_samples", "phi", "tgx_mm2_s2", "tgy_mm2_s2"):
        assert ours[key] == theirs[key], key


def test_scene_overrides_and_errors():
    with pytest.raises(ptv.ConfigError, match="grains.count"):
        ptv.simulate(SCENE, grains={"count": -5}, quiet=True)
    with pytest.raises(ptv.ConfigError, match="threads"):
        ptv.simulate(SCENE, threads=0, quiet=True)
    with pytest.raises(ptv.Error, match="absent.toml"):
        ptv.simulate(SOURCE / "absent.toml", quiet=True)
