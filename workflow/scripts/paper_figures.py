"""Seed-averaged figures of a DEM campaign (docs/paper_figures.md).

    python3 paper_figures.py OUTDIR PDF_L_MM W_MM RUN_DIR...   (each with stats/stats.json)

Only the runs at the exit width nearest W_MM (within half a grain: W is
rounded to whole floor spheres) are drawn; the others (a clogging diagram's
other widths) are left out and counted. Per (shape, L): the mean over runs (seeds) of phi and Tgx in region A from
`ptv stats` (each run's longest flow window), error bars = standard error of the mean over
seeds (sd / sqrt(n), n >= 2; with one run, the run's own block standard error).
Writes tgx_vs_L, phi_vs_L, psi6_vs_L (mean |psi6| in region A), phi_vs_tgx, pdf_vx, pdf_vy (PDFs pooled over the
seeds of each shape at L = PDF_L_MM, and the no-obstacle runs), each as
FIG.png + FIG.gp + FIG.dat (gnuplot FIG.gp re-makes the PNG), and points.csv
with every number plotted.
"""
import json
import math
import os
import subprocess
import sys

SHAPE_STYLE = {"none": (7, "black"), "circle": (6, "#0072b2"), "bar": (5, "#d55e00"),
               "triangle": (9, "#009e73"), "inverted_triangle": (11, "#cc79a7")}


def mean_se(values, own_se):
    n = len(values)
    m = sum(values) / n
    if n >= 2:
        sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
        return m, sd / math.sqrt(n), sd
    return m, own_se[0] if own_se and own_se[0] is not None else 0.0, None


def load(run_dir):
    with open(os.path.join(run_dir, "stats", "stats.json")) as f:
        st = json.load(f)
    run = st.get("run") or {}
    return {"dir": run_dir, "shape": run.get("obstacle_shape", "none"), "L": run.get("obstacle_height_mm"),
            "W": run.get("exit_width_mm"), "phi": st.get("phi"), "phi_se": st.get("phi_stderr"),
            "tgx": st.get("tgx_mm2_s2"), "tgx_se": st.get("tgx_stderr_mm2_s2"),
            "psi6": st.get("psi6_abs"), "psi6_se": st.get("psi6_abs_stderr"),
            "pdf_vx": st.get("pdf_vx"), "pdf_vy": st.get("pdf_vy")}


def gnuplot(outdir, name, script):
    with open(os.path.join(outdir, name + ".gp"), "w") as f:
        f.write(script)
    subprocess.run(["gnuplot", name + ".gp"], cwd=outdir, check=True)


HEAD = ('set terminal pngcairo size 800,600 font "DejaVu Sans,12"\nset output "{name}.png"\n'
        'set key outside right top\nset grid\n')


def main(argv):
    if len(argv) < 5:
        raise SystemExit("usage: paper_figures.py OUTDIR PDF_L_MM W_MM RUN_DIR...")
    outdir, pdf_L, want_W = argv[1], float(argv[2]), float(argv[3])
    os.makedirs(outdir, exist_ok=True)
    every = [load(d) for d in argv[4:]]
    widths = sorted({r["W"] for r in every if r["W"] is not None})
    if not widths:
        raise SystemExit("paper_figures.py: no run has an exit width")
    W = min(widths, key=lambda w: abs(w - want_W))
    runs = [r for r in every if r["W"] is not None and abs(r["W"] - W) < 1e-9]
    print(f"W = {W:.4g} mm (asked {want_W:g}): {len(runs)} runs drawn, {len(every) - len(runs)} at other widths left out")
    groups = {}
    for r in runs:
        key = (r["shape"], None if r["shape"] == "none" else r["L"])
        groups.setdefault(key, []).append(r)
    points = []
    for (shape, L), rs in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1] or 1e9)):
        ok = [r for r in rs if r["phi"] is not None and r["tgx"] is not None]
        if not ok:
            continue
        phi, phi_se, phi_sd = mean_se([r["phi"] for r in ok], [r["phi_se"] for r in ok])
        tgx, tgx_se, tgx_sd = mean_se([r["tgx"] for r in ok], [r["tgx_se"] for r in ok])
        with_psi6 = [r for r in ok if r["psi6"] is not None]  # stats.json of older runs have none
        psi6, psi6_se, psi6_sd = (mean_se([r["psi6"] for r in with_psi6], [r["psi6_se"] for r in with_psi6])
                                  if with_psi6 else (None, None, None))
        points.append({"shape": shape, "L_mm": L, "n": len(ok), "phi": phi, "phi_se": phi_se, "phi_sd": phi_sd,
                       "tgx": tgx, "tgx_se": tgx_se, "tgx_sd": tgx_sd, "psi6": psi6, "psi6_se": psi6_se,
                       "psi6_sd": psi6_sd})
    with open(os.path.join(outdir, "points.csv"), "w") as f:
        f.write("shape,L_mm,n_runs,phi,phi_se,phi_sd,tgx_mm2_s2,tgx_se,tgx_sd,psi6_abs,psi6_se,psi6_sd\n")
        for p in points:
            f.write(",".join(str(p[k]) if p[k] is not None else "" for k in
                             ("shape", "L_mm", "n", "phi", "phi_se", "phi_sd", "tgx", "tgx_se", "tgx_sd", "psi6",
                              "psi6_se", "psi6_sd")) + "\n")
    shapes = [s for s in SHAPE_STYLE if any(p["shape"] == s and p["L_mm"] is not None for p in points)]
    none = [p for p in points if p["shape"] == "none"]
    with open(os.path.join(outdir, "series.dat"), "w") as f:
        for s in shapes:
            f.write(f"# {s}: L_mm phi phi_se tgx tgx_se psi6 psi6_se (NaN: no psi6)\n")
            for p in sorted((p for p in points if p["shape"] == s), key=lambda p: p["L_mm"]):
                psi6 = "NaN" if p["psi6"] is None else f"{p['psi6']} {p['psi6_se']}"
                f.write(f"{p['L_mm']} {p['phi']} {p['phi_se']} {p['tgx']} {p['tgx_se']} {psi6}"
                        f"{' NaN' if p['psi6'] is None else ''}\n")
            f.write("\n\n")
    for name, ycol, ecol, ylabel in (("tgx_vs_L", 4, 5, "T_{gx} (mm^2/s^2)"),
                                     ("phi_vs_L", 2, 3, "packing fraction {/Symbol f} in region A"),
                                     ("psi6_vs_L", 6, 7, "mean |{/Symbol y}_6| in region A")):
        if ycol == 6 and not any(p["psi6"] is not None and p["L_mm"] is not None for p in points):
            continue  # no run has psi6 (stats.json from before it existed)
        plots = [f'"series.dat" index {i} using 1:{ycol}:{ecol} with yerrorlines pt {SHAPE_STYLE[s][0]} '
                 f'lc rgb "{SHAPE_STYLE[s][1]}" title "{s.replace("_", " ")}"' for i, s in enumerate(shapes)]
        level = none[0][{4: "tgx", 2: "phi", 6: "psi6"}[ycol]] if none else None
        if level is not None:
            plots.append(f'{level} with lines dt 2 lc rgb "black" title "no obstacle"')
        gnuplot(outdir, name, HEAD.format(name=name) + f'set xlabel "L (mm)"\nset ylabel "{ylabel}"\n'
                f'set title "DEM, W = {W:.3g} mm, mean over seeds, error bars: standard error"\nplot ' + ", \\\n  ".join(plots) + "\n")
    plots = [f'"series.dat" index {i} using 4:2:5:3 with xyerrorbars pt {SHAPE_STYLE[s][0]} '
             f'lc rgb "{SHAPE_STYLE[s][1]}" title "{s.replace("_", " ")}"' for i, s in enumerate(shapes)]
    gnuplot(outdir, "phi_vs_tgx", HEAD.format(name="phi_vs_tgx") + 'set xlabel "T_{gx} (mm^2/s^2)"\n'
            'set ylabel "{/Symbol f}"\n' f'set title "DEM, W = {W:.3g} mm, one point per (shape, L)"\nplot ' + ", \\\n  ".join(plots) + "\n")
    # PDFs at L = pdf_L (and without obstacle), pooled over seeds: counts summed, then normalised.
    for comp in ("vx", "vy"):
        blocks, titles = [], []
        for s in SHAPE_STYLE:
            rs = [r for r in runs if r["shape"] == s and (s == "none" or (r["L"] is not None and abs(r["L"] - pdf_L) < 1e-6))
                  and r[f"pdf_{comp}"] and r[f"pdf_{comp}"].get("counts")]
            if not rs:
                continue
            edges = rs[0][f"pdf_{comp}"]["edges_mm_s"]
            counts = [0] * (len(edges) - 1)
            for r in rs:
                if r[f"pdf_{comp}"]["edges_mm_s"] != edges:
                    continue
                for i, c in enumerate(r[f"pdf_{comp}"]["counts"]):
                    counts[i] += c
            total = sum(counts)
            if total == 0:
                continue
            lines = [f"{0.5 * (edges[i] + edges[i + 1])} {counts[i] / (total * (edges[i + 1] - edges[i]))}"
                     for i in range(len(counts)) if counts[i] > 0]
            blocks.append(f"# {s} ({len(rs)} runs, {total} samples)\n" + "\n".join(lines) + "\n\n\n")
            titles.append((s, len(rs)))
        if not blocks:
            continue
        with open(os.path.join(outdir, f"pdf_{comp}.dat"), "w") as f:
            f.write("".join(blocks))
        plots = [f'"pdf_{comp}.dat" index {i} using 1:2 with linespoints pt {SHAPE_STYLE[s][0]} '
                 f'lc rgb "{SHAPE_STYLE[s][1]}" title "{s.replace("_", " ")} ({n} runs)"' for i, (s, n) in enumerate(titles)]
        name = f"pdf_{comp}"
        gnuplot(outdir, name, HEAD.format(name=name) + 'set logscale y\n'
                f'set xlabel "V{comp[1]} (mm/s)"\nset ylabel "PDF (s/mm)"\n'
                f'set title "DEM, W = {W:.3g} mm, region A, L = {pdf_L:g} mm (no obstacle: the same region)"\nplot '
                + ", \\\n  ".join(plots) + "\n")


if __name__ == "__main__":
    main(sys.argv)
