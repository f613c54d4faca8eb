"""ptv.imsd, ptv.emsd, ptv.compute_drift, ptv.subtract_drift: trackpy's shapes, compared with an
independent numpy computation, with analytic motion, and with trackpy itself when it is installed."""
import numpy as np
import pandas as pd
import pytest

import ptv

MPP, FPS = 0.26, 500.0
EXIT_X, EXIT_Y = 400.0, 870.0


def walks(n_tracks=30, n_frames=60, drift_px=(0.0, 0.0), seed=3, drop=0.1):
    """Random walks (px) with random starts, ends and missing frames; mm columns as a ptv.track result's."""
    rng = np.random.default_rng(seed)
    rows = []
    for pid in range(n_tracks):
        first = int(rng.integers(0, 20))
        last = int(rng.integers(first + 5, n_frames))
        x, y = rng.uniform(100, 700), rng.uniform(100, 800)
        for f in range(first, last + 1):
            if rng.random() >= drop or f in (first, last):
                rows.append((f, pid + 10, x, y))
            x += drift_px[0] + rng.normal(0, 1.5)
            y += drift_px[1] + rng.normal(0, 1.5)
    t = pd.DataFrame(rows, columns=["frame", "particle", "x", "y"]).sort_values(["frame", "particle"])
    t["time_s"] = t.frame / FPS
    t["x_mm"] = (t.x - EXIT_X) * MPP
    t["y_mm"] = (t.y - EXIT_Y) * MPP
    t = t.reset_index(drop=True)
    t.attrs["frame_interval_s"] = 1 / FPS
    return t


def by_lag_frames(table):
    """The table indexed by lag in frames (its index is lag / fps, s)."""
    out = table.copy()
    out.index = np.rint(out.index.to_numpy() * FPS).astype(int)
    return out


def bare(t, columns):
    """Columns of t as a plain DataFrame without attrs (no stored frame interval)."""
    return pd.DataFrame({c: t[c].to_numpy() for c in columns})


def numpy_pairs(t, xc, yc, scale, max_lag):
    """{(particle, lag): (dx array, dy array)} over the pairs f, f + lag of each track (numpy only)."""
    out = {}
    for pid, g in t.groupby("particle"):
        f = g.frame.to_numpy()
        x, y = g[xc].to_numpy() * scale, g[yc].to_numpy() * scale
        where = {int(v): k for k, v in enumerate(f)}
        for lag in range(1, max_lag + 1):
            ij = [(where[int(a)], where[int(a) + lag]) for a in f if int(a) + lag in where]
            if ij:
                i, j = np.array(ij).T
                out[(pid, lag)] = (x[j] - x[i], y[j] - y[i])
    return out


def test_imsd_matches_numpy_in_mm_and_in_scaled_pixels():
    t = walks()
    got = ptv.imsd(t, max_lagtime=25)  # a table with mm columns: mm^2
    assert got.index.name == "lag time [s]" and got.attrs["msd_unit"] == "(mm)^2"
    assert sorted(got.columns) == sorted(t.particle.unique())
    np.testing.assert_allclose(got.index.to_numpy(), np.arange(1, 26) / FPS, rtol=1e-12)
    pairs = numpy_pairs(t, "x_mm", "y_mm", 1.0, 25)
    lagged = by_lag_frames(got)
    for (pid, lag), (dx, dy) in pairs.items():
        assert lagged.loc[lag, pid] == pytest.approx(np.mean(dx ** 2 + dy ** 2), rel=1e-12)
    assert got.notna().sum().sum() == len(pairs)  # NaN exactly where a track has no pair
    scaled = ptv.imsd(t, mpp=MPP, fps=FPS, max_lagtime=25)  # trackpy's call: px columns times mpp
    np.testing.assert_allclose(scaled.to_numpy(), got.to_numpy(), rtol=1e-9)
    px = ptv.imsd(bare(t, ["frame", "particle", "x", "y"]), fps=FPS, max_lagtime=25)
    assert px.attrs["msd_unit"] == "(px)^2"
    np.testing.assert_allclose(px.to_numpy() * MPP ** 2, got.to_numpy(), rtol=1e-9)
    mean_x = by_lag_frames(ptv.imsd(t, max_lagtime=3, statistic="<x_mm>"))
    pid = t.particle.iloc[0]
    assert mean_x.loc[1, pid] == pytest.approx(np.mean(pairs[(pid, 1)][0]), rel=1e-12)


def test_emsd_matches_numpy_pooled_pairs_and_track_standard_error():
    t = walks(seed=8)
    d = ptv.emsd(t, max_lagtime=20, detail=True)
    assert d.index.name == "lagt"
    assert list(d.columns) == ["<x_mm>", "<y_mm>", "<x_mm^2>", "<y_mm^2>", "msd", "msd_stderr", "n_pairs", "n_tracks"]
    pairs = numpy_pairs(t, "x_mm", "y_mm", 1.0, 20)
    d = by_lag_frames(d)
    for lag in range(1, 21):
        members = [v for (pid, l), v in pairs.items() if l == lag]
        dx = np.concatenate([m[0] for m in members])
        dy = np.concatenate([m[1] for m in members])
        row = d.loc[lag]
        assert row["n_pairs"] == len(dx) and row["n_tracks"] == len(members)
        assert row["<x_mm>"] == pytest.approx(dx.mean(), rel=1e-9, abs=1e-12)
        assert row["msd"] == pytest.approx(np.mean(dx ** 2 + dy ** 2), rel=1e-12)
        # Ratio estimator over tracks: SE^2 = B/(B-1) sum (n_b/N)^2 (Q_b - Q)^2.
        n = np.array([len(m[0]) for m in members], float)
        q = np.array([np.mean(m[0] ** 2 + m[1] ** 2) for m in members])
        w, Q, B = n / n.sum(), np.sum(n * q) / n.sum(), len(members)
        assert row["msd_stderr"] == pytest.approx(np.sqrt(B / (B - 1) * np.sum(w ** 2 * (q - Q) ** 2)), rel=1e-9)
    s = ptv.emsd(t, max_lagtime=20)
    assert isinstance(s, pd.Series) and s.name == "msd" and s.index.name == "lagt"
    np.testing.assert_allclose(s.to_numpy(), d["msd"].to_numpy())


def test_ballistic_tracks_give_v_squared_t_squared():
    v = np.array([120.0, -50.0])  # mm/s: |v|^2 = 16900 mm^2/s^2
    rows = [(f, p, 3.0 * p + v[0] * f / FPS, -1.0 * p + v[1] * f / FPS) for p in range(4) for f in range(40)]
    t = pd.DataFrame(rows, columns=["frame", "particle", "x_mm", "y_mm"])
    e = ptv.emsd(t, fps=FPS, max_lagtime=30)
    lag = e.index.to_numpy()
    np.testing.assert_allclose(lag, np.arange(1, 31) / FPS)
    np.testing.assert_allclose(e.to_numpy(), 16900.0 * lag ** 2, rtol=1e-9)


def test_compute_drift_matches_numpy_and_subtract_drift_removes_it():
    t = walks(n_tracks=40, drift_px=(0.8, -0.3), seed=5)
    d = ptv.compute_drift(t)
    assert d.index.name == "frame" and list(d.columns) == ["y", "x", "y_mm", "x_mm"]
    # numpy / pandas: steps between consecutive frame numbers of a track, mean per frame, running sum
    s = t.sort_values(["particle", "frame"])
    step = s.groupby("particle")[["frame", "x", "y"]].diff()
    step["frame_to"] = s.frame
    step = step[step.frame == 1]
    want = step.groupby("frame_to")[["x", "y"]].mean().cumsum()
    np.testing.assert_array_equal(d.index.to_numpy(), want.index.to_numpy())
    np.testing.assert_allclose(d["x"].to_numpy(), want["x"].to_numpy(), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(d["y_mm"].to_numpy(), want["y"].to_numpy() * MPP, rtol=1e-9, atol=1e-9)
    smooth = ptv.compute_drift(t, smoothing=3)
    want3 = step.groupby("frame_to")[["x", "y"]].mean().rolling(3, min_periods=1).mean().cumsum()
    np.testing.assert_allclose(smooth["x"].to_numpy(), want3["x"].to_numpy(), rtol=1e-9, atol=1e-9)
    # The drift is 0.8 px/frame: found, then removed from the pixel and the mm columns alike.
    assert d["x"].iloc[-1] / d.index[-1] == pytest.approx(0.8, abs=0.1)
    u = ptv.subtract_drift(t)
    assert u.index.equals(t.index) and (t.x != u.x).any()
    left = ptv.compute_drift(u)
    assert np.abs(left.to_numpy()).max() < 1e-9
    np.testing.assert_allclose(u.x_mm.to_numpy(), (u.x.to_numpy() - EXIT_X) * MPP, rtol=1e-9, atol=1e-9)


def test_messages_name_the_keyword_and_the_row():
    t = walks()
    with pytest.raises(ptv.ConfigError, match="fps: ptv.emsd needs the frame rate"):
        ptv.emsd(bare(t, ["frame", "particle", "x", "y"]))
    with pytest.raises(ptv.ConfigError, match="max_lagtime: must be >= 1 frame"):
        ptv.imsd(t, max_lagtime=0)
    with pytest.raises(ptv.ConfigError, match="statistic"):
        ptv.imsd(t, statistic="median")
    with pytest.raises(ptv.InputError, match="missing column 'particle'"):
        ptv.emsd(t.drop(columns="particle"))
    dup = pd.concat([t, t.iloc[[5]]])
    with pytest.raises(ptv.InputError, match="track %d has two positions at frame %d" % (t.particle[5], t.frame[5])):
        ptv.emsd(dup)
    with pytest.raises(ptv.ConfigError, match="smoothing: must be >= 0"):
        ptv.compute_drift(t, smoothing=-1)


def test_same_numbers_as_trackpy():
    tp = pytest.importorskip("trackpy", reason="trackpy is not installed: the comparison with it is skipped")
    t = walks(seed=12)
    ours = by_lag_frames(ptv.imsd(t, mpp=MPP, fps=FPS, max_lagtime=20))
    theirs = by_lag_frames(tp.imsd(t, mpp=MPP, fps=FPS, max_lagtime=20)).loc[ours.index, ours.columns]
    paired = ours.notna().to_numpy()  # where a track has no pair at a lag trackpy may give 0, ptv gives NaN
    np.testing.assert_allclose(ours.to_numpy()[paired], theirs.to_numpy()[paired], rtol=1e-9)
    # The ensembles agree when every track has the same frames (equal weights in both).
    rng = np.random.default_rng(13)
    same = pd.DataFrame([(f, p, x, y) for p in range(10) for f, (x, y) in
                         enumerate(np.cumsum(rng.normal(0, 1.5, (40, 2)), axis=0) + 300)],
                        columns=["frame", "particle", "x", "y"])
    np.testing.assert_allclose(ptv.emsd(same, mpp=MPP, fps=FPS, max_lagtime=5).to_numpy(),
                               tp.emsd(same, mpp=MPP, fps=FPS, max_lagtime=5).to_numpy(), rtol=1e-9)
    np.testing.assert_allclose(ptv.compute_drift(bare(t, ["frame", "particle", "x", "y"])).to_numpy(),
                               tp.compute_drift(t).to_numpy(), rtol=1e-9, atol=1e-9)
