#!/usr/bin/env python3
"""Checks the packaging consumer against the installed dodeca tool.

Writes the consumer's vehicle as a configuration file (the same modules, written independently of
consumer.cpp), runs `dodeca info --json` and `dodeca structure --json` on it, runs the consumer and
compares DOF, hover feasibility, thrust-to-weight and sigma1. Also checks that the consumer was
configured against the package in the test prefix (dodeca_DIR in its CMake cache), not another one.
Exit status 0 when everything agrees, 1 otherwise (with the differences printed).
"""
import argparse
import json
import os
import subprocess
import sys

# Same code path (the library through the tool and through the consumer): agreement to round-off.
REL_TOL = 1e-12

# The consumer's vehicle: 2 x 3 rhombus, rotors by tilt and azimuth (degrees), alternating spins.
VEHICLE = {
    "format": "dodeca-config", "version": 1, "name": "tilted-rhombus",
    "modules": [
        {"lattice": [0, 0, 0], "rotor": {"tilt_deg": 41.81, "azimuth_deg": 247.76}, "spin": "cw"},
        {"lattice": [1, -1, 0], "rotor": {"tilt_deg": 70.53, "azimuth_deg": 330.0}, "spin": "ccw"},
        {"lattice": [2, -2, 0], "rotor": {"tilt_deg": 70.53, "azimuth_deg": 210.0}, "spin": "cw"},
        {"lattice": [1, 0, -1], "rotor": {"tilt_deg": 70.53, "azimuth_deg": 90.0}, "spin": "ccw"},
        {"lattice": [2, -1, -1], "rotor": {"tilt_deg": 41.81, "azimuth_deg": 7.76}, "spin": "cw"},
        {"lattice": [3, -2, -1], "rotor": {"tilt_deg": 41.81, "azimuth_deg": 127.76}, "spin": "ccw"},
    ],
}


def run_json(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout)


def consumer_values(exe):
    p = subprocess.run([exe], capture_output=True, text=True, check=False)
    print(p.stdout, end="")
    if p.returncode != 0:
        sys.exit(f"{exe} exited {p.returncode}: {p.stderr.strip()}")
    values = {}
    for line in p.stdout.splitlines():
        key, _, rest = line.partition(" ")
        values[key] = rest.split()[0] if rest else ""
    return values


def cached_dodeca_dir(cache):
    with open(cache, encoding="utf-8") as f:
        for line in f:
            if line.startswith("dodeca_DIR:"):
                return line.split("=", 1)[1].strip()
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--consumer", required=True, help="the built consumer executable")
    ap.add_argument("--cli", required=True, help="the installed dodeca tool")
    ap.add_argument("--cache", required=True, help="CMakeCache.txt of the consumer build")
    ap.add_argument("--prefix", required=True, help="the install prefix the consumer must use")
    ap.add_argument("--workdir", required=True, help="where to write the configuration file")
    a = ap.parse_args()

    errors = []
    found = cached_dodeca_dir(a.cache)
    prefix = os.path.realpath(a.prefix)
    if found is None or not os.path.realpath(found).startswith(prefix + os.sep):
        errors.append(f"consumer found dodeca in {found}, not under {prefix}")

    path = os.path.join(a.workdir, "tilted-rhombus.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(VEHICLE, f, indent=1)
    info = run_json([a.cli, "info", path, "--json"])
    structure = run_json([a.cli, "structure", path, "--json", "--no-relative"])
    got = consumer_values(a.consumer)

    def expect(key, want, have):
        if want != have:
            errors.append(f"{key}: consumer prints {have}, dodeca --json gives {want}")

    def expect_close(key, want, have):
        if not abs(have - want) <= REL_TOL * abs(want):  # also fails on NaN (line missing)
            errors.append(f"{key}: consumer prints {have!r}, dodeca --json gives {want!r}")

    expect("dof", info["dof"], int(got.get("dof", -1)))
    expect("hover_feasible", info["hover_feasible"], got.get("hover_feasible") == "true")
    expect_close("thrust_to_weight", info["hover"]["thrust_to_weight"], float(got.get("thrust_to_weight", "nan")))
    expect_close("sigma1", structure["sigma1"], float(got.get("sigma1", "nan")))
    for e in errors:
        print("MISMATCH", e)
    print("packaging consumer agrees with the dodeca tool" if not errors else f"{len(errors)} mismatch(es)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
