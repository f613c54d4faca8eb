"""Shared fixtures of the Python tests: paths, the `ptv` command, its outputs.

Run by ctest (tests/python/CMakeLists.txt) with PYTHONPATH=build/python,
PTV_EXE (the command) and PTV_SOURCE_DIR (the repository) set.
"""
import json
import os
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

SOURCE = Path(os.environ.get("PTV_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLIP = SOURCE / "sample_data" / "clip"
PTV_EXE = os.environ.get("PTV_EXE", str(SOURCE / "build" / "apps" / "ptv"))


def run_ptv(*args, check=True):
    """Runs the command; returns the CompletedProcess (text stdout/stderr)."""
    p = subprocess.run([PTV_EXE, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("ptv %s failed (%d):\n%s" % (" ".join(map(str, args)), p.returncode, p.stderr))
    return p


def cli_error(*args):
    """The message the command prints after 'ptv: error: ' (and its exit status must be 1)."""
    p = run_ptv(*args, check=False)
    assert p.returncode == 1, (p.returncode, p.stderr)
    line = [l for l in p.stderr.splitlines() if l.startswith("ptv: error: ")]
    assert line, p.stderr
    return line[-1][len("ptv: error: "):]


def read_csv_table(path):
    """A CSV with a header into a dict of numpy float arrays (independent of pandas and ptv)."""
    lines = [l for l in Path(path).read_text().splitlines() if l and not l.startswith("#")]
    header = lines[0].split(",")
    rows = np.array([[float(c) for c in l.split(",")] for l in lines[1:]])
    return {h: rows[:, k] for k, h in enumerate(header)}


def read_png_grey(path):
    """Decodes a non-interlaced 8- or 16-bit greyscale PNG with zlib only."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert colour == 0 and interlace == 0 and depth in (8, 16), (colour, interlace, depth)
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + n
    bpp = depth // 8
    stride = width * bpp
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.int64)
    prev = np.zeros(stride, dtype=np.int64)
    for i in range(height):
        f, line = raw[i, 0], raw[i, 1:].astype(np.int64)
        cur = np.zeros(stride, dtype=np.int64)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) % 256
        else:  # Sub, Average, Paeth depend on the pixel to the left: byte by byte
            for j in range(stride):
                a = cur[j - bpp] if j >= bpp else 0
                b = prev[j]
                c = prev[j - bpp] if j >= bpp else 0
                if f == 1:
                    pred = a
                elif f == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[j] = (line[j] + pred) % 256
        out[i] = cur
        prev = cur
    if depth == 8:
        return out.astype(np.uint8)
    return (out[:, 0::2] * 256 + out[:, 1::2]).astype(np.uint16)


@pytest.fixture(scope="session")
def clip():
    return CLIP


@pytest.fixture(scope="session")
def cli_track(tmp_path_factory):
    """`ptv track` of the first 10 frames of the sample clip, as a user runs it."""
    out = tmp_path_factory.mktemp("cli") / "track"
    run_ptv("track", CLIP / "frames", "--config", CLIP / "config.toml", "--frames", "0:9", "-q", "-o", out)
    return out


@pytest.fixture(scope="session")
def cli_stats(cli_track):
    """`ptv stats` of that tracks.h5."""
    out = cli_track.parent / "stats"
    run_ptv("stats", cli_track / "tracks.h5", "-q", "-o", out)
    return json.loads((out / "stats.json").read_text()), out
