"""The HDF5 files the commands write, read with h5py: the H5MD 1.1 layout the
standard requires (https://www.nongnu.org/h5md/h5md.html), and the tracks
reconstructed from tracks.h5's slots as docs/io.md says."""
import json
import re

import numpy as np
import pytest

import ptv
from conftest import read_csv_table, run_ptv

h5py = pytest.importorskip("h5py")

SI = {"m", "Ang", "L", "s", "Hz", "kg", "g", "u", "N", "dyn", "Pa", "bar", "atm", "poise", "J", "cal", "erg", "eV",
      "W", "K", "mol", "A", "C", "V", "cd", "rad", "degree", "pi", "kB", "Nav", "c", "e"}
PREFIXES = ["E", "P", "T", "G", "M", "k", "h", "da", "d", "c", "m", "u", "n", "p", "f", "a"]


def unit_ok(unit):
    """The units module's notation: space-separated factors, at most one number (first),
    SI symbols (with prefix) each once, optional signed non-zero integer power."""
    seen = set()
    for k, tok in enumerate(unit.split(" ")):
        if re.fullmatch(r"\d+(\.\d+)?([+-]\d+)?", tok):
            if k:
                return False
            continue
        m = re.fullmatch(r"([A-Za-z]+)([+-][1-9]\d*)?", tok)
        if not m:
            return False
        sym = m.group(1)
        if not (sym in SI or any(sym.startswith(p) and sym[len(p):] in SI for p in PREFIXES)) or sym in seen:
            return False
        seen.add(sym)
    return True


def is_fixed_string_attr(obj, name):
    tid = obj.attrs.get_id(name).get_type()
    return isinstance(tid, h5py.h5t.TypeStringID) and not tid.is_variable_str()


def check_element(where, g, in_particles):
    """A time-dependent H5MD element: step Integer [n] increasing, time [n] non-decreasing, value [n, ...]."""
    problems = []
    if "step" not in g or "value" not in g:
        return ["%s: time-dependent element needs step and value" % where]
    step, value = g["step"], g["value"]
    if step.dtype.kind not in "iu":
        problems.append("%s/step: not Integer" % where)
    if step.shape == ():
        return problems
    if len(step.shape) != 1 or step.shape[0] != value.shape[0]:
        problems.append("%s: step %s and value %s do not match" % (where, step.shape, value.shape))
    s = step[()]
    if np.any(np.diff(s) <= 0):
        problems.append("%s/step: not increasing" % where)
    if "time" in g:
        t = g["time"]
        if t.shape != step.shape or np.any(np.diff(t[()]) < 0):
            problems.append("%s/time: shape or order" % where)
    if in_particles and len(value.shape) < 2:
        problems.append("%s/value: no particle dimension" % where)
    return problems


def h5md_problems(path):
    problems = []
    with h5py.File(path, "r") as f:
        h = f.get("h5md")
        if h is None:
            return ["/h5md missing"]
        if list(h.attrs.get("version", [])) != [1, 1] or h.attrs["version"].dtype.kind not in "iu":
            problems.append("/h5md@version is not Integer [1, 1]")
        for grp, names in (("author", ["name"]), ("creator", ["name", "version"])):
            if grp not in h:
                problems.append("/h5md/%s missing" % grp)
                continue
            for n in names:
                if n not in h[grp].attrs or not is_fixed_string_attr(h[grp], n):
                    problems.append("/h5md/%s@%s: not a fixed-length string" % (grp, n))
        units = h.get("modules/units")
        if units is not None:
            if list(units.attrs.get("version", [])) != [1, 0]:
                problems.append("/h5md/modules/units@version")
            if "system" not in units.attrs:
                problems.append("/h5md/modules/units@system missing")
        unit_attrs = []
        f.visititems(lambda name, obj: unit_attrs.append((name, obj.attrs["unit"])) if "unit" in obj.attrs else None)
        if unit_attrs and units is None:
            problems.append("unit attributes without the units module")
        for name, u in unit_attrs:
            u = u.decode() if isinstance(u, bytes) else u
            if not unit_ok(u):
                problems.append("/%s@unit %r" % (name, u))
        for gname, g in f.get("particles", {}).items():
            box = g.get("box")
            if box is None:
                problems.append("/particles/%s/box missing" % gname)
                continue
            dim = box.attrs.get("dimension")
            if dim is None or np.shape(dim) != () or not np.issubdtype(np.asarray(dim).dtype, np.integer):
                problems.append("/particles/%s/box@dimension is not an Integer scalar" % gname)
            bnd = box.attrs.get("boundary")
            if bnd is None or len(bnd) != dim or not is_fixed_string_attr(box, "boundary"):
                problems.append("/particles/%s/box@boundary" % gname)
            for ename, e in g.items():
                if ename != "box" and isinstance(e, h5py.Group):
                    problems += check_element("/particles/%s/%s" % (gname, ename), e, True)
            pos = g.get("position/value")
            if pos is not None and pos.shape[2:] != (dim,):
                problems.append("position/value is not [n][N][D]")
        def observables(where, g):
            out = []
            for name, o in g.items():
                if isinstance(o, h5py.Dataset):
                    if name in ("step", "time"):
                        out.append("%s/%s: step/time outside an element" % (where, name))
                elif "value" in o or "step" in o:
                    out += check_element("%s/%s" % (where, name), o, False)
                else:
                    out += observables("%s/%s" % (where, name), o)
            return out
        if "observables" in f:
            problems += observables("/observables", f["observables"])
    return problems


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim") / "run"
    run_ptv("simulate", ptv_scene(), "--max-time-s", "0.3", "-q", "-o", out)
    return out


def ptv_scene():
    from conftest import SOURCE
    return SOURCE / "sample_data" / "scenes" / "demo_small.toml"


def test_the_checker_catches_what_the_standard_forbids(tmp_path):
    bad = tmp_path / "bad.h5"
    with h5py.File(bad, "w") as f:
        f.create_group("h5md").attrs["version"] = [1, 0]
        box = f.create_group("particles/grains/box")
        box.attrs["dimension"] = [2]
        f["particles/grains/position/value"] = np.zeros((3, 1, 2))
        f["particles/grains/position/step"] = [0, 2, 1]
        f["observables/loadcell/time"] = [0.0, 1.0]
        f["observables/phi"] = 0.8
        f["observables/phi"].attrs["unit"] = "mm2"
    p = "\n".join(h5md_problems(bad))
    for expected in ("@version", "author missing", "dimension is not an Integer scalar", "boundary",
                     "step: not increasing", "loadcell/time: step/time outside", "units module", "'mm2'"):
        assert expected in p, (expected, p)
    assert unit_ok("mm+2 s-2") and unit_ok("mm s-1") and unit_ok("1") and not unit_ok("px") and not unit_ok("mm2")


def test_tracks_and_stats_files_follow_h5md(cli_track, cli_stats):
    assert h5md_problems(cli_track / "tracks.h5") == []
    assert h5md_problems(cli_stats[1] / "stats.h5") == []


def test_simulate_file_follows_h5md(simulated):
    assert h5md_problems(simulated / "trajectories.h5") == []
    with h5py.File(simulated / "trajectories.h5", "r") as f:
        exited = f["observables/exited"]
        assert exited["value"][()].tolist() == list(range(1, exited["value"].shape[0] + 1))
        assert f["observables/loadcell_mass/value"].attrs["unit"] == "g"
    csv = read_csv_table(simulated / "loadcell.csv")
    with h5py.File(simulated / "trajectories.h5", "r") as f:
        np.testing.assert_array_equal(f["observables/loadcell_mass/time"][()], csv["time_s"])
        np.testing.assert_array_equal(f["observables/loadcell_mass/value"][()], csv["mass_g"])


def tracks_from_slots(path):
    """docs/io.md's recipe: a slot holds one particle at a time, id/value says which
    (-1: empty), so rows are (frame, id/value[f, s], position/value[f, s])."""
    with h5py.File(path, "r") as f:
        g = f["particles/grains"]
        ids = g["id/value"][()]
        pos = g["position/value"][()]
        step = g["position/step"][()]
        time = g["position/time"][()]
    fi, si = np.nonzero(ids >= 0)
    order = np.lexsort((ids[fi, si], step[fi]))
    fi, si = fi[order], si[order]
    return {"frame": step[fi], "particle": ids[fi, si], "time_s": time[fi], "x_mm": pos[fi, si, 0],
            "y_mm": pos[fi, si, 1]}, ids


def test_tracks_h5_slots_give_back_the_commands_tracks(cli_track):
    rebuilt, ids = tracks_from_slots(cli_track / "tracks.h5")
    csv = read_csv_table(cli_track / "tracks.csv")
    for name in ("frame", "particle", "time_s", "x_mm", "y_mm"):
        np.testing.assert_array_equal(rebuilt[name], csv[name], err_msg=name)
    # Slots are reused: some hold more than one particle over the run, which is
    # why a track is followed by its id, not by its slot.
    per_slot = [len(set(ids[:, s][ids[:, s] >= 0])) for s in range(ids.shape[1])]
    assert max(per_slot) >= 2
    assert ids.shape[1] < len(np.unique(csv["particle"]))
    # ptv.read_h5md does the same
    t = ptv.read_h5md(cli_track / "tracks.h5")
    for name in ("frame", "particle", "time_s", "x_mm", "y_mm"):
        np.testing.assert_array_equal(t[name].to_numpy(dtype=float), csv[name], err_msg=name)
    np.testing.assert_array_equal(t["x"].to_numpy(), csv["x"])
    params = json.loads((cli_track / "run.json").read_text())
    assert t.calibration == params["calibration"]
