"""Frames as numpy arrays for the library: shapes trackpy accepts, dtypes it can take.

The detector works on uint8 or uint16 grey frames. Other dtypes are turned
into those once over all the frames of a call, so every frame gets the same
mapping: integers that fit are kept as they are (uint8 if <= 255, else
uint16); booleans become 0 / 255; floats are scaled to uint16, by 65535 when
they lie in [0, 1] (cv2's convention for float images), else linearly from
their minimum and maximum over all frames to 0..65535. Every scaling is said
by an ImageScaledWarning.
"""
import warnings

import numpy as np

from ._ptv import InputError


class ImageScaledWarning(UserWarning):
    """Frames of a dtype the detector does not take were scaled to uint16 (the message says how)."""


def frames_of(frames, what):
    """(list of 2-D arrays, frame numbers) of a 2-D frame, a 3-D stack, a list or a pims-like sequence."""
    if isinstance(frames, np.ndarray):
        if frames.ndim == 2:
            return [frames], [0]
        if frames.ndim == 3:
            return list(frames), list(range(frames.shape[0]))
        raise InputError("%s: expected a 2-D frame or a 3-D stack (frames, rows, columns), got an array of shape %s"
                         % (what, frames.shape))
    images, numbers = [], []
    for k, frame in enumerate(frames):
        number = getattr(frame, "frame_no", None)  # pims.Frame
        images.append(np.asarray(frame))
        numbers.append(k if number is None else int(number))
    if not images:
        raise InputError("%s: no frames" % what)
    return images, numbers


def grey_images(images, what):
    """The frames as uint8/uint16 arrays, one mapping for all (see the module's doc)."""
    for k, a in enumerate(images):
        if a.ndim != 2:
            raise InputError("%s[%d]: expected a 2-D grey frame (rows, columns), got shape %s" % (what, k, a.shape))
    kinds = {a.dtype for a in images}
    if kinds <= {np.dtype(np.uint8), np.dtype(np.uint16)}:
        return images
    if all(a.dtype == np.bool_ for a in images):
        warnings.warn("%s: boolean frames mapped to uint8 0 / 255" % what, ImageScaledWarning, stacklevel=3)
        return [a.astype(np.uint8) * 255 for a in images]
    if all(np.issubdtype(a.dtype, np.integer) or a.dtype == np.bool_ for a in images):
        lo, hi = min(int(a.min()) for a in images), max(int(a.max()) for a in images)
        if lo < 0 or hi > 65535:
            raise InputError("%s: integer frames must lie in 0..65535 to be used as they are (got %d..%d); "
                             "convert them to float to have them scaled" % (what, lo, hi))
        dtype = np.uint8 if hi <= 255 else np.uint16
        return [a.astype(dtype) for a in images]
    if not all(np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer) for a in images):
        raise InputError("%s: frames of dtype %s cannot be images" % (what, ", ".join(sorted(map(str, kinds)))))
    return _scaled_floats(images, what)


def _scaled_floats(images, what):
    for k, a in enumerate(images):
        if not np.isfinite(a).all():
            raise InputError("%s[%d]: frame holds NaN or infinite values" % (what, k))
    lo, hi = min(float(a.min()) for a in images), max(float(a.max()) for a in images)
    if lo >= 0.0 and hi <= 1.0:
        offset, gain = 0.0, 65535.0
        how = "float frames in [0, 1] scaled by 65535 to uint16"
    else:
        offset, gain = lo, (65535.0 / (hi - lo) if hi > lo else 0.0)
        how = "float frames scaled linearly from [%g, %g] (their range over all frames) to uint16 0..65535" % (lo, hi)
    warnings.warn("%s: %s" % (what, how), ImageScaledWarning, stacklevel=3)
    return [np.rint((a.astype(np.float64) - offset) * gain).clip(0, 65535).astype(np.uint16) for a in images]
