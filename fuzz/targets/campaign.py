#!/usr/bin/env python3
"""Fuzz target of the campaign file reader (workflow/scripts/campaign.py), Python
standard library + PyYAML (Snakemake's YAML reader): libFuzzer does not reach Python,
so this file is its own small coverage-guided fuzzer (line coverage of campaign.py
through sys.settrace; byte, token and line mutations; docs/robustness.md).

An input is a campaign file, read as the Snakefile reads it: YAML (Snakemake refuses
what does not parse or is not a mapping), then campaign.load and the shell words of
every run. It passes when it ends in success or a CampaignError; any other exception,
or more than 10 s, is a finding, saved as ARTIFACT_PREFIX<sha1>.

  campaign.py --seconds 600 --artifact-prefix build-fuzz/fuzz/crash-campaign- WORK CORPUS...
  campaign.py --replay FILE_OR_FOLDER...      # each input must end clean (exit 1 if not)
"""
from __future__ import annotations

import argparse
import hashlib
import os
import random
import signal
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "workflow", "scripts"))
import campaign as C  # noqa: E402

try:
    import yaml
except ImportError:  # no Snakemake here: nothing reads campaign files
    print("SKIP: PyYAML not installed (Debian: python3-yaml, a dependency of snakemake)")
    sys.exit(77)

TOKENS = [b"null", b"~", b"[]", b"{}", b"''", b'""', b"-1", b"0", b"1e308", b"-1e308", b".nan", b".inf", b"true",
          b"4294967297", b"100000", b": ", b"\n  ", b"\n- ", b"- ", b"&a ", b"*a", b"<<: *a\n", b"!!str ", b"!!int ",
          b"!!binary ", b"? ", b"'", b'"', b"#", b"\t", b"\xff", b"\x00", b"/", b"..", b"[1, 2, 3]",
          b"{obstacle.shape: none}"] + [k.encode() + b": " for k in
                                        sorted(C.TOP_KEYS | C.DEM_KEYS | C.FOOTAGE_KEYS)] + \
         [b"obstacle.shape", b"exit.width_mm", b"obstacle.height_mm", b"seed", b"scene.toml", b"frames"]


class Slow(Exception):
    pass


def run_one(data: bytes, where: str):
    """Reads `data` as a campaign file in `where` (which holds scene.toml and frames/)."""
    path = os.path.join(where, "c.yaml")
    with open(path, "wb") as f:
        f.write(data)
    try:
        doc = yaml.safe_load(data)
    except (yaml.YAMLError, RecursionError):
        return  # Snakemake stops at its own parse
    except Exception:  # noqa: BLE001 - PyYAML's own bugs (!!int on an empty scalar: IndexError)
        # Snakemake shows PyYAML's traceback before campaign.py runs; the reader, reached
        # without Snakemake, must still refuse the file cleanly.
        try:
            C.refuse_duplicate_keys(path)
        except C.CampaignError:
            return
        raise

    if not isinstance(doc, dict):
        return  # Snakemake: "config file must be given as JSON or YAML with keys at top level"
    try:
        c = C.load(doc, [path])
        for r in c.runs:
            r.set_flags()
        for ft in c.footage:
            ft.stats_flags()
    except C.CampaignError:
        pass


def clean(data: bytes, where: str) -> str | None:
    """None when the input ends clean, else what escaped."""
    def on_alarm(signum, frame):
        raise Slow("more than 10 s")
    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(10)
    try:
        run_one(data, where)
        return None
    except BaseException as e:  # noqa: BLE001 - every escape is the finding
        if isinstance(e, KeyboardInterrupt):
            raise
        return "".join(traceback.format_exception(type(e), e, e.__traceback__))
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def covered(data: bytes, where: str) -> frozenset:
    """The lines of campaign.py an input runs."""
    lines = set()
    target = C.__file__

    def tracer(frame, event, arg):
        if frame.f_code.co_filename != target:
            return None
        if event == "line":
            lines.add(frame.f_lineno)
        return tracer
    sys.settrace(tracer)
    try:
        clean(data, where)
    finally:
        sys.settrace(None)
    return frozenset(lines)


def mutate(data: bytes, corpus: list, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(7)
        at = rng.randint(0, len(b))
        if op == 0 and b:  # flip a byte
            b[rng.randrange(len(b))] = rng.randrange(256)
        elif op == 1:  # insert a token
            b[at:at] = rng.choice(TOKENS)
        elif op == 2 and b:  # delete a range
            del b[at:at + rng.randint(1, 16)]
        elif op == 3 and b:  # duplicate a range
            s = rng.randrange(len(b))
            b[at:at] = b[s:s + rng.randint(1, 64)]
        elif op == 4:  # duplicate or drop a line
            lines = bytes(b).split(b"\n")
            i = rng.randrange(len(lines))
            lines[i:i + 1] = [lines[i]] * rng.choice([0, 2])
            b = bytearray(b"\n".join(lines))
        elif op == 5 and corpus:  # splice another input
            other = rng.choice(corpus)
            b[at:] = other[rng.randint(0, len(other)):]
        else:  # a number in place of a number
            b[at:at] = str(rng.choice([0, 1, -1, 2 ** 31, 2 ** 63, 10 ** 6, 65536])).encode()
    return bytes(b[:1 << 16])


def inputs(paths: list) -> list:
    out = []
    for p in paths:
        if os.path.isdir(p):
            out += [os.path.join(p, n) for n in sorted(os.listdir(p)) if not n.startswith(".")]
        else:
            out.append(p)
    return out


def workspace() -> str:
    """A folder with what the corpus' campaign files point to: scene.toml, frames/, config.toml, series.csv."""
    d = tempfile.mkdtemp(prefix="fuzz-campaign-")
    for name in ("scene.toml", "config.toml", "series.csv"):
        with open(os.path.join(d, name), "w") as f:
            f.write("# stand-in\n")
    os.mkdir(os.path.join(d, "frames"))
    return d


def replay(paths: list) -> int:
    where, bad = workspace(), 0
    for p in inputs(paths):
        with open(p, "rb") as f:
            err = clean(f.read(), where)
        print(f"{'FAIL' if err else 'ok'}: {p}" + (f"\n{err}" if err else ""))
        bad += err is not None
    print(f"{len(inputs(paths))} input(s), {bad} finding(s)")
    return 1 if bad else 0


def fuzz(seconds: float, prefix: str, work: str, seeds: list) -> int:
    where, rng = workspace(), random.Random(int(os.environ.get("FUZZ_SEED", "23")))
    os.makedirs(work, exist_ok=True)
    corpus, seen, execs, crashes = [], set(), 0, 0
    for p in inputs([work] + seeds):
        with open(p, "rb") as f:
            corpus.append(f.read())
    for d in corpus:
        seen |= covered(d, where)
    start = time.time()
    while time.time() - start < seconds:
        data = mutate(rng.choice(corpus), corpus, rng)
        execs += 1
        err = clean(data, where)
        if err:
            crashes += 1
            name = prefix + hashlib.sha1(data).hexdigest()
            with open(name, "wb") as f:
                f.write(data)
            print(f"finding, saved as {name}:\n{err}", flush=True)
            if crashes >= 20:
                break
            continue
        if execs % 4 == 0:  # coverage of one input in four: settrace is slow
            lines = covered(data, where)
            if not lines <= seen:
                seen |= lines
                corpus.append(data)
                with open(os.path.join(work, hashlib.sha1(data).hexdigest()), "wb") as f:
                    f.write(data)
        if execs % 5000 == 0:
            print(f"#{execs} lines {len(seen)} corpus {len(corpus)} findings {crashes} "
                  f"({time.time() - start:.0f} s)", flush=True)
    print(f"stat::number_of_executed_units: {execs}\nstat::lines_covered: {len(seen)}\n"
          f"stat::corpus: {len(corpus)}\nstat::findings: {crashes}\nstat::seconds: {time.time() - start:.0f}")
    return 1 if crashes else 0


def main() -> int:
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("--seconds", type=float, default=60)
    a.add_argument("--artifact-prefix", default="crash-campaign-")
    a.add_argument("--replay", action="store_true")
    a.add_argument("paths", nargs="+")
    o = a.parse_args()
    if o.replay:
        return replay(o.paths)
    return fuzz(o.seconds, o.artifact_prefix, o.paths[0], o.paths[1:])


if __name__ == "__main__":
    sys.exit(main())
