"""libptv from Python: particle tracking velocimetry of 2D granular silo flows.

    import ptv
    tracks = ptv.track("sample_data/clip/frames", "sample_data/clip/config.toml")
    s = ptv.stats(tracks)            # the content of stats.json, PDFs as numpy arrays
    s["tgx_mm2_s2"], s["pdf_vx"]["density"]

The work is done by the C++ library (the extension module ptv._ptv); this
file only turns its results into pandas DataFrames and dicts. Units are in
the column and key names: px (pixels), mm, s, mm_s (mm/s), g. Physical frame:
origin at the exit centre, x to the right, y positive DOWNWARD.

Errors are ptv.Error subclasses carrying the message the command line prints
after "ptv: error: ": ptv.InputError (bad data; also a ValueError),
ptv.ConfigError (bad setting; also a ValueError), ptv.NumericalError.
Long calls release the GIL and print progress lines on stderr like the
command (quiet=True silences them). Everything returned is a copy owned by
Python. See docs/python.md.
"""

import json as _json
import os as _os
import sys as _sys
import warnings as _warnings

import numpy as _np
import pandas as _pd

from . import _ptv
from ._motion import compute_drift, emsd, imsd, subtract_drift
from ._frames import ImageScaledWarning, frames_of as _frames_of, grey_images as _grey_images
from ._progress import Reporter as _Reporter
from ._ptv import ConfigError, Error, InputError, MissingFileError, NumericalError

__version__ = _ptv.__version__

__all__ = ["Tracks", "Frame", "read_frames", "detect", "locate", "batch", "link", "filter_stubs", "imsd", "emsd", "compute_drift",
           "subtract_drift", "track", "stats", "read_h5md", "flowrate", "render",
           "simulate", "Error", "InputError", "ConfigError", "NumericalError", "MissingFileError",
           "ImageScaledWarning", "EmptyRegionWarning"]


class EmptyRegionWarning(UserWarning):
    """ptv.stats: region A holds no particle in any frame (phi 0, no velocity samples)."""


class Tracks(_pd.DataFrame):
    """A track table: one row per particle per frame, trackpy's columns.

    Columns: frame, particle (track id), x, y, r (px), quality ([0, 1]),
    time_s (s), x_mm, y_mm, r_mm (mm, physical frame); tables read from an
    H5MD file may lack the pixel columns. ``attrs`` holds the run's metadata:
    ``calibration`` (mm_per_px, fps, diameter_mm, exit_px, frame_size_px),
    ``run`` (obstacle shape, W, L, source), ``parameters`` (everything stored
    with the tracks) and ``frame_interval_s``; ``.calibration`` and ``.run``
    are shortcuts. ``ptv.stats`` uses the calibration stored here.
    """

    @property
    def _constructor(self):
        return Tracks

    @property
    def calibration(self):
        """The calibration the tracks were made with (dict), or None."""
        return self.attrs.get("calibration")

    @property
    def run(self):
        """Run metadata (obstacle_shape, exit_width_mm, obstacle_height_mm, source...), or None."""
        return self.attrs.get("run")


class Frame(_np.ndarray):
    """One grey frame (a numpy array) that knows its frame number, ``frame_no``, as pims' frames do."""

    def __new__(cls, image, frame_no=None):
        obj = _np.asarray(image).view(cls)
        obj.frame_no = frame_no
        return obj

    def __array_finalize__(self, obj):
        self.frame_no = getattr(obj, "frame_no", None)


def read_frames(footage, frames=None, *, channel=None):
    """The frames of footage (image folder, image file, video, Photron .cih/.cihx) as a list of ``ptv.Frame``.

    What ``pims.open`` gives a trackpy user, read by the library's frame
    sources (as ``ptv track`` reads them): frames="FIRST[:LAST[:STEP]]" (or
    a tuple, inclusive; an image folder's frame numbers are those in the
    file names), channel "grey" | "red" | "green" | "blue" for colour input.
    Each frame is a 2-D uint8 or uint16 array with its ``frame_no``. All
    frames are in memory at once.
    """
    out = _ptv.read_frames(footage, _flags(frames=_frames_text(frames), channel=channel))
    return [Frame(image, int(n)) for image, n in zip(out["images"], out["frames"])]


def _flags(**kw):
    return {k: v for k, v in kw.items() if v is not None}


def _frames_text(frames):
    if frames is None or isinstance(frames, str):
        return frames
    parts = list(frames)
    if not 1 <= len(parts) <= 3:
        raise ConfigError("frames: expected 'FIRST[:LAST[:STEP]]' or (first, last[, step]) (got %r)" % (frames,))
    return ":".join("" if p is None else str(int(p)) for p in parts)


def _table(columns, order):
    names = [c for c in order if c in columns] + [c for c in columns if c not in order]
    return Tracks({c: columns[c] for c in names})


_TRACK_COLUMNS = ["frame", "particle", "x", "y", "r", "quality", "time_s", "x_mm", "y_mm", "r_mm",
                  "vx_instantaneous_mm_s", "vy_instantaneous_mm_s"]


def detect(image, config=None, *, frame=0, radius_px=None, method=None, polarity=None, min_quality=None,
           mm_per_px=None, diameter_mm=None, **detect_keys):
    """Detects the disks in one grey frame (numpy uint8 or uint16 array, rows x columns).

    config: a TOML file path or a dict of TOML tables ([camera], [particles],
    [mask], [detect] ...), as for the command line. The keywords are the
    flags of ``ptv detect``: radius_px=(min, max) px, method
    ("outline" | "centroid" | "none" | "model"), polarity ("auto" |
    "dark-on-bright" | "bright-on-dark"), min_quality in [0, 1], mm_per_px,
    diameter_mm (mm). Any other keyword is a [detect] key, e.g.
    ``hough_param2=20``. Returns a DataFrame with frame, x, y, r (px) and
    quality, one row per disk; pixel (row i, column j) has its centre at
    x = j, y = i.
    """
    image = _grey_images([image], "image")[0]
    out = _ptv.detect(image, config, detect_keys,
                      _flags(frame=frame, radius_px=radius_px, method=method, polarity=polarity,
                             min_quality=min_quality, mm_per_px=mm_per_px, diameter_mm=diameter_mm))
    return _pd.DataFrame({c: out[c] for c in ["frame", "x", "y", "r", "quality"]})


def _radius_range(diameter, radius_px):
    if radius_px is not None or diameter is None:
        return radius_px
    d = float(diameter)
    if not d > 0:
        raise ConfigError("diameter: must be > 0 px (got %r)" % (diameter,))
    return (0.3 * d, 0.6 * d)


_POLARITY = {None: None, True: "dark-on-bright", False: "bright-on-dark"}


def locate(image, diameter=None, config=None, *, invert=None, frame=0, radius_px=None, **detect_options):
    """trackpy's ``locate``: the disks of one frame, columns y, x, r (px), quality, frame.

    image: a 2-D array (any numeric dtype: uint8/uint16 as they are, other
    integers if they fit in uint16, floats scaled to uint16 with an
    ImageScaledWarning saying how). diameter: trackpy's feature size (px);
    disks of 0.6 to 1.2 x diameter are searched (radius_px=(min, max) sets
    the radii instead; neither: the config's bead size). invert: True for
    dark disks on a bright background, False for bright on dark, None
    (default, unlike trackpy's False) decides from the image. Other keywords
    as ``ptv.detect`` (config, method, min_quality, [detect] keys).
    """
    if invert not in _POLARITY:
        raise ConfigError("invert: expected True, False or None (got %r)" % (invert,))
    found = detect(image, config, frame=frame, radius_px=_radius_range(diameter, radius_px),
                   polarity=_POLARITY[invert], **detect_options)
    return found[["y", "x", "r", "quality", "frame"]]


def batch(frames, diameter=None, config=None, *, quiet=False, **locate_options):
    """trackpy's ``batch``: ``locate`` on every frame, one DataFrame (y, x, r, quality, frame).

    frames: a 3-D array (n, rows, columns), a list of 2-D arrays, or a
    pims-like sequence (frame numbers from each frame's ``frame_no`` when it
    has one, else 0, 1, 2...); a 2-D array is one frame. Floats are scaled
    to uint16 once over all frames (ImageScaledWarning). Progress: a tqdm bar
    (or log records of the logger "ptv") unless quiet=True.
    """
    images, numbers = _frames_of(frames, "frames")
    images = _grey_images(images, "frames")
    reporter = None if quiet else _Reporter()
    found = []
    try:
        for k, (image, number) in enumerate(zip(images, numbers)):
            found.append(locate(image, diameter, config, frame=number, **locate_options))
            if reporter:
                reporter("locate", k + 1, len(images), "frames", k + 1 == len(images))
    finally:
        if reporter:
            reporter.close()
    return _pd.concat(found, ignore_index=True)


def link(features, search_range_px, *, memory=0, predict=True, t_column="frame", pos_columns=("x", "y")):
    """trackpy's ``link``: the table with a column ``particle`` (track ids), linked by libptv's linker.

    features: any DataFrame with a frame column and x, y (px) (pos_columns
    names them, x first; r and quality are used when present).
    search_range_px: the largest displacement between frames (px), after the
    prediction. memory: frames a particle may be missing and be relinked
    (trackpy's default 0; frame numbers absent from the table count as
    frames without particles, as in trackpy). predict: constant-velocity
    prediction from each track's last two points (libptv's default; trackpy
    has none unless given a predictor). Returns a copy, same rows and index.
    """
    if not isinstance(features, _pd.DataFrame):
        raise TypeError("ptv.link: features must be a pandas DataFrame, not %s" % type(features).__name__)
    xc, yc = pos_columns
    for c in (t_column, xc, yc):
        if c not in features.columns:
            raise InputError("DataFrame: missing column '%s' (columns: %s)" % (c, ", ".join(map(str, features.columns))))
    columns = {"frame": features[t_column].to_numpy(), "x": features[xc].to_numpy(), "y": features[yc].to_numpy()}
    for c in ("r", "quality"):
        if c in features.columns:
            columns[c] = features[c].to_numpy()
    ids = _ptv.link(columns, "DataFrame", _flags(search_range_px=search_range_px, memory=memory, predict=predict))
    out = features.copy()
    out["particle"] = ids
    return out


def filter_stubs(tracks, threshold=30):
    """trackpy's ``filter_stubs``: the rows of tracks with at least ``threshold`` points (a copy).

    tracks: a DataFrame with frame and particle columns (``ptv.link``,
    ``ptv.track``, trackpy's own); other columns are kept as they are.
    """
    for c in ("frame", "particle"):
        if c not in tracks.columns:
            raise InputError("DataFrame: missing column '%s' (columns: %s)" % (c, ", ".join(map(str, tracks.columns))))
    keep = _ptv.filter_stubs({"frame": tracks["frame"].to_numpy(), "particle": tracks["particle"].to_numpy()},
                             "DataFrame", int(threshold))
    return tracks[keep].copy()


def track(footage, config=None, *, frames=None, channel=None, auto_scale=False, mm_per_px=None, fps=None,
          diameter_mm=None, exit_px=None, radius_px=None, mode=None, method=None, polarity=None, min_quality=None,
          threads=None, output=None, overwrite=False, quiet=False, **sections):
    """Detects and links the particles of footage: a path (image folder, image file, video,
    Photron .cih/.cihx) or frames in memory, as ``ptv.batch`` takes them (3-D array, list of
    2-D arrays, pims-like sequence; floats scaled to uint16 with an ImageScaledWarning).

    The chain and the options are those of ``ptv track``: config is a TOML
    file path or a dict of TOML tables; frames="FIRST[:LAST[:STEP]]" (or a
    tuple, inclusive; an image folder's frame numbers are those in the file
    names); channel ("grey" | "red" | "green" | "blue"); auto_scale;
    mm_per_px; fps (frames/s); diameter_mm (mm); exit_px=(x, y) px;
    radius_px=(min, max) px; mode ("auto" (default: decided from the first frame) | "fast" | "balanced" |
    "accurate");
    method; polarity; min_quality; threads (detection threads, at most the
    cores: the track-guided frames of mode "fast"). Other keywords
    are config tables laid over the config, e.g. ``link={"max_speed_mm_s": 800}``.
    output: a folder to write tracks.csv, tracks.h5 and run.json into (as the
    command; refused if it exists unless overwrite=True).

    Returns a Tracks DataFrame (frame, particle, x, y, r, quality, time_s,
    x_mm, y_mm, r_mm) sorted by (frame, particle), with the calibration,
    run metadata, parameters and the tracking summary in ``attrs``.
    Progress lines on stderr unless quiet=True.
    """
    images = numbers = None
    if not isinstance(footage, (str, bytes, _os.PathLike)):
        images, numbers = _frames_of(footage, "footage")
        images = _grey_images(images, "footage")
        footage = "arrays"
    out = _ptv.track(footage, config, sections,
                     _flags(frames=_frames_text(frames), channel=channel, auto_scale=auto_scale,
                            mm_per_px=mm_per_px, fps=fps, diameter_mm=diameter_mm, exit_px=exit_px,
                            radius_px=radius_px, mode=mode, method=method, polarity=polarity,
                            min_quality=min_quality, threads=threads, output=output, overwrite=overwrite,
                            quiet=quiet), images, numbers)
    t = _table(out["columns"], _TRACK_COLUMNS)
    params = out["parameters"]
    t.attrs.update(calibration=params.get("calibration"), run=params.get("run"), parameters=params,
                   summary=out["summary"], frame_interval_s=out["frame_interval_s"], source=_os.fspath(footage))
    return t


def _stats_dict(out, quiet, extent_px=None):
    s = out["json"]
    for name in ("pdf_vx", "pdf_vy"):
        pdf = s.get(name)
        if isinstance(pdf, dict):
            for key in ("edges_mm_s", "density"):
                if key in pdf and pdf[key] is not None:
                    pdf[key] = _np.asarray(pdf[key], dtype=float)
            if pdf.get("counts") is not None:
                pdf["counts"] = _np.asarray(pdf["counts"], dtype=_np.int64)
    s["observables"] = out["arrays"]
    if not quiet:
        print(out["description"], file=_sys.stderr)
    if not s.get("phi") and not s.get("n_samples"):
        _warn_empty_region(s.get("region_mm") or {}, out.get("region_px"), out.get("frame_size_px"), extent_px)
    return s


def _warn_empty_region(mm, px, size, extent_px):
    text = "region A (x %g..%g mm, y %g..%g mm" % tuple(float(mm.get(k, float("nan"))) for k in ("x0", "x1", "y0", "y1"))
    if px is not None:
        text += "; columns %.1f..%.1f px, rows %.1f..%.1f px" % tuple(px)
    text += ") holds no particle in any frame"
    text += "; the frame is %d x %d px" % tuple(size) if size else "; the frame size is unknown"
    if extent_px is not None:
        text += ", the tracks span columns %.1f..%.1f px, rows %.1f..%.1f px" % tuple(extent_px)
    text += ": check exit_px / frame_size and mm_per_px"
    _warnings.warn(text, EmptyRegionWarning, stacklevel=3)


def stats(tracks, config=None, *, mm_per_px=None, fps=None, diameter_mm=None, exit_px=None, frame_size=None,
          shape=None, exit_width_mm=None, obstacle_height_mm=None, t_min_s=None, t_max_s=None, output=None,
          overwrite=False, background=None, quiet=False, source=None, **sections):
    """Region A statistics (PDFs of Vx and Vy, Tgx, Tgy, phi) and the velocity field of tracks.

    tracks is one of
      - a file: tracks.h5, trajectories.h5 or tracks.csv (as ``ptv stats``);
      - a DataFrame with trackpy's columns frame, particle, x, y (px) [, r]:
        calibrated with its ``attrs["calibration"]`` (a ``ptv.track`` result)
        or else with config and the keywords (mm_per_px, fps, exit_px=(x, y)
        px, or frame_size=(width, height) px for the bottom-centre exit);
        time_s is frame / fps, as for a tracks.csv;
      - a DataFrame in mm: frame, particle, time_s, x_mm, y_mm [, r_mm]
        (``ptv.simulate``, ``ptv.read_h5md`` of a DEM run).
    A DataFrame with both pixel and mm columns is calibrated from its pixels
    when it can be (attrs["calibration"] or calibration keywords), and its mm
    columns must then agree with them (else InputError naming the column,
    frame and particle); else (attrs lost in a merge) its mm columns are used.
    A region A with no particle in any frame gives an EmptyRegionWarning
    naming the region (mm and px), the frame size and the tracks' extent.
    Velocities are always derived from positions and time (never read).
    shape, exit_width_mm, obstacle_height_mm (mm) override the run metadata;
    t_min_s / t_max_s (s) keep points inside a time window before velocities
    are formed; other keywords are config tables, e.g.
    ``stats={"region_height_mm": 20}``. output: a folder for stats.json,
    stats.h5 and the figures (as the command).

    Returns the content of stats.json as a dict (tgx_mm2_s2, phi, n_samples,
    region_mm, pdf_vx / pdf_vy with edges_mm_s, density, counts as numpy
    arrays, ...; null values are None), plus "observables": the arrays of
    stats.h5 by path (e.g. "observables/field/mean_vx_mm_s", shape (ny, nx)).
    """
    flags = _flags(mm_per_px=mm_per_px, fps=fps, diameter_mm=diameter_mm, exit_px=exit_px, frame_size=frame_size,
                   shape=shape, exit_width_mm=exit_width_mm, obstacle_height_mm=obstacle_height_mm,
                   t_min_s=t_min_s, t_max_s=t_max_s, output=output, overwrite=overwrite, background=background)
    if isinstance(tracks, (str, bytes, _os.PathLike)):
        return _stats_dict(_ptv.stats_file(tracks, config, sections, flags), quiet)
    if not isinstance(tracks, _pd.DataFrame):
        raise TypeError("ptv.stats: tracks must be a file path or a pandas DataFrame, not %s" % type(tracks).__name__)
    cols = set(tracks.columns)
    has_pixels, has_mm = {"x", "y"} <= cols, {"time_s", "x_mm", "y_mm"} <= cols
    if not has_pixels and not has_mm:
        raise InputError("%s: expected columns frame, particle, x, y (px) or frame, particle, time_s, x_mm, y_mm "
                         "(got %s)" % (source or "DataFrame", ", ".join(map(str, tracks.columns))))
    attrs = tracks.attrs
    calibrated = attrs.get("calibration") is not None or any(
        v is not None for v in (mm_per_px, fps, exit_px, frame_size))
    # Pixels are used when they can be calibrated (the mm columns beside them
    # must then agree); else the mm columns as they are.
    pixels = has_pixels and (calibrated or not has_mm)
    if pixels and has_mm:
        flags["check_mm"] = True
    wanted = ["frame", "particle"] + (["x", "y", "r", "quality"] if pixels else []) + \
        (["time_s", "x_mm", "y_mm", "r_mm"] if has_mm else [])
    columns = {c: tracks[c].to_numpy() for c in wanted if c in cols}
    src = source or attrs.get("source") or "DataFrame"
    if not pixels and attrs.get("frame_interval_s"):
        flags["frame_interval_s"] = attrs["frame_interval_s"]  # the table's own, as stored in its file
    out = _ptv.stats_table(columns, pixels, attrs.get("calibration"), attrs.get("run"), attrs.get("parameters"),
                           str(src), config, sections, flags)
    extent = None
    if has_pixels and len(tracks):
        extent = (tracks["x"].min(), tracks["x"].max(), tracks["y"].min(), tracks["y"].max())
    return _stats_dict(out, quiet, extent)


def read_h5md(path):
    """Reads tracks.h5 or trajectories.h5 (H5MD 1.1, docs/io.md) into a Tracks DataFrame.

    Columns frame, particle, time_s, x_mm, y_mm, r_mm (mm, s) and, when
    stored, x, y, r (px), quality and the DEM's instantaneous velocities
    vx/vy_instantaneous_mm_s (mm/s; not comparable with camera velocities).
    The file's slots are resolved: one row per particle per frame, whatever
    slot it was stored in. attrs: parameters (/parameters), calibration, run,
    frame_interval_s (s).
    """
    out = _ptv.read_h5md(path)
    t = _table(out["columns"], _TRACK_COLUMNS)
    params = out["parameters"]
    t.attrs.update(calibration=params.get("calibration"), run=out["run"], parameters=params,
                   frame_interval_s=out["frame_interval_s"], source=_os.fspath(path))
    return t


def flowrate(series, config=None, *, time_column=None, mass_column=None, signal_column=None, offset=None, gain=None,
             saturation_g=None, diameter_mm=None, density_kg_m3=None, total_mass_g=None, total_grains=None):
    """Steady flow rate, flowing episodes and clogs of a load-cell series (as ``ptv flowrate``).

    series: a CSV file (time_s, mass_g, or a raw signal column with offset
    and gain: mass_g = gain * (raw - offset)), a DataFrame with a time
    column (s, default "time_s") and a mass column (g, default "mass_g"), or
    a pair (time_s, mass_g) of arrays. config: a TOML file or dict with
    [loadcell] and [flow]. diameter_mm (mm), density_kg_m3 (kg/m^3),
    total_mass_g (g) or total_grains tell an emptied silo from a final clog.
    Returns the content of flowrate.json as a dict (q_g_s, q_g_s_stderr,
    q_grains_s, window_start_s, clogged, clogs, episodes...; null -> None).
    """
    flags = _flags(time_column=time_column, mass_column=mass_column, signal_column=signal_column, offset=offset,
                   gain=gain, saturation_g=saturation_g, diameter_mm=diameter_mm, density_kg_m3=density_kg_m3,
                   total_mass_g=total_mass_g, total_grains=total_grains)
    if isinstance(series, (str, bytes, _os.PathLike)):
        return _ptv.flowrate(series, None, None, config, flags)
    if isinstance(series, _pd.DataFrame):
        tc, mc = time_column or "time_s", mass_column or "mass_g"
        for c in (tc, mc):
            if c not in series.columns:
                raise InputError("DataFrame: missing column '%s' (columns: %s)"
                                 % (c, ", ".join(map(str, series.columns))))
        flags.pop("time_column", None)
        flags.pop("mass_column", None)
        flags["source"] = "DataFrame"
        return _ptv.flowrate(None, series[tc].to_numpy(), series[mc].to_numpy(), config, flags)
    time_s, mass_g = series
    flags["source"] = "arrays"
    return _ptv.flowrate(None, _np.asarray(time_s), _np.asarray(mass_g), config, flags)


def _frame_size(frame_size, width, height, tracks):
    """(width, height) px: frame_size=, else width=/height=, else the table's calibration, else 832 x 880."""
    if frame_size is not None:
        if width is not None or height is not None:
            raise ConfigError("frame_size: give frame_size=(width, height) or width= and height=, not both")
        w, h = frame_size
        return int(w), int(h)
    stored = (tracks.attrs.get("calibration") or {}).get("frame_size_px")
    if width is None and height is None and stored:
        return int(stored[0]), int(stored[1])
    return (832 if width is None else int(width)), (880 if height is None else int(height))


def render(tracks, config=None, *, frame_size=None, width=None, height=None, lighting="backlit", background=None,
           disk=None, noise=None, blur=None, gradient=None, gradient_angle_rad=None, exposure=None, bit_depth=8,
           supersample=0, seed=1, mm_per_px=None, diameter_mm=None, exit_px=None, fps=None, quiet=False):
    """Renders synthetic footage of tracks (as ``ptv render``); returns (images, frames).

    tracks: a DataFrame in pixels (frame, particle, x, y, r px; e.g. a
    truth.csv) or in mm (frame, particle, time_s, x_mm, y_mm, r_mm), drawn
    through the camera of config and mm_per_px, diameter_mm, exit_px=(x, y)
    px. frame_size=(width, height) px, as ``ptv.stats`` spells it (width=,
    height= also); by default the frame size the table's calibration stores
    (a ``ptv.track`` or ``ptv.simulate`` result), else the command's
    832 x 880. lighting "backlit" | "frontlit" | "pointlight"
    (spheres shaded by a point light above the frame centre); background,
    disk (intensities in [0, 1]); noise (sigma, intensity units); blur
    (optical PSF sigma, px); gradient (relative); gradient_angle_rad (rad);
    exposure (fraction of a frame interval); bit_depth 8 or 16; supersample
    (0 = exact area coverage); seed (noise).
    images: uint8 or uint16 array (n_frames, height, width); frames: the
    frame number of each image (int64).
    """
    width, height = _frame_size(frame_size, width, height, tracks)
    cols = set(tracks.columns)
    pixels = {"x", "y"} <= cols
    wanted = ["frame", "particle"] + (["x", "y", "r"] if pixels else ["time_s", "x_mm", "y_mm", "r_mm"])
    columns = {c: tracks[c].to_numpy() for c in wanted if c in cols}
    out = _ptv.render(columns, pixels, str(tracks.attrs.get("source", "DataFrame")), config,
                      _flags(width=width, height=height, lighting=lighting, background=background, disk=disk,
                             noise=noise, blur=blur, gradient=gradient, gradient_angle_rad=gradient_angle_rad,
                             exposure=exposure, bit_depth=bit_depth, supersample=supersample, seed=seed,
                             mm_per_px=mm_per_px, diameter_mm=diameter_mm, exit_px=exit_px, fps=fps, quiet=quiet))
    return out["images"], out["frames"]


def simulate(scene, *, seed=None, max_time_s=None, threads=1, quiet=False, **sections):
    """Runs the embedded DEM of a scene (as ``ptv simulate``): pour, settle, open, discharge.

    scene: a scene file (TOML, lengths in grain diameters d; docs/dem.md) or a
    dict of its tables; other keywords are tables laid over it, e.g.
    ``grains={"count": 120}``. seed, max_time_s (s of discharge) and threads
    (of the force loop; results are deterministic for a given count) as the
    command's flags. Progress lines on stderr unless quiet=True.

    Returns (trajectories, result):
      - trajectories: a Tracks DataFrame in the physical frame, frame, particle,
        time_s (s after the exit opens), x_mm, y_mm, r_mm (mm), and the DEM's
        instantaneous velocities vx/vy_instantaneous_mm_s (mm/s; NOT comparable
        with camera velocities); attrs: run, scene, the nominal camera
        (calibration), parameters (dem.flow_windows_s, as trajectories.h5
        stores them) and frame_interval_s. ``ptv.stats(trajectories)`` gives
        the statistics of the footage chain, over the flow windows as ``ptv stats``.
      - result: the run's outcome as the library reports it: exit_times_s,
        exit_ids, loadcell_time_s / loadcell_mass_g (numpy arrays), clogs,
        flow_windows (t0_s, t1_s, exits), settled, end_reason, frames, steps,
        frame_interval_s, wall_s, fill_time_sqrt_d_g (in sqrt(d/g)).
    """
    out = _ptv.simulate(scene, sections, _flags(seed=seed, max_time_s=max_time_s, threads=threads, quiet=quiet))
    t = _table(out["columns"], _TRACK_COLUMNS)
    windows = [[w["t0_s"], w["t1_s"]] for w in out["result"]["flow_windows"]]
    t.attrs.update(calibration=out["calibration"], run=out["run"], scene=out["scene"],
                   parameters={"dem": {"flow_windows_s": windows}},
                   frame_interval_s=out["frame_interval_s"], source=str(out["run"].get("source", "")))
    return t, out["result"]
