#!/usr/bin/env python3
"""Runs one C++ example and checks its output; exit status 1 with the reasons when a check fails.

build_vehicle EXE [--cli DODECA]: one row per added module; checks that the module count grows by
  one, mass = n x 1.7 kg (eq. 3, preset "prototype"), the DOF never decreases (adding a column cannot
  lower the rank, and re-centring is an invertible row operation), DOF <= min(n, 6), DOF equals the
  number of singular values above the rank threshold, and the ring ends at 6DOF. With --cli, the last
  row equals `dodeca info hexarotor-6dof --json` (the built-in is the same ring).
compare_allocation EXE: the table of pinv/sphere/ellipse/power on omni-12; each program is optimal
  in its own column: Program III.2 has the largest sphere radius (so sphere >= pinv), Program III.3
  the largest Q_s ellipse radius, Program III.4 the least maximum average power.
"""
import json
import subprocess
import sys

MODULE_MASS_KG = 1.7        # preset "prototype"
RANK_RELATIVE = 1e-9        # the library's rank threshold (tol::kRankRelative), relative to sigma_max
PRINT_REL = 1e-5            # the examples print 6 significant digits
# Optimal values come from interior-point solvers at relative tolerance 1e-10; another method may
# come within that of the optimum but not beyond it.
OPTIMALITY_REL = 1e-7


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, check=False)
    print(p.stdout, end="")
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def check_build_vehicle(exe, cli):
    rows = []
    for line in run([exe]).splitlines()[1:]:
        t = line.split()
        rows.append({"n": int(t[0]), "dof": int(t[6]), "mass": float(t[7]), "hover": t[8] == "yes",
                     "sv": [float(x) for x in t[10:]]})
    errors = []
    previous_dof = 0
    for i, r in enumerate(rows):
        n = r["n"]
        if n != i + 1:
            errors.append(f"row {i}: {n} modules, expected {i + 1}")
        if abs(r["mass"] - MODULE_MASS_KG * n) > 1e-3:
            errors.append(f"n = {n}: mass {r['mass']} kg, expected {MODULE_MASS_KG * n:.3f}")
        if not previous_dof <= r["dof"] <= min(n, 6):
            errors.append(f"n = {n}: DOF {r['dof']} after DOF {previous_dof}")
        if len(r["sv"]) != min(n, 6):
            errors.append(f"n = {n}: {len(r['sv'])} singular values, expected {min(n, 6)}")
        above = sum(1 for s in r["sv"] if s > RANK_RELATIVE * max(r["sv"]))
        if above != r["dof"]:
            errors.append(f"n = {n}: {above} singular values above the threshold but DOF {r['dof']}")
        previous_dof = r["dof"]
    if not rows or rows[-1]["dof"] != 6:
        errors.append("the ring does not end at 6DOF")
    if cli and rows:
        info = json.loads(subprocess.run([cli, "info", "hexarotor-6dof", "--json"], capture_output=True,
                                         text=True, check=True).stdout)
        last = rows[-1]
        if (info["modules"], info["dof"], info["hover_feasible"]) != (last["n"], last["dof"], last["hover"]):
            errors.append(f"last row {last} differs from dodeca info hexarotor-6dof")
        for a, b in zip(info["singular_values"], last["sv"]):
            if abs(a - b) > PRINT_REL * a:
                errors.append(f"singular value {b} printed, dodeca info gives {a}")
    return errors


def check_compare_allocation(exe):
    rows = {}
    for line in run([exe]).splitlines()[2:]:
        t = line.split()
        rows[t[0]] = {"status": t[1], "sphere": float(t[2]), "ellipse": float(t[3]), "power": float(t[6])}
    errors = []
    if sorted(rows) != ["ellipse", "pinv", "power", "sphere"]:
        return [f"methods {sorted(rows)}"]
    for method, r in rows.items():
        # Ipopt may stop at its "acceptable" level (status feasible), e.g. Program III.4 on omni-12.
        if r["status"] not in ("optimal", "feasible"):
            errors.append(f"{method}: status {r['status']}")
    for column, best, better in (("sphere", "sphere", max), ("ellipse", "ellipse", max), ("power", "power", min)):
        values = {m: r[column] for m, r in rows.items()}
        optimum = values[best]
        for m, v in values.items():
            if better(v, optimum) != optimum and abs(v - optimum) > OPTIMALITY_REL * abs(optimum):
                errors.append(f"{column} column: {m} has {v}, better than the program's optimum {optimum}")
    if not rows["sphere"]["sphere"] > rows["pinv"]["sphere"] * (1 + PRINT_REL):
        errors.append("Program III.2 does not improve on the pseudo-inverse on omni-12")
    return errors


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    which, exe = sys.argv[1], sys.argv[2]
    if which == "build_vehicle":
        cli = sys.argv[sys.argv.index("--cli") + 1] if "--cli" in sys.argv else None
        errors = check_build_vehicle(exe, cli)
    elif which == "compare_allocation":
        errors = check_compare_allocation(exe)
    else:
        sys.exit(f"unknown example {which}")
    for e in errors:
        print("FAILED", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
