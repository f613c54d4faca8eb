"""trackpy's call shapes with ptv's functions: locate, batch, link, filter_stubs, read_frames, track on arrays.

Images are drawn here (disks at known sub-pixel centres, area-sampled), so
positions are checked against the positions they were drawn at; linking is
checked against tables whose true identities are known.
"""
import warnings

import numpy as np
import pandas as pd
import pytest

import ptv
from conftest import CLIP


def draw(centres, shape=(120, 160), radius=8.0, sub=4):
    """Dark disks (0.2) on a bright background (0.8), float in [0, 1], sub x sub samples per pixel."""
    h, w = shape
    off = (np.arange(sub) + 0.5) / sub - 0.5
    yy = np.arange(h)[:, None, None, None] + off[None, None, :, None]
    xx = np.arange(w)[None, :, None, None] + off[None, None, None, :]
    inside = np.zeros((h, w, sub, sub), bool)
    for x, y in centres:
        inside |= (xx - x) ** 2 + (yy - y) ** 2 <= radius ** 2
    return 0.8 - 0.6 * inside.mean(axis=(2, 3))


TRUE = [(30.3, 40.7), (80.0, 60.25), (125.6, 85.1)]


def as_u16(img):
    return np.rint(img * 65535).astype(np.uint16)  # the documented mapping of floats in [0, 1]


def match(found, truth):
    """Largest distance (px) from each true centre to its nearest found one; every centre found once."""
    pts = found[["x", "y"]].to_numpy()
    assert len(pts) == len(truth), found
    return max(np.min(np.hypot(*(pts - t).T)) for t in truth)


def test_locate_finds_the_drawn_disks_with_trackpy_columns():
    f = ptv.locate(as_u16(draw(TRUE)), 17)
    assert list(f.columns) == ["y", "x", "r", "quality", "frame"]
    assert match(f, TRUE) < 0.1
    assert np.all(np.abs(f.r - 8.0) < 0.3)


def test_float_images_are_scaled_and_said():
    img = draw(TRUE)
    with pytest.warns(ptv.ImageScaledWarning, match=r"\[0, 1\] scaled by 65535"):
        f = ptv.locate(img, 17)
    pd.testing.assert_frame_equal(f, ptv.locate(as_u16(img), 17))
    with pytest.warns(ptv.ImageScaledWarning, match=r"from \[5, 905\]"):
        g = ptv.locate((img - 0.2) / 0.6 * 900 + 5, 17)  # min 5, max 905: linear to 0..65535
    assert match(g, TRUE) < 0.1
    with pytest.raises(ptv.InputError, match="NaN"):
        ptv.locate(np.full((50, 50), np.nan), 17)


def moving(n_frames=6, step=(1.5, 0.75)):
    return [[(x + k * step[0], y + k * step[1]) for x, y in TRUE] for k in range(n_frames)]


def test_batch_takes_a_stack_a_list_and_a_pims_like_sequence():
    truth = moving()
    stack = np.stack([as_u16(draw(c)) for c in truth])
    by_stack = ptv.batch(stack, 17, quiet=True)
    by_list = ptv.batch(list(stack), 17, quiet=True)
    pd.testing.assert_frame_equal(by_stack, by_list)
    assert sorted(by_stack.frame.unique()) == list(range(len(truth)))
    for k, centres in enumerate(truth):
        assert match(by_stack[by_stack.frame == k], centres) < 0.1

    class Sequence:  # what pims gives: len, indexing, frames with frame_no
        def __len__(self):
            return len(stack)

        def __getitem__(self, k):
            if k >= len(stack):
                raise IndexError(k)
            return ptv.Frame(stack[k], frame_no=100 + k)

    by_seq = ptv.batch(Sequence(), 17, quiet=True)
    assert sorted(by_seq.frame.unique()) == [100 + k for k in range(len(truth))]
    np.testing.assert_array_equal(by_seq[["x", "y"]].to_numpy(), by_stack[["x", "y"]].to_numpy())


def table(truth, drop=()):
    """Rows frame, x, y, true id for the centres of each frame, shuffled; (frame, id) in drop left out."""
    rows = [(k, x, y, i) for k, cs in enumerate(truth) for i, (x, y) in enumerate(cs) if (k, i) not in drop]
    df = pd.DataFrame(rows, columns=["frame", "x", "y", "true_id"])
    return df.sample(frac=1.0, random_state=3).set_index(np.arange(len(df)) * 7 + 1)


def ids_follow_truth(linked):
    """Each linked id covers one true particle."""
    return all(g.true_id.nunique() == 1 for _, g in linked.groupby("particle"))


def test_link_any_dataframe_with_frame_x_y():
    df = table(moving(10))
    t = ptv.link(df, 5)
    assert t.index.equals(df.index) and (t.drop(columns="particle") == df).all().all()
    assert t.particle.nunique() == 3 and ids_follow_truth(t)


def test_link_memory_counts_frames_as_trackpy():
    truth = moving(10)
    gap = table(truth, drop={(5, 0)})  # particle 0 missing in frame 5
    assert ptv.link(gap, 5, memory=0).particle.nunique() == 4
    t = ptv.link(gap, 5, memory=1)
    assert t.particle.nunique() == 3 and ids_follow_truth(t)
    # Frames 4 and 5 absent from the table altogether: two missing frames.
    hole = table(truth, drop={(k, i) for k in (4, 5) for i in range(3)})
    assert ptv.link(hole, 5, memory=1).particle.nunique() == 6
    assert ptv.link(hole, 5, memory=2).particle.nunique() == 3


def test_link_and_filter_stubs_refuse_what_they_cannot_use():
    with pytest.raises(ptv.InputError, match="missing column 'frame'"):
        ptv.link(pd.DataFrame({"x": [1.0], "y": [2.0]}), 5)
    with pytest.raises(ptv.ConfigError):
        ptv.link(table(moving(3)), -1)
    with pytest.raises(ptv.ConfigError, match="threshold"):
        ptv.filter_stubs(ptv.link(table(moving(3)), 5), 0)


def test_filter_stubs_keeps_long_tracks_only():
    t = pd.DataFrame({"frame": [0, 1, 2, 0, 1, 5], "particle": [7, 7, 7, 3, 3, 9], "mass": np.arange(6.0)})
    kept = ptv.filter_stubs(t, 3)
    assert list(kept.index) == [0, 1, 2] and list(kept.mass) == [0.0, 1.0, 2.0]
    assert list(ptv.filter_stubs(t, 2).particle) == [7, 7, 7, 3, 3]


def test_track_on_arrays_equals_track_on_the_folder():
    frames = ptv.read_frames(CLIP / "frames", "0:9")
    assert [f.frame_no for f in frames] == list(range(10)) and frames[0].dtype in (np.uint8, np.uint16)
    from_folder = ptv.track(CLIP / "frames", CLIP / "config.toml", frames="0:9", quiet=True)
    from_list = ptv.track(frames, CLIP / "config.toml", quiet=True)
    from_stack = ptv.track(np.stack(frames), CLIP / "config.toml", quiet=True)
    cols = ["frame", "particle", "x", "y", "r", "quality", "time_s", "x_mm", "y_mm"]
    pd.testing.assert_frame_equal(from_list[cols], from_folder[cols])
    pd.testing.assert_frame_equal(from_stack[cols], from_folder[cols])
    assert from_list.attrs["source"] == "arrays"


def test_both_directions_with_trackpy_itself():
    tp = pytest.importorskip("trackpy", reason="trackpy is not installed: the round trip with it is skipped")
    frames = ptv.read_frames(CLIP / "frames", "0:14")
    # ptv's tables into trackpy's analysis
    t = ptv.link(ptv.batch(frames, 25, quiet=True), 10, memory=3)
    t1 = tp.filter_stubs(t, 10)
    assert len(tp.imsd(t1, mpp=0.26, fps=500)) > 0 and len(tp.emsd(t1, mpp=0.26, fps=500)) > 0
    assert len(tp.compute_drift(t1)) > 0
    # trackpy's own tables (on ptv's frames) into ptv.stats
    f = tp.batch([np.asarray(fr) for fr in frames], 25, invert=True)
    s = ptv.stats(tp.link(f, 10, memory=3), CLIP / "config.toml", quiet=True)
    assert 0.0 < s["phi"] < 1.0
