"""The notebook-style example of docs/python.md, run as written, checked against `ptv analyze`."""
import json
import os
import re

import numpy as np

from conftest import CLIP, SOURCE, run_ptv


def example_code():
    text = (SOURCE / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has no python block"
    return blocks[0]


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
