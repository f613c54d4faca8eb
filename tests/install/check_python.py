"""The installed package ptv imports from the install prefix and runs (tests/install)."""
import os
import sys

import numpy as np

import ptv

prefix = os.path.realpath(sys.argv[1])
where = os.path.realpath(ptv.__file__)
assert where.startswith(prefix + os.sep), "ptv imported from %s, not from the prefix %s" % (where, prefix)
assert os.path.realpath(ptv._ptv.__file__).startswith(prefix + os.sep), ptv._ptv.__file__
# A dark disk of radius 12 px on a bright background: one detection at its centre.
yy, xx = np.mgrid[0:80, 0:90]
image = np.where((xx - 40.0) ** 2 + (yy - 35.0) ** 2 <= 12.0 ** 2, 40, 220).astype(np.uint8)
d = ptv.detect(image, radius_px=(10, 14))
assert len(d) == 1, d
assert abs(d.x[0] - 40.0) < 0.5 and abs(d.y[0] - 35.0) < 0.5, d
# Floats are scaled to uint16 and said (the installed package has ptv._frames); the disk stays put.
import warnings  # noqa: E402
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    f = ptv.detect(image.astype(np.float32) / 255.0, radius_px=(10, 14))
assert any(issubclass(w.category, ptv.ImageScaledWarning) for w in caught), caught
assert len(f) == 1 and abs(f.x[0] - 40.0) < 0.5 and abs(f.y[0] - 35.0) < 0.5, f
try:
    ptv.detect(image.astype(np.complex64))
except ptv.InputError as e:
    assert "cannot be images" in str(e), e
else:
    raise AssertionError("a complex image was accepted")
print("installed ptv %s at %s: ok" % (ptv.__version__, os.path.dirname(where)))
