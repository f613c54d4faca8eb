"""A campaign file (sample_data/campaigns/*.yaml, docs/campaigns.md) as a list of runs.

A campaign names a base scene and a grid of scene keys for `ptv simulate --set`
(every combination is one DEM run), and/or a list of footage runs. Each run
gets a folder named by its parameters: circle_W25_L30_seed2. Errors name the
campaign file, the key and the value, and stop the workflow before any run.
Python standard library only (the workflow runs it inside Snakemake), and
PyYAML (Snakemake's own YAML reader) to find duplicate keys.
"""
from __future__ import annotations

import collections
import itertools
import json
import math
import os
import re
import shlex

# Short names of the keys that name a run folder; other keys use their last part.
ALIASES = {"obstacle.shape": "", "exit.width_mm": "W", "obstacle.height_mm": "L", "seed": "seed"}
NAME_ORDER = ["obstacle.shape", "exit.width_mm", "obstacle.height_mm", "seed"]
TOP_KEYS = {"name", "output", "ptv", "dem", "footage", "figures", "beverloo"}
DEM_KEYS = {"scene", "grid", "set", "runs", "threads", "runtime_min", "mem_mb", "min_runs", "max_runs", "ci_width",
            "seed_step"}
FOOTAGE_KEYS = {"name", "path", "config", "shape", "W_mm", "L_mm", "loadcell", "outcome", "flags"}
SHAPES = {"none", "circle", "triangle", "inverted_triangle", "bar"}
KEY_RE = re.compile(r"^[A-Za-z0-9_]+(\.[A-Za-z0-9_]+)*$")
# The most runs a campaign may ask for: a grid past it is a typo (a 1M-run grid is
# never meant), refused with its count before anything is expanded.
MAX_RUNS = 100_000


class CampaignError(ValueError):
    pass


def quoted(v, limit: int = 200) -> str:
    """A value for a message: its repr, at most `limit` characters, saying how much was left out."""
    text = repr(v)
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text) - limit} more characters)"


def value_text(v) -> str:
    """A YAML value as ptv simulate --set reads it (TOML, or a bare word)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(int(v)) if v.is_integer() and abs(v) < 1e15 else repr(v)
    if isinstance(v, str):
        return v
    raise CampaignError(f"value {quoted(v)}: expected a number, true/false or a word")


def name_part(key: str, v) -> str:
    text = value_text(v)
    alias = ALIASES.get(key, key.split(".")[-1] + "-")
    return f"{alias}{text}"


class Run:
    def __init__(self, sets: dict):
        self.sets = dict(sets)
        keys = [k for k in NAME_ORDER if k in self.sets] + sorted(k for k in self.sets if k not in NAME_ORDER)
        self.name = "_".join(name_part(k, self.sets[k]) for k in keys) or "base"
        if not re.fullmatch(r"[A-Za-z0-9_.+=-]+", self.name):
            raise CampaignError(f"run name {quoted(self.name)} from {self.sets}: use numbers and plain words as values")

    def set_flags(self) -> str:
        return " ".join("--set " + shlex.quote(f"{k}={value_text(v)}") for k, v in self.sets.items())


class Footage:
    def __init__(self, entry: dict, where: str):
        if not isinstance(entry, dict):
            raise CampaignError(f"{where}: expected a mapping (path, name, ...), got {quoted(entry)}")
        unknown = set(entry) - FOOTAGE_KEYS
        if unknown:
            raise CampaignError(f"{where}: unknown key(s) {sorted(map(str, unknown))} (known: {sorted(FOOTAGE_KEYS)})")
        if "path" not in entry:
            raise CampaignError(f"{where}: 'path' is required")
        self.path = entry["path"]
        self.config = entry.get("config")
        self.shape = entry.get("shape", "none")
        if self.shape not in SHAPES:
            raise CampaignError(f"{where}: shape = {quoted(self.shape)}: expected one of {sorted(SHAPES)}")
        self.W_mm = entry.get("W_mm")
        self.L_mm = entry.get("L_mm")
        for k in ("W_mm", "L_mm"):
            v = entry.get(k)
            if v is not None and (not isinstance(v, (int, float)) or isinstance(v, bool) or not 0 < v < math.inf):
                raise CampaignError(f"{where}: {k} = {quoted(v)}: must be a positive number (mm)")
        self.loadcell = entry.get("loadcell")
        self.outcome = entry.get("outcome")
        self.flags = entry.get("flags", "")
        if not isinstance(self.flags, str):
            raise CampaignError(f"{where}: flags = {quoted(self.flags)}: expected the flags as one string")
        try:  # words, each quoted again: flags are arguments of ptv analyze, never shell code
            self.flag_words = shlex.split(self.flags)
        except ValueError as e:
            raise CampaignError(f"{where}: flags = {quoted(self.flags)}: {e}") from None
        self.name = entry.get("name") or os.path.splitext(os.path.basename(str(self.path).rstrip("/")))[0]
        if not re.fullmatch(r"[A-Za-z0-9_.+=-]+", self.name):
            raise CampaignError(f"{where}: name = {quoted(self.name)}: letters, digits and _ . + = - only")

    def stats_flags(self) -> str:
        f = [f"--shape {self.shape}"]
        if self.W_mm is not None:
            f.append(f"--exit-width-mm {self.W_mm}")
        if self.L_mm is not None:
            f.append(f"--obstacle-height-mm {self.L_mm}")
        if self.config:
            f.append("--config " + shlex.quote(str(self.config)))
        f += [shlex.quote(w) for w in self.flag_words]
        return " ".join(f)


class Campaign:
    def __init__(self, config: dict, source: str, base_dir: str, ptv_base_dir: str | None = None):
        self.source = source
        where = source
        unknown = set(config) - TOP_KEYS
        if unknown:
            raise CampaignError(f"{where}: unknown key(s) {sorted(map(str, unknown))} (known: {sorted(TOP_KEYS)})")
        self.name = str(config.get("name", "campaign"))
        self.output = str(config.get("output", os.path.join("out", "campaigns", self.name)))
        if not self.output.strip() or os.path.abspath(self.output) == os.path.abspath(os.sep):
            # "" put every output under the filesystem root ("/runs/...")
            raise CampaignError(f"{where}: output = {quoted(self.output)}: must name a folder (not empty, not /)")
        self.base_dir = base_dir
        self.ptv = self._command(config.get("ptv", "ptv"), ptv_base_dir or base_dir, where)
        self.runs: list[Run] = []
        self.scene = None
        self.threads = 1
        self.runtime_min = 120
        self.mem_mb = 2000
        # Adaptive seeds (dem.min_runs): each grid point's runs, seeds 1..max_runs in order.
        self.points: dict[str, list[Run]] = {}
        self.min_runs = self.max_runs = self.seed_step = 0
        self.ci_width = 1.0
        dem = config.get("dem")
        if dem is not None:
            self._read_dem(dem, f"{where}: dem")
        footage = config.get("footage") or []
        if not isinstance(footage, list):
            raise CampaignError(f"{where}: footage: expected a list of footage runs, got {quoted(footage)}")
        self.footage = [Footage(e, f"{where}: footage[{i}]") for i, e in enumerate(footage)]
        for i, f in enumerate(self.footage):  # paths of the campaign file are relative to it
            for attr in ("path", "config", "loadcell"):
                v = getattr(f, attr)
                if v:
                    setattr(f, attr, self.path(str(v)))
                    if not os.path.exists(getattr(f, attr)):
                        raise CampaignError(f"{where}: footage[{i}]: {attr} = {quoted(v)}: no such file ({getattr(f, attr)})")
        names = [r.name for r in self.runs] + [f.name for f in self.footage]
        dup = {n for n, k in collections.Counter(names).items() if k > 1}
        if dup:
            raise CampaignError(f"{where}: two runs share the folder name(s) {sorted(dup)}")
        if not names:
            raise CampaignError(f"{where}: no runs (give dem.grid, dem.runs or footage)")
        self.figures = config.get("figures") or {}
        self._check_options("figures", self.figures, {"W_mm", "pdf_L_mm"}, where)
        self.beverloo = config.get("beverloo")
        if self.beverloo is not None and not isinstance(self.beverloo, bool):
            self._check_options("beverloo", self.beverloo, {"shape"}, where)
            if self.beverloo.get("shape", "none") not in SHAPES:
                raise CampaignError(f"{where}: beverloo: shape = {quoted(self.beverloo['shape'])}: "
                                    f"expected one of {sorted(SHAPES)}")

    @staticmethod
    def _check_options(label: str, table, keys: set, where: str):
        """figures / beverloo: a mapping of known keys; numbers positive."""
        if not isinstance(table, dict):
            raise CampaignError(f"{where}: {label}: expected a mapping, got {quoted(table)}")
        unknown = set(table) - keys
        if unknown:
            raise CampaignError(f"{where}: {label}: unknown key(s) {sorted(map(str, unknown))} (known: {sorted(keys)})")
        for k, v in table.items():
            if k.endswith("_mm") and (not isinstance(v, (int, float)) or isinstance(v, bool) or not 0 < v < math.inf):
                raise CampaignError(f"{where}: {label}: {k} = {quoted(v)}: must be a positive number (mm)")

    @staticmethod
    def _command(v, base_dir: str, where: str) -> str:
        """The ptv command: a bare name is looked up on PATH, a path is relative to base_dir."""
        if not isinstance(v, str) or not v.strip():
            raise CampaignError(f"{where}: ptv = {quoted(v)}: must name the ptv command (a name on PATH or a path)")
        return v if "/" not in v or os.path.isabs(v) else os.path.normpath(os.path.join(base_dir, v))

    def path(self, p: str) -> str:
        """A path of the campaign file: relative paths are relative to the campaign file."""
        if "\0" in p:
            raise CampaignError(f"{self.source}: path {quoted(p)}: holds a NUL byte")
        return p if os.path.isabs(p) else os.path.normpath(os.path.join(self.base_dir, p))

    def _read_dem(self, dem: dict, where: str):
        if not isinstance(dem, dict):
            raise CampaignError(f"{where}: expected a mapping")
        unknown = set(dem) - DEM_KEYS
        if unknown:
            raise CampaignError(f"{where}: unknown key(s) {sorted(map(str, unknown))} (known: {sorted(DEM_KEYS)})")
        if "scene" not in dem:
            raise CampaignError(f"{where}: 'scene' (the base scene file) is required")
        self.scene = self.path(str(dem["scene"]))
        if not os.path.isfile(self.scene):
            raise CampaignError(f"{where}: scene = {quoted(dem['scene'])}: no such file ({self.scene})")
        for k in ("threads", "runtime_min", "mem_mb"):
            if k in dem:
                v = dem[k]
                if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                    raise CampaignError(f"{where}: {k} = {quoted(v)}: must be an integer >= 1")
                setattr(self, k, v)
        self._read_adaptive(dem, where)
        common = dem.get("set") or {}
        grid = dem.get("grid") or {}
        extra_runs = dem.get("runs") or []
        if not isinstance(extra_runs, list):
            raise CampaignError(f"{where}: runs: expected a list of mappings of scene keys, got {quoted(extra_runs)}")
        tables = [("set", common), ("grid", grid)] + [(f"runs[{i}]", r) for i, r in enumerate(extra_runs)]
        for label, table in tables:
            if not isinstance(table, dict):
                raise CampaignError(f"{where}: {label}: expected a mapping of scene keys, got {quoted(table)}")
            for k in table:  # a key read as a number (1:) is no scene key, and sorts with no name
                if not isinstance(k, str) or not KEY_RE.match(k):
                    raise CampaignError(f"{where}: {label}: {quoted(k)} is not a dotted scene key")
        for k, values in grid.items():
            if not isinstance(values, list) or not values:
                raise CampaignError(f"{where}: grid: {k} = {quoted(values)}: expected a non-empty list")
            for v in values:
                value_text(v)
        asked = (math.prod(len(v) for v in grid.values()) if grid else 0) + len(extra_runs)
        asked = max(asked, 1) * max(self.max_runs, 1)
        if asked > MAX_RUNS:
            raise CampaignError(f"{where}: the grid asks for {asked} runs (at most {MAX_RUNS}): "
                                f"{' x '.join(f'{k} {len(v)}' for k, v in grid.items())}"
                                f"{f' + {len(extra_runs)} runs' if extra_runs else ''}"
                                f"{f' x max_runs {self.max_runs}' if self.max_runs else ''}")
        seen = set()
        point_runs = []  # per adaptive point, its runs (renamed below)
        def add_one(sets):
            run = Run(sets)
            if run.name in seen:
                return None
            seen.add(run.name)
            self.runs.append(run)
            return run
        def add(sets):
            # Without an obstacle its height and size do nothing: one run, not one per L.
            if sets.get("obstacle.shape") == "none":
                sets = {k: v for k, v in sets.items() if k not in ("obstacle.height_mm", "obstacle.size")}
            if not self.min_runs:
                add_one(sets)
                return
            if "seed" in sets:
                raise CampaignError(f"{where}: with min_runs the workflow chooses the seeds (1, 2, ...): "
                                    f"drop 'seed' from grid, set and runs ({sets})")
            runs = [add_one({**sets, "seed": k}) for k in range(1, self.max_runs + 1)]
            if runs[0] is not None:
                point_runs.append(runs)
        keys = list(grid)
        if keys:
            for combo in itertools.product(*(grid[k] for k in keys)):
                sets = dict(zip(keys, combo))
                add({**{k: v for k, v in common.items() if k not in sets}, **sets})
        for extra in extra_runs:
            add({**common, **extra})
        self.common = common
        if not self.runs:
            add(dict(common))
        # Keys of the common set that are not varied do not name the folders.
        for r in self.runs:
            varied = {k: v for k, v in r.sets.items() if k not in common or common[k] != v or k in grid}
            r.name = Run(varied).name if varied else "base"
        for runs in point_runs:
            point = {k: v for k, v in runs[0].sets.items() if k != "seed" and (k not in common or k in grid)}
            self.points[Run(point).name if point else "base"] = runs

    def _read_adaptive(self, dem: dict, where: str):
        """min_runs, max_runs, ci_width, seed_step: seeds added where the clog fraction is uncertain."""
        keys = [k for k in ("min_runs", "max_runs", "ci_width", "seed_step") if k in dem]
        if not keys:
            return
        if "min_runs" not in dem:
            raise CampaignError(f"{where}: {keys} need min_runs (seeds per point to start with)")
        for k in ("min_runs", "max_runs", "seed_step"):
            v = dem.get(k, dem["min_runs"] if k != "seed_step" else None)
            if v is None:
                continue
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise CampaignError(f"{where}: {k} = {quoted(v)}: must be an integer >= 1")
            setattr(self, k, v)
        if self.max_runs < self.min_runs:
            raise CampaignError(f"{where}: max_runs = {self.max_runs} < min_runs = {self.min_runs}")
        self.seed_step = dem.get("seed_step", self.min_runs)
        w = dem.get("ci_width", 0.0 if self.max_runs == self.min_runs else None)
        if w is None:
            raise CampaignError(f"{where}: ci_width (the widest 95 % interval of the clog fraction to accept) is "
                                f"required when max_runs > min_runs")
        if not isinstance(w, (int, float)) or isinstance(w, bool) or not 0 <= w <= 1:
            raise CampaignError(f"{where}: ci_width = {quoted(w)}: must be a number in [0, 1]")
        self.ci_width = float(w)


def load(config: dict, configfiles: list) -> Campaign:
    """The campaign of Snakemake's config (its --configfile files, then its --config values).

    Paths in a campaign file are relative to that file, `ptv` too (relative to the
    last file that gives it); a `ptv` given with --config is relative to the working
    directory (Snakemake's --directory)."""
    files = {f: refuse_duplicate_keys(f) for f in configfiles}
    source = configfiles[-1] if configfiles else "(--config)"
    base_dir = os.path.dirname(os.path.abspath(source)) if configfiles else os.getcwd()
    ptv_base_dir = os.getcwd()
    for f, doc in files.items():
        if isinstance(doc, dict) and "ptv" in doc and doc["ptv"] == config.get("ptv"):
            ptv_base_dir = os.path.dirname(os.path.abspath(f))
    return Campaign(config, source, base_dir, ptv_base_dir)


def refuse_duplicate_keys(path: str):
    """The YAML file, parsed; refused if a key is given twice in one mapping (YAML resolves
    it silently to the last)."""
    import yaml  # Snakemake's own YAML reader (PyYAML), there wherever Snakemake is

    class Loader(yaml.SafeLoader):
        pass

    def mapping(loader, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = loader.construct_object(key_node, deep=deep)
            try:
                hash(key)
            except TypeError:
                continue  # a list as a key: PyYAML refuses it itself
            line = key_node.start_mark.line + 1
            if key in seen:
                raise CampaignError(f"{path}:{line}: key {quoted(str(key)[:200])} given twice (first on line {seen[key]})")
            seen[key] = line
        return yaml.SafeLoader.construct_mapping(loader, node, deep)

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    try:
        with open(path, encoding="utf-8") as f:
            return yaml.load(f, Loader=Loader)
    except CampaignError:
        raise
    except (OSError, UnicodeDecodeError, yaml.YAMLError, RecursionError) as e:
        raise CampaignError(f"{path}: {quoted(str(e), 400)}") from None
    except Exception as e:  # noqa: BLE001 - PyYAML's own bugs (!!int on an empty scalar: IndexError)
        raise CampaignError(f"{path}: not YAML that PyYAML can read ({type(e).__name__}: {e})") from None


def window_flags(summary_path: str) -> str:
    """--t-min-s/--t-max-s of a run's longest flow window (no clog, kick or emptying inside it)."""
    with open(summary_path) as f:
        s = json.load(f)
    w = s.get("flow_windows") or []
    if not w:
        raise SystemExit(f"{summary_path}: no flow window (the run never flowed)")
    longest = max(w, key=lambda x: x["t1_s"] - x["t0_s"])
    return f"--t-min-s {longest['t0_s']!r} --t-max-s {longest['t1_s']!r}"


Z95 = 1.959963984540054


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """95 % Wilson score interval of k/n (the formula of ptv clogmap, libptv/flow/src/runs.cpp)."""
    if n <= 0 or not 0 <= k <= n:
        raise ValueError(f"wilson: needs 0 <= k <= n, n > 0; got k = {k}, n = {n}")
    centre = (k + z * z / 2) / (n + z * z)
    half = z * math.sqrt(k * (n - k) / n + z * z / 4) / (n + z * z)
    return (0.0 if k == 0 else max(0.0, centre - half), 1.0 if k == n else min(1.0, centre + half))


def decide(n: int, summaries: list, max_runs: int, ci_width: float, step: int) -> dict:
    """After n runs of a point: its clog fraction, interval, and whether to add seeds."""
    k = 0
    for path in summaries:
        with open(path) as f:
            k += bool(json.load(f).get("clogs"))
    lo, hi = wilson(k, n)
    done = hi - lo <= ci_width or n >= max_runs
    return {"n": n, "k_clogged": k, "p": k / n, "ci95_wilson": [lo, hi], "width": hi - lo, "ci_width": ci_width,
            "done": done, "next": None if done else min(max_runs, n + step)}


if __name__ == "__main__":
    import sys
    if len(sys.argv) == 3 and sys.argv[1] == "window":
        print(window_flags(sys.argv[2]))
    elif len(sys.argv) >= 7 and sys.argv[1] == "decide":
        out, n, max_runs, width, step = sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
        sims = sys.argv[7:]
        if len(sims) != n:
            raise SystemExit(f"decide: {len(sims)} run folders for n = {n}")
        d = decide(n, [os.path.join(s, "summary.json") for s in sims], max_runs, width, step)
        with open(out + ".tmp", "w") as f:
            json.dump(d, f, indent=1)
        os.replace(out + ".tmp", out)
        print(json.dumps(d))
    else:
        raise SystemExit("usage: campaign.py window SUMMARY.json | decide OUT.json N MAX_RUNS CI_WIDTH STEP SIM_DIR...")
