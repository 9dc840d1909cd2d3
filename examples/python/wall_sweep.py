#!/usr/bin/python3
"""Sweep the wall thickness of the frame's tubes (outer diameter 10 mm) and print the maximum
compliance sigma1 (eq. 28) of the built-in tetra-deca: a thicker wall, a stiffer frame.

usage: wall_sweep.py
"""
import dodeca

vehicle = dodeca.Configuration.builtin("tetra-deca")
print(f"{'wall (mm)':>9}  {'sigma1 (mm/N)':>13}  {'rel. quadrotor':>14}")
for wall_mm in [0.5, 0.75, 1.0, 1.5, 2.0, 3.0]:
    thicker = vehicle.with_overrides([f"tube.wall_m={wall_mm / 1000}"])  # as the CLI's --set
    s = dodeca.structure(thicker)
    print(f"{wall_mm:>9.2f}  {s.sigma1 * 1000:>13.6f}  {s.sigma1_rel_quadrotor:>14.4f}")
