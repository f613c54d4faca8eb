"""ptv.flowrate against `ptv flowrate`; ptv.render against the committed sample clip."""
import json

import numpy as np
import pandas as pd
import pytest

import ptv
from conftest import CLIP, SOURCE, read_png_grey, run_ptv

SERIES = SOURCE / "sample_data" / "loadcell" / "series.csv"
SYNTHETIC = SOURCE / "sample_data" / "loadcell" / "synthetic.toml"


@pytest.fixture(scope="module")
def cli_flowrate(tmp_path_factory):
    out = tmp_path_factory.mktemp("flow") / "flowrate"
    run_ptv("flowrate", SERIES, "--config", SYNTHETIC, "-o", out)
    return json.loads((out / "flowrate.json").read_text())


def test_flowrate_of_a_file_equals_the_commands(cli_flowrate):
    ours = ptv.flowrate(SERIES, SYNTHETIC)
    assert ours == cli_flowrate
    assert ours["q_g_s"] > 0 and ours["q_g_s_stderr"] > 0


def test_flowrate_of_a_frame_and_of_arrays(cli_flowrate):
    df = pd.read_csv(SERIES, float_precision="round_trip")
    ours = ptv.flowrate(df, SYNTHETIC)
    for key in ("q_g_s", "q_g_s_stderr", "q_grains_s", "window_start_s", "window_end_s", "clogged"):
        assert ours[key] == cli_flowrate[key], key
    arrays = ptv.flowrate((df.time_s.to_numpy(), df.mass_g.to_numpy()), SYNTHETIC)
    assert arrays["q_g_s"] == cli_flowrate["q_g_s"]
    with pytest.raises(ptv.InputError, match="missing column 'weight'"):
        ptv.flowrate(df, mass_column="weight")
    with pytest.raises(ptv.ConfigError, match="unknown key"):
        ptv.flowrate(df, {"flow": {"state_windw_s": 1.0}})


def test_render_reproduces_the_committed_clip():
    # The clip was made with ptv render --scene flow ... --noise 0.01 --blur-px 0.5 --seed 1
    # (sample_data/clip/README.md); rendering its truth again gives the same pixels.
    meta = json.loads((CLIP / "render.json").read_text())
    truth = pd.read_csv(CLIP / "truth.csv")
    a = meta["appearance"]
    images, frames = ptv.render(truth[truth.frame <= 1], width=meta["width"], height=meta["height"],
                                noise=a["noise_sigma"], blur=a["blur_sigma_px"], seed=meta["noise_seed"], quiet=True)
    assert images.shape == (2, 440, 416) and images.dtype == np.uint8
    assert frames.tolist() == [0, 1]
    for k in range(2):
        expected = read_png_grey(CLIP / "frames" / ("frame_%06d.png" % k))
        np.testing.assert_array_equal(images[k], expected)
    assert images.flags.owndata or images.base is None or images.base.flags.owndata


def test_render_then_detect_finds_the_rendered_disks():
    truth = pd.DataFrame({"frame": [4, 4], "particle": [0, 1], "x": [50.25, 120.5], "y": [60.75, 90.0],
                          "r": [12.2, 12.2]})
    images, frames = ptv.render(truth, width=200, height=150, quiet=True)
    assert frames.tolist() == [4]
    d = ptv.detect(images[0]).sort_values("x").reset_index(drop=True)
    assert len(d) == 2
    np.testing.assert_allclose(d[["x", "y"]].to_numpy(), truth[["x", "y"]].to_numpy(), atol=0.05)
    with pytest.raises(ptv.ConfigError, match="lighting"):
        ptv.render(truth, lighting="sunny")


def test_render_pointlight_shades_spheres_as_ptv_render():
    # One sphere under the light (above the frame centre): bright where it faces
    # the light, its outermost pixels near the dark background (docs/synth.md).
    truth = pd.DataFrame({"frame": [0], "particle": [0], "x": [50.0], "y": [40.0], "r": [12.0]})
    images, _ = ptv.render(truth, width=101, height=81, lighting="pointlight", bit_depth=16, quiet=True)
    img = images[0] / 65535.0
    assert img[40, 50] > 0.9
    assert abs(img[40, 38] - 0.1) < 0.03 and abs(img[40, 62] - 0.1) < 0.03
    assert abs(img[5, 5] - 0.1) < 1e-4
