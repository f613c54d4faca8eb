"""trackpy's imsd, emsd, compute_drift and subtract_drift, computed by libptv (analysis/msd.hpp).

This file only picks the columns and shapes the library's results as trackpy
does; the displacements, means, standard errors and drift are the library's.
"""

import pandas as _pd

from . import _ptv
from ._ptv import ConfigError, InputError


def _require(traj, names, fn):
    if not isinstance(traj, _pd.DataFrame):
        raise TypeError("ptv.%s: traj must be a pandas DataFrame, not %s" % (fn, type(traj).__name__))
    for c in names:
        if c not in traj.columns:
            raise InputError("DataFrame: missing column '%s' (columns: %s)" % (c, ", ".join(map(str, traj.columns))))


def _positions(traj, mpp, pos_columns, fn):
    """(x column, y column, unit of length) that a call uses.

    pos_columns names them (x first); else mpp given: the pixel columns x, y
    (trackpy's); else the mm columns x_mm, y_mm when present, else x, y (px).
    """
    if pos_columns is not None:
        xc, yc = pos_columns
        unit = "mm" if str(xc).endswith("_mm") else "px"
    elif mpp is None and {"x_mm", "y_mm"} <= set(traj.columns):
        xc, yc, unit = "x_mm", "y_mm", "mm"
    else:
        xc, yc, unit = "x", "y", "px"
    if mpp is not None:
        unit = "%s * mpp" % unit
    _require(traj, ["frame", "particle", xc, yc], fn)
    return xc, yc, unit


def _fps(traj, fps, fn):
    """Frames per second: fps=, else the table's frame interval or calibration (a ptv result)."""
    if fps is not None:
        return fps
    attrs = traj.attrs
    if attrs.get("frame_interval_s"):
        return 1.0 / attrs["frame_interval_s"]
    if (attrs.get("calibration") or {}).get("fps"):
        return attrs["calibration"]["fps"]
    raise ConfigError("fps: ptv.%s needs the frame rate for the lag times in s; give fps= (frames/s), the table "
                      "carries no frame interval" % fn)


def _msd_call(traj, mpp, fps, max_lagtime, pos_columns, fn, ensemble):
    xc, yc, unit = _positions(traj, mpp, pos_columns, fn)
    columns = {c: traj[c].to_numpy() for c in ("frame", "particle", xc, yc)}
    flags = {"max_lagtime": max_lagtime, "fps": _fps(traj, fps, fn)}
    if mpp is not None:
        flags["mpp"] = mpp
    source = str(traj.attrs.get("source", "DataFrame"))
    return _ptv.msd(columns, str(xc), str(yc), source, flags, ensemble), xc, yc, unit


def _moment_names(xc, yc):
    return {"mean_dx": "<%s>" % xc, "mean_dy": "<%s>" % yc, "mean_dx2": "<%s^2>" % xc, "mean_dy2": "<%s^2>" % yc}


def imsd(traj, mpp=None, fps=None, max_lagtime=100, statistic="msd", pos_columns=None):
    """trackpy's ``imsd``: each track's mean squared displacement against lag time.

    traj: a DataFrame with frame, particle and positions. Positions: the
    columns pos_columns=(x, y) when given; else with mpp (length per px,
    trackpy's microns_per_pixel) the pixel columns x, y times mpp; else the mm
    columns x_mm, y_mm when present (a ``ptv.track`` result: mm^2, the
    physical frame), else x, y in px (px^2). fps (frames/s): the lag time is
    lag frames / fps; by default the table's own (attrs frame_interval_s or
    calibration fps). max_lagtime: the largest lag, in frames (as trackpy).
    A pair counts when both frames f and f + lag are in the track (gaps
    allowed). statistic: "msd", "<x>", "<y>", "<x^2>", "<y^2>" (named after
    the position columns used, e.g. "<x_mm>").

    Returns a DataFrame, index "lag time [s]", one column per particle id (NaN
    where a track has no pair at that lag); attrs["msd_unit"] gives the unit.
    """
    out, xc, yc, unit = _msd_call(traj, mpp, fps, max_lagtime, pos_columns, "imsd", False)
    names = dict(_moment_names(xc, yc), msd="msd")
    by_name = {v: k for k, v in names.items()}
    if statistic not in by_name:
        raise ConfigError("statistic: expected one of %s (got %r)" % (", ".join(names.values()), statistic))
    long = _pd.DataFrame({"lag_s": out["lag_s"], "particle": out["particle"], "value": out[by_name[statistic]]})
    wide = long.pivot(index="lag_s", columns="particle", values="value")
    wide.index.name = "lag time [s]"
    wide.columns.name = "particle"
    wide.attrs["msd_unit"] = unit if statistic in ("<%s>" % xc, "<%s>" % yc) else "(%s)^2" % unit
    return wide


def emsd(traj, mpp=None, fps=None, max_lagtime=100, detail=False, pos_columns=None):
    """trackpy's ``emsd``: the ensemble mean squared displacement against lag time.

    Positions, mpp, fps and max_lagtime as ``ptv.imsd``. The ensemble is the
    mean over every displacement pair of every track (trackpy weights each
    track by its effective number of independent measurements instead; the two
    agree when all tracks have the same frames). Returns a Series "msd", index
    "lagt" (s); with detail=True a DataFrame, index "lagt", columns <x>, <y>,
    <x^2>, <y^2> (named after the position columns), msd, msd_stderr (the
    standard error with the tracks as independent units; NaN with fewer than 2
    tracks at that lag), n_pairs, n_tracks. Lags with no pair at all have no
    row. attrs["msd_unit"] gives the unit.
    """
    out, xc, yc, unit = _msd_call(traj, mpp, fps, max_lagtime, pos_columns, "emsd", True)
    index = _pd.Index(out["lag_s"], name="lagt")
    if not detail:
        s = _pd.Series(out["msd"], index=index, name="msd")
        s.attrs["msd_unit"] = "(%s)^2" % unit
        return s
    names = _moment_names(xc, yc)
    cols = {names[k]: out[k] for k in ("mean_dx", "mean_dy", "mean_dx2", "mean_dy2")}
    cols.update(msd=out["msd"], msd_stderr=out["msd_stderr"], n_pairs=out["n_pairs"], n_tracks=out["n_tracks"])
    d = _pd.DataFrame(cols, index=index)
    d.attrs["msd_unit"] = "(%s)^2" % unit
    return d


def _drift_pairs(traj, pos_columns):
    """The position pairs (x, y) a drift is computed or subtracted for."""
    if pos_columns is not None:
        return [tuple(pos_columns)]
    pairs = [(x, y) for x, y in (("x", "y"), ("x_mm", "y_mm")) if {x, y} <= set(traj.columns)]
    if not pairs:
        raise InputError("DataFrame: no position columns x, y (px) or x_mm, y_mm (columns: %s)"
                         % ", ".join(map(str, traj.columns)))
    return pairs


def _drift_column_pairs(drift):
    """(x, y) column pairs of a drift table: x, y and x_mm, y_mm, then the others two by two (y first)."""
    cols = [str(c) for c in drift.columns]
    pairs = [(x, y) for x, y in (("x", "y"), ("x_mm", "y_mm")) if x in cols and y in cols]
    rest = [c for c in cols if not any(c in p for p in pairs)]
    pairs += [(rest[k + 1], rest[k]) for k in range(0, len(rest) - 1, 2)]
    return pairs


def compute_drift(traj, smoothing=0, pos_columns=None):
    """trackpy's ``compute_drift``: the cumulative mean displacement of the particles, per frame.

    Each frame's drift step is the mean displacement from the previous frame
    number over the tracks present in both; smoothing > 0 averages each step
    with those of the smoothing - 1 rows before it; the drift is their running
    sum. Positions: pos_columns=(x, y) when given, else the pixel columns x, y
    and, when present, the mm columns x_mm, y_mm (each in its own unit).
    Returns a DataFrame, index frame (the frames with a step, from the second
    frame on), columns y, x [, y_mm, x_mm] (trackpy's order: y first).
    """
    _require(traj, ["frame", "particle"], "compute_drift")
    source = str(traj.attrs.get("source", "DataFrame"))
    parts = []
    for xc, yc in _drift_pairs(traj, pos_columns):
        _require(traj, [xc, yc], "compute_drift")
        columns = {c: traj[c].to_numpy() for c in ("frame", "particle", xc, yc)}
        out = _ptv.drift(columns, str(xc), str(yc), source, int(smoothing))
        parts.append(_pd.DataFrame({yc: out["y"], xc: out["x"]}, index=_pd.Index(out["frame"], name="frame")))
    return _pd.concat(parts, axis=1)


def subtract_drift(traj, drift=None, inplace=False):
    """trackpy's ``subtract_drift``: the positions less the drift at their frame.

    drift: a ``ptv.compute_drift`` (or trackpy) result; None computes it from
    traj. Every position pair of traj that drift has columns for (x, y;
    x_mm, y_mm) is corrected. A frame before drift's first row is left as it
    is; a frame missing between rows takes the drift of the last row before
    it. Returns a copy with the same rows and index (inplace=True: traj itself).
    """
    _require(traj, ["frame", "particle"], "subtract_drift")
    if drift is None:
        drift = compute_drift(traj)
    out = traj if inplace else traj.copy()
    source = str(traj.attrs.get("source", "DataFrame"))
    frames = drift.index.to_numpy()
    done = False
    for xc, yc in _drift_column_pairs(drift):
        if not {xc, yc} <= set(traj.columns):
            continue
        columns = {c: traj[c].to_numpy() for c in ("frame", "particle", xc, yc)}
        moved = _ptv.subtract_drift(columns, str(xc), str(yc), source,
                                    {"frame": frames, "x": drift[xc].to_numpy(), "y": drift[yc].to_numpy()})
        out[xc], out[yc] = moved["x"], moved["y"]
        done = True
    if not done:
        raise InputError("drift: no position columns it shares with the table (drift: %s; table: %s)"
                         % (", ".join(map(str, drift.columns)), ", ".join(map(str, traj.columns))))
    return out
