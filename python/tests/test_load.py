"""gyro_rig.load: a finished run read back from its directory gives its summary and its samples,
bit for bit what the run gave in memory, with the columns' units and a DataFrame, for the
directional gyro and the gyro-compass; a run named by its scenario's name under a history root;
no such run, or a run without samples, is a ScenarioError naming it. What it costs: two runs of
20 simulated seconds, under a second of CPU."""


import numpy as np
import pytest

import gyro_rig as g

CASES = {
    "directional gyro": ("integral", {"sim.duration_s": 20, "sim.settle_s": 5}),
    "gyrocompass": ("gyrocompass-settle-45N", {"sim.duration_s": 20, "sim.settle_s": 10, "sim.record_hz": 5}),
}


@pytest.mark.parametrize("case", CASES)
def test_a_loaded_run_is_the_run_to_the_last_bit(case, tmp_path):
    name, sets = CASES[case]
    s = g.Scenario.builtin(name).set(sets)
    run = g.run(s, out=tmp_path, plots=False)
    loaded = g.load(tmp_path)
    assert loaded.summary == run.summary
    assert list(loaded.samples) == list(run.samples)
    for k, a in run.samples.items():
        b = loaded.samples[k]
        assert b.shape == a.shape and b.dtype == np.float64, k
        # Bit for bit: NaN (the gyro's velocity estimate without an integrator) included.
        assert np.array_equal(a.view(np.int64), b.view(np.int64)), k
    assert loaded.units["t_s"] == "s" and all(loaded.units.values()), loaded.units
    pd = pytest.importorskip("pandas")
    assert isinstance(loaded.table, pd.DataFrame)
    assert list(loaded.table.columns) == list(loaded.units)
    assert len(loaded.table) == len(run.samples["t_s"])
    # By its summary file too.
    assert g.load(tmp_path / f"{s.name}.json").summary == run.summary


def test_the_gyros_vectors_have_their_columns_and_units(tmp_path):
    name, sets = CASES["directional gyro"]
    run = g.run(g.Scenario.builtin(name).set(sets), out=tmp_path, plots=False)
    loaded = g.load(tmp_path)
    assert loaded.units["deck_q[0]"] == "m" and loaded.units["deck_q[3]"] == "rad"
    assert loaded.units["h_level.z"] == "1" and loaded.units["integral_rad_s"] == "rad.s"
    assert np.array_equal(loaded.table["deck_q[4]"].to_numpy(), run.samples["deck_q"][:, 4])


def test_a_run_of_the_history_by_name_and_bad_input(tmp_path):
    name, sets = CASES["gyrocompass"]
    s = g.Scenario.builtin(name).set(sets)
    run_dir = tmp_path / s.name / "20260101T000000.000Z-x"
    g.run(s, out=run_dir, plots=False)
    (tmp_path / s.name / "latest").symlink_to(run_dir.name)
    assert g.load(s.name, runs_dir=tmp_path).summary["instrument"] == "gyrocompass"
    with pytest.raises(g.ScenarioError, match="no-such-run"):
        g.load("no-such-run", runs_dir=tmp_path)
    (run_dir / f"{s.name}.samples.arrow").unlink()
    with pytest.raises(g.ScenarioError, match="keeps no samples"):
        g.load(run_dir)
