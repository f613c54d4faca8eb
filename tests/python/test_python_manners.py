"""What a Python user meets: stats on mm columns, empty region A, errors in Python's words,
progress through tqdm or logging, Ctrl-C during a long call, render's frame size."""
import logging
import os
import signal
import threading
import time

import numpy as np
import pandas as pd
import pytest

import ptv
import ptv._progress
from conftest import CLIP, SOURCE


@pytest.fixture(scope="module")
def tracks():
    return ptv.track(CLIP / "frames", CLIP / "config.toml", frames="0:9", quiet=True)


def plain(df):
    """The table as a plain DataFrame without attrs (what a pandas merge or a CSV round trip leaves)."""
    out = pd.DataFrame({c: df[c].to_numpy() for c in df.columns})
    assert not out.attrs
    return out


def test_stats_uses_the_mm_columns_when_the_pixels_cannot_be_calibrated(tracks):
    s = ptv.stats(tracks, quiet=True)
    merged = plain(tracks).merge(pd.DataFrame({"particle": tracks.particle.unique()}), on="particle")
    merged.attrs.clear()
    m = ptv.stats(merged, CLIP / "config.toml", quiet=True)
    assert m["phi"] == pytest.approx(s["phi"], rel=1e-12) and m["n_samples"] == s["n_samples"]
    assert m["tgx_mm2_s2"] == pytest.approx(s["tgx_mm2_s2"], rel=1e-9)
    shifted = merged.assign(x_mm=merged.x_mm + 1000.0)  # pixels unchanged: only the mm columns moved
    with pytest.warns(ptv.EmptyRegionWarning):
        assert ptv.stats(shifted, CLIP / "config.toml", quiet=True)["phi"] == 0.0


def test_stats_refuses_mm_columns_that_contradict_the_pixels(tracks):
    bad = tracks.copy()
    bad["x_mm"] = bad["x_mm"] + 1000.0
    with pytest.raises(ptv.InputError, match=r"x_mm contradicts the pixel columns .* at frame 0"):
        ptv.stats(bad, quiet=True)
    nan = tracks.copy()
    nan.loc[nan.index[3], "x_mm"] = np.nan
    with pytest.raises(ptv.InputError, match="x_mm"):
        ptv.stats(nan, quiet=True)


def test_empty_region_a_is_said_with_the_region_and_the_frame(tracks):
    # docs/python.md's trackpy snippet with the paper's calibration: the exit lies below this 416 x 440 clip.
    t = plain(tracks[["frame", "particle", "x", "y"]])
    with pytest.warns(ptv.EmptyRegionWarning, match=r"region A \(x -25\.\.25 mm.*no particle.*416 x 440") as w:
        s = ptv.stats(t, SOURCE / "calibration" / "default.toml", exit_px=(415.5, 872), frame_size=(416, 440),
                      quiet=True)
    assert s["phi"] == 0.0
    assert "rows" in str(w[0].message)


def test_errors_name_keywords_not_flags(tracks, tmp_path):
    out = tmp_path / "exists"
    out.mkdir()
    with pytest.raises(ptv.Error) as e:
        ptv.track(CLIP / "frames", CLIP / "config.toml", frames="0:1", output=out, quiet=True)
    assert "overwrite=True" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(ptv.ConfigError) as e:
        ptv.stats(plain(tracks[["frame", "particle", "x", "y"]]), quiet=True)
    assert "exit_px=(X, Y)" in str(e.value) and "frame_size=" in str(e.value) and "--" not in str(e.value)


@pytest.mark.parametrize("call", [
    lambda p: ptv.track(p, quiet=True),
    lambda p: ptv.stats(p, quiet=True),
    lambda p: ptv.read_h5md(p),
    lambda p: ptv.read_frames(p),
    lambda p: ptv.flowrate(p),
    lambda p: ptv.track(CLIP / "frames", p, quiet=True),
])
def test_a_missing_file_is_a_file_not_found_error(call, tmp_path):
    missing = tmp_path / "no-such.h5"
    with pytest.raises(FileNotFoundError) as e:
        call(missing)
    assert isinstance(e.value, ptv.MissingFileError) and isinstance(e.value, ptv.InputError)
    assert str(e.value).startswith("%s: " % missing) and "no such file" in str(e.value), str(e.value)


def test_progress_goes_to_tqdm_when_importable(monkeypatch):
    bars = []

    class FakeTqdm:
        def __init__(self, total=None, desc=None, unit=None):
            self.total, self.desc, self.n, self.closed = total, desc, 0, False
            bars.append(self)

        def update(self, k):
            self.n += k

        def close(self):
            self.closed = True

    monkeypatch.setattr(ptv._progress, "_tqdm", FakeTqdm)
    ptv.track(CLIP / "frames", CLIP / "config.toml", frames="0:9")
    track_bars = [b for b in bars if b.desc == "track"]
    assert len(track_bars) == 1 and track_bars[0].total == 10 and track_bars[0].n == 10 and track_bars[0].closed


def test_progress_goes_to_logging_without_tqdm(monkeypatch, caplog):
    monkeypatch.setattr(ptv._progress, "_tqdm", None)
    with caplog.at_level(logging.INFO, logger="ptv"):
        ptv.track(CLIP / "frames", CLIP / "config.toml", frames="0:9")
    assert any(r.name == "ptv" and r.getMessage().startswith("track: 10/10 frames") for r in caplog.records)
    caplog.clear()
    with caplog.at_level(logging.INFO, logger="ptv"):
        ptv.track(CLIP / "frames", CLIP / "config.toml", frames="0:9", quiet=True)
    assert not caplog.records


def test_ctrl_c_interrupts_a_long_call_within_a_second(tmp_path):
    clip = ptv.read_frames(CLIP / "frames")
    frames = [np.array(clip[k % len(clip)]) for k in range(600)]  # far more than a second of work
    out = tmp_path / "out"
    sent = []

    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ptv.track(frames, CLIP / "config.toml", output=out, quiet=True)
    stopped = time.monotonic()
    timer.join()
    assert sent, "the call ended before the signal"
    assert stopped - sent[0] < 1.0, "interrupted %.2f s after Ctrl-C" % (stopped - sent[0])
    assert not out.exists() and list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())
    print("interrupt latency %.3f s after %.2f s of work" % (stopped - sent[0], sent[0] - start))


def test_render_takes_the_frame_size_of_the_tracks_calibration(tracks):
    images, frames = ptv.render(tracks[tracks.frame <= 1], quiet=True)
    assert images.shape == (2, 440, 416)
    images, _ = ptv.render(tracks[tracks.frame == 0], frame_size=(100, 80), quiet=True)
    assert images.shape == (1, 80, 100)
    with pytest.raises(ptv.ConfigError, match="frame_size"):
        ptv.render(tracks, frame_size=(100, 80), width=100)
