"""Early clogs per (shape, fill) from a campaign's runs (sample_data/campaigns/early_clog*.yaml).

    python3 bench/dem/early_clog_table.py OUT/campaigns/early_clog_local [EARLY_S [MAX_SEED]]

Reads each OUT/runs/*/sim/summary.json (seeds <= MAX_SEED only, when given: complete
blocks of seeds when a campaign was cut short). A run clogged early when its first clog formed
(the last grain out before it) within EARLY_S (1 s) of the opening. Per (shape, fill):
n, early k/n with the 95 % Wilson interval (workflow/scripts/campaign.py, the formula of
ptv clogmap), any clog within the run, grains out (mean, sd), phi in region A over the flow
windows (summary.json, mean and sd over the runs that have it). Then pour against lattice
per shape and pooled over shapes: Fisher's exact test (two-sided, conditional on the
margins) of the early-clog counts. Then, from each run's stats/stats.json (ptv stats over
its longest flow window; runs that flowed), per (shape, fill): mean |psi6| in region A
(mean and sd over runs) and the alternate flow: switches observed against the null
model's (summed over runs; sd of the sum = sqrt of the summed null variances; where a
stats.json predates the null model, it is re-done here from the per-bin counts).
Standard library only.
"""
import glob
import json
import math
import os
import random
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflow", "scripts"))
import campaign  # noqa: E402  (wilson)


def fisher_two_sided(a, b, c, d):
    """p of the 2x2 table [[a, b], [c, d]]: sum of the hypergeometric probabilities <= the observed one."""
    n1, n2, k = a + b, c + d, a + c
    def p(x):
        return math.comb(n1, x) * math.comb(n2, k - x) / math.comb(n1 + n2, k)
    observed = p(a)
    lo, hi = max(0, k - n2), min(k, n1)
    return min(1.0, sum(p(x) for x in range(lo, hi + 1) if p(x) <= observed * (1 + 1e-9)))


def main(out, early_s, max_seed):
    rows = {}
    for path in sorted(glob.glob(os.path.join(out, "runs", "*", "sim", "summary.json"))):
        with open(path) as f:
            s = json.load(f)
        if s["seed"] > max_seed:
            continue
        shape = s["run"]["obstacle_shape"]
        fill = s.get("fill_method") or ("lattice" if "method-lattice" in path else "pour")
        clogs = s.get("clogs") or []
        r = rows.setdefault((shape, fill), {"n": 0, "early": 0, "clog": 0, "out": [], "phi": []})
        r["n"] += 1
        r["clog"] += bool(clogs)
        r["early"] += bool(clogs) and clogs[0]["last_exit_s"] <= early_s
        r["out"].append(s["n_grains"] - clogs[0]["grains_left"] if clogs else s["n_exited"])
        if s.get("phi") is not None:
            r["phi"].append(s["phi"])
    print(f"| shape | fill | n | early clog (<= {early_s:g} s) k/n [95 % Wilson] | any clog in the run | grains out, mean (sd) | phi region A, mean (sd), n |")
    print("|---|---|---|---|---|---|---|")
    for (shape, fill), r in sorted(rows.items()):
        lo, hi = campaign.wilson(r["early"], r["n"])
        sd = statistics.stdev(r["out"]) if len(r["out"]) > 1 else float("nan")
        phi = (f"{statistics.mean(r['phi']):.3f} ({statistics.stdev(r['phi']):.3f}), {len(r['phi'])}"
               if len(r["phi"]) > 1 else "-")
        print(f"| {shape} | {fill} | {r['n']} | {r['early']}/{r['n']} [{lo:.2f}, {hi:.2f}] | {r['clog']}/{r['n']} | "
              f"{statistics.mean(r['out']):.0f} ({sd:.0f}) | {phi} |")
    print()
    shapes = sorted({s for s, _ in rows})
    pooled = [0, 0, 0, 0]
    for shape in shapes + ["pooled"]:
        if shape == "pooled":
            a, b, c, d = pooled
        else:
            p, l = rows.get((shape, "pour")), rows.get((shape, "lattice"))
            if not p or not l:
                continue
            a, b, c, d = p["early"], p["n"] - p["early"], l["early"], l["n"] - l["early"]
            pooled = [x + y for x, y in zip(pooled, (a, b, c, d))]
        print(f"{shape}: pour {a}/{a + b}, lattice {c}/{c + d}; Fisher exact two-sided p = {fisher_two_sided(a, b, c, d):.3f}")
    order_and_alternation(out, max_seed)


def count_switches(share, h):
    """Side changes of a share series (None: empty bin) under the hysteresis rule of alternation.hpp."""
    side, n = 0, 0
    for v in share:
        if v is None:
            continue
        now = 1 if v > 0.5 + h else (-1 if v < 0.5 - h else side)
        n += side != 0 and now != side
        side = now
    return n


def null_switches(a, replicas=400, seed=1):
    """The null model of alternation.hpp re-done here (independent code, Python's RNG): mean, sd."""
    rng = random.Random(seed)
    q = a["n_left"] / (a["n_left"] + a["n_right"])
    counts = []
    for _ in range(replicas):
        share = []
        for l, r in zip(a["left"], a["right"]):
            n = l + r
            share.append(None if n == 0 else sum(rng.random() < q for _ in range(n)) / n)
        counts.append(count_switches(share, a["hysteresis"]))
    return statistics.mean(counts), statistics.pstdev(counts)


def order_and_alternation(out, max_seed):
    groups = {}
    for path in sorted(glob.glob(os.path.join(out, "runs", "*", "stats", "stats.json"))):
        with open(path) as f:
            st = json.load(f)
        if st["run"].get("seed", 0) > max_seed:
            continue
        fill = "lattice" if "method-lattice" in path else "pour"
        g = groups.setdefault((st["run"]["obstacle_shape"], fill), {"psi6": [], "phi": [], "obs": 0, "null": 0.0,
                                                                     "var": 0.0, "n_alt": 0})
        if st.get("psi6_abs") is not None:
            g["psi6"].append(st["psi6_abs"])
            g["phi"].append(st["phi"])
        a = st.get("alternation")
        if a and a["n_left"] + a["n_right"] > 0:
            # stats.json of ptv before the null model lacks it: computed here from the per-bin counts.
            mean, sd = ((a["null_switches_mean"], a["null_switches_sd"] or 0.0) if a.get("null_switches_mean") is not None
                        else null_switches(a))
            g["obs"] += a["n_switches"]
            g["null"] += mean
            g["var"] += sd ** 2
            g["n_alt"] += 1
    print()
    print("| shape | fill | runs with stats | mean \\|psi6\\| in A (sd) | phi in A (sd) | switches observed | by chance (null mean +- sd) | z |")
    print("|---|---|---|---|---|---|---|---|")
    for (shape, fill), g in sorted(groups.items()):
        n = len(g["psi6"])
        psi6 = f"{statistics.mean(g['psi6']):.3f} ({statistics.stdev(g['psi6']):.3f})" if n > 1 else "-"
        phi = f"{statistics.mean(g['phi']):.3f} ({statistics.stdev(g['phi']):.3f})" if n > 1 else "-"
        sd = math.sqrt(g["var"])
        z = f"{(g['obs'] - g['null']) / sd:.1f}" if sd > 0 else "-"
        print(f"| {shape} | {fill} | {n} | {psi6} | {phi} | {g['obs']} | {g['null']:.1f} +- {sd:.1f} | {z} |")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3, 4):
        raise SystemExit("usage: early_clog_table.py CAMPAIGN_OUT [EARLY_S [MAX_SEED]]")
    main(sys.argv[1], float(sys.argv[2]) if len(sys.argv) >= 3 else 1.0,
         int(sys.argv[3]) if len(sys.argv) == 4 else 10 ** 9)
