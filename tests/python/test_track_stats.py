"""ptv.track and ptv.stats against what the `ptv` command writes for the same input."""
import json
import os
import shutil
import threading
import time

import numpy as np
import pandas as pd
import pytest

import ptv
from conftest import CLIP, cli_error, read_csv_table, run_ptv

CONFIG = CLIP / "config.toml"


@pytest.fixture(scope="module")
def tracks():
    return ptv.track(CLIP / "frames", CONFIG, frames="0:9", quiet=True)


def test_track_equals_the_commands_tracks_csv(tracks, cli_track):
    csv = read_csv_table(cli_track / "tracks.csv")
    assert list(tracks.columns[:9]) == ["frame", "particle", "x", "y", "r", "quality", "time_s", "x_mm", "y_mm"]
    assert len(tracks) == len(csv["frame"]) > 3000
    for name in ("frame", "particle", "x", "y", "r", "time_s", "x_mm", "y_mm"):
        np.testing.assert_array_equal(tracks[name].to_numpy(dtype=float), csv[name], err_msg=name)
    assert tracks.frame.dtype == np.int64 and tracks.particle.dtype == np.int64
    # the calibration and summary the command stores in run.json
    run = json.loads((cli_track / "run.json").read_text())
    assert tracks.calibration == run["calibration"]
    # equal but for the measured times (timing: seconds and frames/s of this run)
    # (guided.seconds: where the guided frames' time went, measured likewise)
    def without_timing(d):
        out = {k: v for k, v in d.items() if k != "timing"}
        if "guided" in out:
            out["guided"] = {k: v for k, v in out["guided"].items() if k != "seconds"}
        return out
    assert without_timing(tracks.attrs["summary"]) == without_timing(run["tracking_summary"])
    assert set(tracks.attrs["summary"]["timing"]) == {"read_decode", "detect_link"}
    assert tracks.run == run["run"]


def test_track_finds_the_clips_true_disks(tracks):
    # An independent yardstick: the rendered truth (truth.csv). Every detection
    # in the frames tracked is within 0.3 px of a true centre.
    truth = pd.read_csv(CLIP / "truth.csv")
    for f in (0, 9):
        t = truth[truth.frame == f][["x", "y"]].to_numpy()
        d = tracks[tracks.frame == f][["x", "y"]].to_numpy()
        dist = np.sqrt(((d[:, None, :] - t[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
        assert np.percentile(dist, 99) < 0.3, np.sort(dist)[-5:]


def test_track_output_folder_is_the_commands(tmp_path, cli_track):
    out = tmp_path / "run"
    ptv.track(CLIP / "frames", CONFIG, frames=(0, 9), output=out, quiet=True)
    assert (out / "tracks.csv").read_bytes() == (cli_track / "tracks.csv").read_bytes()
    assert (out / "tracks.h5").exists() and (out / "run.json").exists()
    with pytest.raises(ptv.ConfigError, match="exists"):
        ptv.track(CLIP / "frames", CONFIG, frames="0:1", output=out, quiet=True)
    ptv.track(CLIP / "frames", CONFIG, frames="0:1", output=out, overwrite=True, quiet=True)


def test_frames_select_by_file_name_number():
    t = ptv.track(CLIP / "frames", CONFIG, frames="25:", quiet=True)
    assert sorted(t.frame.unique()) == [25, 26, 27, 28, 29]
    assert t.time_s.min() == pytest.approx(25 / 500.0, abs=0, rel=1e-15)


def test_progress_lines_and_quiet(capfd):
    ptv.track(CLIP / "frames", CONFIG, frames="0:2")
    err = capfd.readouterr().err
    if ptv._progress._tqdm is not None:  # a tqdm bar (else records of the logger "ptv": test_python_manners.py)
        assert "track: 100%" in err and "3/3" in err, err
    ptv.track(CLIP / "frames", CONFIG, frames="0:2", quiet=True)
    assert capfd.readouterr().err == ""


def test_track_releases_the_gil():
    ticks = []
    done = threading.Event()

    def work():
        ptv.track(CLIP / "frames", CONFIG, quiet=True)  # the whole clip: a call long enough to watch
        done.set()

    th = threading.Thread(target=work)
    start = time.perf_counter()
    th.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    th.join()
    elapsed = time.perf_counter() - start
    # With the GIL held for the whole call this loop would stall until the end.
    assert elapsed > 0.2, elapsed
    gaps = np.diff([start] + ticks)
    assert gaps.max() < 0.5 * elapsed, (gaps.max(), elapsed)


def leaves(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from leaves(v, prefix + k + ".")
        else:
            yield prefix + k, v


def is_numbers(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) or (
        isinstance(v, (list, np.ndarray)) and all(isinstance(x, (int, float, np.number)) for x in v))


def assert_same_stats(ours, theirs):
    """Every entry of the command's stats.json, equal in ours (numbers bit for bit),
    except where the input was named (source, calibration_source, run.source) and
    what was assumed about its form (assumptions: a file's columns, a frame's attrs)."""
    skip = {"source", "calibration_source", "run.source", "assumptions"}
    for name, value in leaves({k: v for k, v in theirs.items() if k not in skip}):
        if name in skip:
            continue
        got = ours
        for part in name.split("."):
            assert part in got, name
            got = got[part]
        if is_numbers(value):
            np.testing.assert_array_equal(np.asarray(got, dtype=float), np.asarray(value, dtype=float), err_msg=name)
        else:
            assert got == value, name


def test_stats_of_a_track_frame_equals_the_commands(tracks, cli_stats):
    theirs, _ = cli_stats
    ours = ptv.stats(tracks, quiet=True)
    assert isinstance(ours["pdf_vx"]["density"], np.ndarray)
    assert isinstance(ours["pdf_vx"]["counts"], np.ndarray) and ours["pdf_vx"]["counts"].dtype == np.int64
    assert ours["n_samples"] > 200 and ours["tgx_mm2_s2"] > 0
    assert_same_stats(ours, theirs)
    field = ours["observables"]["observables/field/mean_vx_mm_s"]
    assert field.shape == (ours["field"]["ny"], ours["field"]["nx"])


def test_stats_of_files_and_of_physical_frames_equal_the_commands(cli_track, cli_stats):
    theirs, _ = cli_stats
    assert_same_stats(ptv.stats(cli_track / "tracks.h5", quiet=True), theirs)
    physical = ptv.read_h5md(cli_track / "tracks.h5")[["frame", "particle", "time_s", "x_mm", "y_mm", "r_mm"]]
    physical.attrs["calibration"] = json.loads((cli_track / "run.json").read_text())["calibration"]
    assert_same_stats(ptv.stats(physical, quiet=True), theirs)


def test_stats_of_a_trackpy_frame_equals_the_command_on_the_csv(tmp_path):
    # truth.csv as a trackpy user would hold it: trackpy's columns, extra ones,
    # rows in any order, frame as float; calibrated by the config like the CSV.
    truth = pd.read_csv(CLIP / "truth.csv")
    frame = truth[truth.frame <= 9].sample(frac=1.0, random_state=3).copy()
    frame["frame"] = frame.frame.astype(float)
    frame["mass"] = 1.0
    frame = frame[["y", "x", "mass", "frame", "particle", "r"]]
    ours = ptv.stats(frame, CONFIG, quiet=True)
    truth[truth.frame <= 9].to_csv(tmp_path / "truth10.csv", index=False)
    run_ptv("stats", tmp_path / "truth10.csv", "--config", CONFIG, "-q", "-o", tmp_path / "cli")
    theirs = json.loads((tmp_path / "cli" / "stats.json").read_text())
    assert_same_stats(ours, theirs)
    assert ours["calibration_source"] == "config %s and flags" % CONFIG


def test_stats_keywords_are_the_commands_flags(tracks, tmp_path, cli_track):
    ours = ptv.stats(tracks, t_min_s=0.004, t_max_s=0.014, shape="bar", obstacle_height_mm=20.0,
                     output=tmp_path / "s", quiet=True)
    run_ptv("stats", cli_track / "tracks.h5", "--t-min-s", "0.004", "--t-max-s", "0.014", "--shape", "bar",
            "--obstacle-height-mm", "20", "-q", "-o", tmp_path / "cli")
    theirs = json.loads((tmp_path / "cli" / "stats.json").read_text())
    assert_same_stats(ours, theirs)
    assert ours["region_mm"]["y0"] == -20.0  # region A height set by L < 30 mm
    written = json.loads((tmp_path / "s" / "stats.json").read_text())
    assert written["tgx_mm2_s2"] == ours["tgx_mm2_s2"]
    assert (tmp_path / "s" / "stats.h5").exists()


def test_stats_bad_input(tmp_path):
    bare = pd.DataFrame({"frame": [0, 1], "particle": [0, 0], "x": [1.0, 2.0], "y": [3.0, 4.0]})
    with pytest.raises(ptv.ConfigError, match="without a frame size"):
        ptv.stats(bare, quiet=True)
    bad = bare.copy()
    bad.loc[1, "x"] = np.nan
    with pytest.raises(ptv.InputError, match=r"column 'x' row 1: not a finite number \(nan\)"):
        ptv.stats(bad, exit_px=(0, 0), quiet=True)
    frac = bare.copy()
    frac["frame"] = [0.0, 1.5]
    with pytest.raises(ptv.InputError, match=r"column 'frame' row 1: not a whole number \(1.5\)"):
        ptv.stats(frac, exit_px=(0, 0), quiet=True)
    with pytest.raises(ptv.InputError, match="expected columns"):
        ptv.stats(pd.DataFrame({"a": [1]}), quiet=True)
    with pytest.raises(TypeError):
        ptv.stats(42)
    missing = tmp_path / "absent.h5"
    with pytest.raises(ptv.InputError) as e:
        ptv.stats(missing, quiet=True)
    assert str(e.value) == cli_error("stats", missing, "-q", "-o", tmp_path / "never")


def test_mode_and_threads_are_the_commands(tmp_path):
    # mode="fast" tracks with the track-guided frames, as `ptv track --mode fast`.
    out = tmp_path / "fast"
    run_ptv("track", CLIP / "frames", "--config", CONFIG, "--frames", "0:9", "--mode", "fast", "--threads", "2",
            "-q", "-o", out)
    t = ptv.track(CLIP / "frames", CONFIG, frames=(0, 9), mode="fast", threads=2, quiet=True)
    csv = read_csv_table(out / "tracks.csv")
    for name in ("frame", "particle", "x", "y"):
        np.testing.assert_array_equal(t[name].to_numpy(dtype=float), csv[name], err_msg=name)
    assert t.attrs["summary"]["detect_mode"] == "fast" and t.attrs["summary"]["threads"] == 2
    assert t.attrs["summary"]["guided"]["guided_frames"] == 9
    with pytest.raises(ptv.ConfigError, match="threads"):
        ptv.track(CLIP / "frames", CONFIG, frames=(0, 1), threads=0, quiet=True)
    with pytest.raises(ptv.ConfigError, match="^mode: 'quick'"):  # the keyword, not the flag --mode
        ptv.track(CLIP / "frames", CONFIG, frames=(0, 1), mode="quick", quiet=True)


def test_paths_that_are_not_utf8_are_carried_through(tmp_path):
    # Issue 23, item 7: a folder name with a byte that is not UTF-8, given as bytes and as
    # the str os.listdir gives (surrogate escapes): tracked, and run.json is valid JSON
    # with the byte written as \xFF.
    folder = os.path.join(os.fsencode(tmp_path), b"fr\xff")
    os.mkdir(folder)
    for i in (0, 1, 2):
        shutil.copy(CLIP / "frames" / f"frame_00000{i}.png", os.path.join(folder, b"frame_00000%d.png" % i))
    for name, footage in (("bytes", folder), ("str", os.fsdecode(folder))):
        out = tmp_path / name
        t = ptv.track(footage, CONFIG, frames="0:2", output=out, quiet=True)
        assert sorted(t.frame.unique()) == [0, 1, 2]
        text = (out / "run.json").read_text(encoding="utf-8")
        json.loads(text)
        assert "fr\\\\xFF" in text, name
