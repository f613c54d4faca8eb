"""The notebook-style example of docs/python.md, run as written, checked against `ptv analyze`."""
import json
import os
import re

import numpy as np

from conftest import CLIP, SOURCE, run_ptv


def example_code(k=0):
    text = (SOURCE / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) > k, "docs/python.md has no python block %d" % k
    return blocks[k]


def run_block(k, tmp_path):
    (tmp_path / "sample_data").symlink_to(SOURCE / "sample_data")
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        ns = {}
        exec(compile(example_code(k), "docs/python.md", "exec"), ns)
    finally:
        os.chdir(here)
    return ns


def test_trackpy_tutorial_flow_runs_and_agrees_with_track(tmp_path, capsys):
    ns = run_block(1, tmp_path)
    assert "tracks," in capsys.readouterr().out
    f, t, t1, s = ns["f"], ns["t"], ns["t1"], ns["s"]
    assert sorted(f.frame.unique()) == list(range(20))
    assert (t1.groupby("particle").size() >= 10).all() and len(t1) <= len(t)
    # batch found what the chain's own detection finds frame by frame (same detector, same settings).
    chain = ns["ptv"].track(SOURCE / "sample_data/clip/frames", SOURCE / "sample_data/clip/config.toml",
                            frames="0:19", quiet=True)
    per_frame = f.groupby("frame").size()
    assert abs(per_frame.mean() - chain.groupby("frame").size().mean()) <= 0.1 * per_frame.mean()
    assert 0.0 < s["phi"] < 1.0 and s["n_samples"] > 0
    # The MSD part: the drift removed (none left), one column per long track, lags from 1 / fps.
    ptv, tm, im, em = ns["ptv"], ns["tm"], ns["im"], ns["em"]
    assert np.abs(ptv.compute_drift(tm).to_numpy()).max() < 1e-9
    assert set(im.columns) <= set(t1.particle) and len(im.columns) > 0.9 * t1.particle.nunique()
    assert abs(em.index[0] - 1 / 500) < 1e-12 and (em.msd > 0).all()
    assert (em.n_tracks <= t1.particle.nunique()).all() and (em.msd_stderr > 0).all()


def test_docs_example_runs_and_agrees_with_the_command(tmp_path, capsys):
    (tmp_path / "sample_data").symlink_to(SOURCE / "sample_data")
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        ns = {}
        exec(compile(example_code(), "docs/python.md", "exec"), ns)
    finally:
        os.chdir(here)
    out = capsys.readouterr().out
    assert "track points" in out and "Tgx = " in out
    try:
        import matplotlib  # noqa: F401
        assert (tmp_path / "pdf_vx.png").stat().st_size > 0
    except ImportError:
        assert "matplotlib is not installed" in out

    # The command's main job on the same clip gives the same numbers.
    run_ptv("analyze", CLIP / "frames", "--config", CLIP / "config.toml", "-q", "-o", tmp_path / "cli")
    theirs = json.loads((tmp_path / "cli" / "stats" / "stats.json").read_text())
    s = ns["s"]
    for key in ("phi", "phi_stderr", "tgx_mm2_s2", "tgx_stderr_mm2_s2", "n_samples"):
        assert s[key] == theirs[key], key
    np.testing.assert_array_equal(s["pdf_vx"]["density"], theirs["pdf_vx"]["density"])
    assert len(ns["tracks"]) == sum(1 for _ in open(tmp_path / "cli" / "tracks.csv")) - 1
