"""ptv.detect on images drawn here with numpy, the error types and messages, copies."""
import numpy as np
import pandas as pd
import pytest

import ptv
from conftest import CLIP, cli_error


def disks_image(centres, r, shape=(120, 160), dark=30, bright=220, sub=8):
    """Dark disks on a bright background, each pixel the disk's area fraction
    (counted on sub x sub points); pixel (row i, col j) has its centre at x = j, y = i."""
    h, w = shape
    offsets = (np.arange(sub) + 0.5) / sub - 0.5
    yy, xx = np.mgrid[0:h, 0:w].astype(float)
    cover = np.zeros(shape)
    for oy in offsets:
        for ox in offsets:
            inside = np.zeros(shape, dtype=bool)
            for cx, cy in centres:
                inside |= (xx + ox - cx) ** 2 + (yy + oy - cy) ** 2 <= r * r
            cover += inside
    cover /= sub * sub
    return np.round(bright + (dark - bright) * cover).astype(np.uint8)


def test_detect_finds_the_disks_drawn_here():
    truth = [(40.3, 35.7), (95.6, 60.2), (130.1, 90.9)]
    image = disks_image(truth, 12.2)
    d = ptv.detect(image, radius_px=(10, 14))
    assert list(d.columns) == ["frame", "x", "y", "r", "quality"]
    assert len(d) == 3
    d = d.sort_values("x").reset_index(drop=True)
    for k, (x, y) in enumerate(truth):
        assert abs(d.x[k] - x) < 0.1 and abs(d.y[k] - y) < 0.1, (d.iloc[k], x, y)
        assert abs(d.r[k] - 12.2) < 0.3
    assert (d.quality > 0.5).all() and (d.quality <= 1).all()


def test_detect_options_config_and_detect_keys():
    image = disks_image([(60.0, 60.0)], 12.2)
    # the default calibration: 6.35 mm at 0.26 mm/px -> r = 12.2 px (+-15%)
    assert len(ptv.detect(image)) == 1
    # a bead diameter that puts the search range far from the disks: nothing
    assert len(ptv.detect(image, diameter_mm=3.0)) == 0
    # the same through a config dict, and a [detect] key as a keyword
    assert len(ptv.detect(image, {"particles": {"diameter_mm": 3.0}})) == 0
    assert len(ptv.detect(image, min_quality=0.3, hough_param2=15, frame=7).frame.unique()) == 1
    assert ptv.detect(image, frame=7).frame[0] == 7
    # uint16 frames too
    assert len(ptv.detect(image.astype(np.uint16) * 257)) == 1
    # a non-contiguous view is read correctly (copied in)
    big = np.full((240, 320), 220, dtype=np.uint8)
    big[::2, ::2] = image
    assert len(ptv.detect(big[::2, ::2])) == 1


def test_errors_are_ptv_exceptions_with_the_command_messages(tmp_path):
    image = disks_image([(60.0, 60.0)], 12.2)
    assert issubclass(ptv.InputError, ptv.Error) and issubclass(ptv.InputError, ValueError)
    assert issubclass(ptv.ConfigError, ptv.Error) and issubclass(ptv.ConfigError, ValueError)
    assert issubclass(ptv.Error, RuntimeError)
    # Floats are scaled (tests/python/test_trackpy_shapes.py); what no scaling makes an image is refused.
    with pytest.raises(ptv.InputError, match="complex128 cannot be images"):
        ptv.detect(image.astype(np.complex128))
    with pytest.raises(ptv.InputError, match=r"shape \(120, 160, 3\)"):
        ptv.detect(np.dstack([image] * 3))
    with pytest.raises(ptv.ConfigError, match="unknown key 'detect.hough_parm2'"):
        ptv.detect(image, hough_parm2=15)
    with pytest.raises(ptv.ConfigError, match="radius_px"):
        ptv.detect(image, radius_px=(10,))
    # the same message as the command for the same mistake
    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nfps = -500\n")
    with pytest.raises(ptv.ConfigError) as e:
        ptv.track(CLIP / "frames", bad, frames="0:1", quiet=True)
    assert str(e.value) == cli_error("track", CLIP / "frames", "--config", bad, "--frames", "0:1", "-q",
                                     "-o", tmp_path / "never")
    assert not (tmp_path / "never").exists()
    missing = tmp_path / "absent"
    with pytest.raises(ptv.InputError) as e:
        ptv.track(missing, quiet=True)
    assert str(e.value) == cli_error("track", missing, "-q", "-o", tmp_path / "never")
    with pytest.raises(ptv.ConfigError, match="config"):
        ptv.track(CLIP / "frames", {"camera": {"fps": object()}})


def test_returned_arrays_are_owned_copies():
    image = disks_image([(60.0, 60.0)], 12.2)
    out = ptv._ptv.detect(image, None, {}, {})
    for name in ("x", "y", "r", "quality", "frame"):
        assert out[name].flags.owndata and out[name].flags.writeable, name
    d1 = ptv.detect(image)
    d1.loc[0, "x"] = -1.0
    image[:] = 0  # the input may change after the call: the results are not views of it
    d2 = ptv.detect(disks_image([(60.0, 60.0)], 12.2))
    assert d2.x[0] != -1.0


def test_tracks_frame_keeps_its_class_and_attrs():
    t = ptv.Tracks({"frame": [0, 1], "particle": [3, 3], "x": [1.0, 2.0], "y": [3.0, 4.0]})
    t.attrs["calibration"] = {"mm_per_px": 0.26}
    sub = t[t.frame > 0]
    assert isinstance(sub, ptv.Tracks)
    assert sub.calibration == {"mm_per_px": 0.26}
    assert isinstance(t, pd.DataFrame)
