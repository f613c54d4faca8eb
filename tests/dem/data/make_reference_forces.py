#!/usr/bin/env python3
"""Makes tests/dem/data/reference_forces.csv from LAMMPS (Debian 12 `lammps`, lmp).

    python3 tests/dem/data/make_reference_forces.py [LMP]        (from the repository root)

For each contact law x friction (gran/hooke/history and gran/hertz/history,
with mu = 0.36 / 0.5 or mu = 0 = frictionless), reference_forces.in sets up
six contacts that do not move (no atom is integrated): three grain-grain pairs,
one grain against a frozen sphere, two grains against a flat wall. LAMMPS
computes their forces at the setup (history zero, not updated) and at each of
300 steps (history growing by v_t dt, projected, Coulomb-capped). The shear
history of each step is computed here from LAMMPS's published update rule
(pair_gran_hooke_history.cpp) and checked: the forces it implies must equal
LAMMPS's dumped forces to 1e-10 relative, or nothing is written. The table
holds, per row, the contact's geometry, velocities and spins, the history
before the step (in), LAMMPS's force and torques (out) and the history after.
tests/dem/test_reference_forces.cpp reads it and needs no LAMMPS.
"""
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
KN, GN, DT = 2.0e5, 29.32, 4.0e-4
KT, GT = 2.0 / 7.0 * KN, 0.5 * GN
STEPS = 300
WALL_X = -10.0
CASES = [("hooke", 0.36, 0.5), ("hooke", 0.0, 0.0), ("hertz", 0.36, 0.5), ("hertz", 0.0, 0.0)]
# (name, kind, atom i, atom j or None for the wall)
CONTACTS = [("pair_approach", "pair", 1, 2), ("pair_spin", "pair", 3, 4), ("pair_shear", "pair", 5, 6),
            ("fixed_sphere", "fixed", 7, 8), ("wall_light", "wall", 9, None), ("wall_deep", "wall", 10, None)]


def read_dump(path):
    frames = {}
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            cols = lines[k + 8].split()[2:]
            atoms = {}
            for row in lines[k + 9:k + 9 + n]:
                v = row.split()
                atoms[int(v[0])] = {c: float(x) for c, x in zip(cols, v)}
            frames[step] = atoms
            k += 9 + n
        else:
            k += 1
    return frames


def lammps_contact(law, mu, a, b, kind, shear, update):
    """Force on i, torque factor, new shear: LAMMPS's gran/*/history for one contact (2D)."""
    if kind == "wall":
        dx, dy = a["x"] - WALL_X, 0.0
        radsum, meff, reff = 0.5, 1.0, 0.5
        vrx, vry, wsum = a["vx"], a["vy"], 0.5 * a["omegaz"]
    else:
        dx, dy = a["x"] - b["x"], a["y"] - b["y"]
        radsum = 1.0
        meff = 1.0 if kind == "fixed" else 0.5
        reff = 0.25
        vrx, vry = a["vx"] - b["vx"], a["vy"] - b["vy"]
        wsum = 0.5 * a["omegaz"] + 0.5 * b["omegaz"]
    rsq = dx * dx + dy * dy
    r = math.sqrt(rsq)
    rinv, rsqinv = 1.0 / r, 1.0 / rsq
    vnnr = vrx * dx + vry * dy
    vn1, vn2 = dx * vnnr * rsqinv, dy * vnnr * rsqinv
    vt1, vt2 = vrx - vn1, vry - vn2
    wr = wsum * rinv                       # LAMMPS: wr3 = (radi*omega[i][2] + radj*omega[j][2]) * rinv
    vtr1, vtr2 = vt1 - (-dy * wr), vt2 - (dx * wr)   # vtr = vt - (z x del) wr
    damp = meff * GN * vnnr * rsqinv
    ccel = KN * (radsum - r) * rinv - damp
    poly = math.sqrt((radsum - r) * reff) if law == "hertz" else 1.0
    ccel *= poly
    s = list(shear)
    if update:
        s[0] += vtr1 * DT
        s[1] += vtr2 * DT
    shrmag = math.sqrt(s[0] ** 2 + s[1] ** 2)
    rsht = (s[0] * dx + s[1] * dy) * rsqinv
    if update:
        s[0] -= rsht * dx
        s[1] -= rsht * dy
    fs1 = -poly * (KT * s[0] + meff * GT * vtr1)
    fs2 = -poly * (KT * s[1] + meff * GT * vtr2)
    fs = math.sqrt(fs1 * fs1 + fs2 * fs2)
    fn = mu * abs(ccel * r)
    slip = fs > fn
    if slip:
        if shrmag != 0.0:
            a_ = meff * GT / KT
            s[0] = (fn / fs) * (s[0] + a_ * vtr1) - a_ * vtr1
            s[1] = (fn / fs) * (s[1] + a_ * vtr2) - a_ * vtr2
            fs1 *= fn / fs
            fs2 *= fn / fs
        else:
            fs1 = fs2 = 0.0
    fx, fy = dx * ccel + fs1, dy * ccel + fs2
    tor3 = rinv * (dx * fs2 - dy * fs1)
    return fx, fy, tor3, s, slip


def main():
    lmp = sys.argv[1] if len(sys.argv) > 1 else "lmp"
    version = subprocess.run([lmp, "-h"], capture_output=True, text=True).stdout.split("\n")
    version = next((l.strip() for l in version if "Large-scale" in l), "lmp")
    out_rows = []
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for law, mu, muwall in CASES:
            dump = os.path.join(tmp, f"{law}_{mu}.dump")
            subprocess.run([lmp, "-in", os.path.join(HERE, "reference_forces.in"), "-var", "style", law,
                            "-var", "mu", repr(mu), "-var", "muwall", repr(muwall), "-var", "steps", str(STEPS),
                            "-var", "dump", dump, "-log", "none", "-screen", "none"], check=True, cwd=tmp)
            frames = read_dump(dump)
            friction = "friction" if mu > 0 else "frictionless"
            for name, kind, i, j in CONTACTS:
                shear = [0.0, 0.0]
                slipped_before = False
                cmu = muwall if kind == "wall" else mu
                for step in range(STEPS + 1):
                    a = frames[step][i]
                    b = frames[step][j] if j else None
                    fx, fy, tor3, new, slip = lammps_contact(law, cmu, a, b, kind, shear, step > 0)
                    lf = (a["fx"], a["fy"])
                    scale = max(math.hypot(*lf), 1e-300)
                    err = max(abs(fx - lf[0]), abs(fy - lf[1])) / scale
                    tq_i = -0.5 * tor3
                    tq_err = abs(tq_i - a["tqz"]) / scale
                    worst = max(worst, err, tq_err)
                    if err > 1e-10 or tq_err > 1e-10:
                        raise SystemExit(f"{law} mu={mu} {name} step {step}: history model disagrees with LAMMPS "
                                         f"({fx}, {fy}, {tq_i}) vs ({lf[0]}, {lf[1]}, {a['tqz']})")
                    keep = step <= 3 or step % 15 == 0 or slip != slipped_before or step == STEPS
                    if keep:
                        if kind == "wall":
                            xj, yj, vxj, vyj, wj, rj, mj = WALL_X, a["y"], 0.0, 0.0, 0.0, 0.0, 0.0
                            tq_j = 0.0
                        else:
                            xj, yj, vxj, vyj, wj = b["x"], b["y"], b["vx"], b["vy"], b["omegaz"]
                            rj, mj = 0.5, (0.0 if kind == "fixed" else 1.0)
                            tq_j = b["tqz"] if kind == "pair" else -0.5 * tor3  # frozen: LAMMPS zeroes it
                        out_rows.append([law, friction, name, kind, step, 0.0 if step == 0 else DT,
                                         a["x"], a["y"], a["vx"], a["vy"], a["omegaz"], 0.5, 1.0,
                                         xj, yj, vxj, vyj, wj, rj, mj, cmu, KN, KT, GN, GT,
                                         shear[0], shear[1], a["fx"], a["fy"], a["tqz"], tq_j, new[0], new[1],
                                         int(slip)])
                    slipped_before = slip
                    shear = new
    cols = ["law", "friction", "contact", "kind", "step", "dt", "xi", "yi", "vxi", "vyi", "wi", "ri", "mi",
            "xj", "yj", "vxj", "vyj", "wj", "rj", "mj", "mu", "kn", "kt", "gn", "gt", "shear_in_x", "shear_in_y",
            "fx_i", "fy_i", "tq_i", "tq_j", "shear_out_x", "shear_out_y", "sliding"]
    path = os.path.join(HERE, "reference_forces.csv")
    with open(path, "w") as f:
        f.write(f"# Reference forces from LAMMPS ({version}), made by tests/dem/data/make_reference_forces.py\n")
        f.write("# with reference_forces.in; units d = m = g = 1; kind wall: j is the plane x = xj (mj, rj = 0);\n")
        f.write("# kind fixed: j is frozen (m_eff = mi; mj written 0); dt = 0: LAMMPS setup, history not updated.\n")
        f.write(f"# history model vs LAMMPS forces: worst relative difference {worst:.3g}\n")
        f.write(",".join(cols) + "\n")
        for r in out_rows:
            f.write(",".join(x if isinstance(x, str) else (repr(x) if isinstance(x, float) else str(x)) for x in r)
                    + "\n")
    print(f"wrote {path}: {len(out_rows)} rows; history model vs LAMMPS worst {worst:.3g}")


if __name__ == "__main__":
    main()
