"""The runs table of `ptv clogmap` / `ptv beverloo` from the runs' own summaries.

    python3 runs_table.py OUT.csv RUN_SIM_DIR...      (each holding summary.json of ptv simulate)

One row per DEM run: shape, W_mm, L_mm, repeat, outcome, q_g_s, grains_out
(grains out before the first clog: the avalanche size; all grains out when
the run did not clog), clog_last_exit_s (the last grain out before the first
clog, s after opening: when the arch formed), then name, seed, first_clog_s
(when the clog was detected), n_clogs, end_reason for reading. The outcome is the first
clog's kind (the paper stops at the first clog; with unclog kicks the run goes
on, but the diagram is about the first):
    no clog                     -> no_clog
    no_initial_flow             -> no_flow        (the paper's cross)
    exit_arch                   -> clog_exit      (an arch spanning the exit)
    other (no obstacle)         -> clog_exit      (without an obstacle a clog can only be at the exit)
    obstacle_floor              -> clog_obstacle  (held between obstacle and floor)
q_g_s is the summary's flow rate over its flow windows (empty when none).
repeat numbers the runs of one (shape, W, L) in folder-name order.
"""
import csv
import json
import os
import sys

OUTCOME = {"no_initial_flow": "no_flow", "exit_arch": "clog_exit", "other": "clog_exit",
           "obstacle_floor": "clog_obstacle"}


def row(sim_dir):
    path = os.path.join(sim_dir, "summary.json")
    with open(path) as f:
        s = json.load(f)
    run = s.get("run") or {}
    shape = run.get("obstacle_shape", "none")
    W = run.get("exit_width_mm")
    L = run.get("obstacle_height_mm")
    if W is None:
        raise SystemExit(f"{path}: run.exit_width_mm missing")
    clogs = s.get("clogs") or []
    if clogs:
        kind = clogs[0].get("type")
        if kind not in OUTCOME:
            raise SystemExit(f"{path}: clogs[0].type = {kind!r}: unknown clog kind")
        outcome = OUTCOME[kind]
    else:
        outcome = "no_clog"
    q = s.get("q_g_s")
    if clogs:
        grains_out = int(s["n_grains"]) - int(clogs[0]["grains_left"])
    else:
        grains_out = int(s.get("n_exited", 0))
    return {
        "shape": shape, "W_mm": repr(float(W)), "L_mm": "" if shape == "none" or L is None else repr(float(L)),
        "outcome": outcome, "grains_out": grains_out,
        "clog_last_exit_s": "" if not clogs else repr(float(clogs[0]["last_exit_s"])), "q_g_s": "" if q is None or outcome == "no_flow" else repr(float(q)),
        "name": os.path.basename(os.path.dirname(os.path.normpath(sim_dir))), "seed": s.get("seed", ""),
        "first_clog_s": "" if not clogs else repr(float(clogs[0]["time_s"])), "n_clogs": len(clogs),
        "end_reason": s.get("end_reason", ""),
    }


def main(argv):
    if len(argv) < 3:
        raise SystemExit("usage: runs_table.py OUT.csv SIM_DIR...")
    rows = sorted((row(d) for d in argv[2:]), key=lambda r: (r["shape"], float(r["W_mm"]),
                                                              float(r["L_mm"] or "inf"), r["name"]))
    count = {}
    for r in rows:
        k = (r["shape"], r["W_mm"], r["L_mm"])
        r["repeat"] = count.get(k, 0)
        count[k] = r["repeat"] + 1
    cols = ["shape", "W_mm", "L_mm", "repeat", "outcome", "q_g_s", "grains_out", "clog_last_exit_s", "name", "seed", "first_clog_s", "n_clogs",
            "end_reason"]
    tmp = argv[1] + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({c: r[c] for c in cols})
    os.replace(tmp, argv[1])


if __name__ == "__main__":
    main(sys.argv)
