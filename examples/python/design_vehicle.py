#!/usr/bin/python3
"""Design a vehicle by adding modules one by one: first a ring of six upright modules (a
hexarotor: 4DOF), then each module is taken out and put back with a tilted rotor, alternating
between two tilts, until the vehicle is fully actuated (6DOF). After each step the script prints
how the DOF, the hover margin and the authority (sphere allocation) change.

usage: design_vehicle.py
"""
import dodeca

# The ring around an empty site, in order (each module touches the previous one), with the
# tilted rotor each module gets in the second phase, as tilt / azimuth in degrees (one of the
# forms of the configuration file).
RING = [
    ((-1, 0, 1), {"tilt_deg": 70.53, "azimuth_deg": 90.0}, "cw"),
    ((0, -1, 1), {"tilt_deg": 41.81, "azimuth_deg": 7.76}, "ccw"),
    ((1, -1, 0), {"tilt_deg": 70.53, "azimuth_deg": 210.0}, "cw"),
    ((1, 0, -1), {"tilt_deg": 41.81, "azimuth_deg": 127.76}, "ccw"),
    ((0, 1, -1), {"tilt_deg": 70.53, "azimuth_deg": 330.0}, "cw"),
    ((-1, 1, 0), {"tilt_deg": 41.81, "azimuth_deg": 247.76}, "ccw"),
]


def report(step, vehicle):
    m = dodeca.model(vehicle)
    try:
        a = dodeca.allocate(vehicle, "sphere").authority
        thrust, torque = f"{a['thrust_3d']:.4f}", f"{a['torque_3d']:.4f}"
    except dodeca.Infeasible:  # cannot hover: no allocation around hover
        thrust = torque = "-"
    print(f"{step:<22}  {len(vehicle):>7}  {m.dof:>3}  {'yes' if m.hover_feasible else 'no':>5}"
          f"  {m.thrust_to_weight:>6.3f}  {thrust:>13}  {torque:>15}")


print(f"{'step':<22}  {'modules':>7}  {'DOF':>3}  {'hover':>5}  {'T/W':>6}  {'thrust_3d (N)':>13}  {'torque_3d (N m)':>15}")
lattice, _, spin = RING[0]
vehicle = dodeca.Configuration(modules=[{"lattice": lattice, "rotor": "up", "spin": spin}], name="my-ring")
report(f"add {lattice}", vehicle)
for lattice, _, spin in RING[1:]:
    vehicle = vehicle.with_module(lattice, "up", spin)
    report(f"add {lattice}", vehicle)
for lattice, tilted, spin in RING:
    # module 0 is always the oldest upright one; put it back, last, with its tilted rotor
    vehicle = vehicle.without_module(0).with_module(lattice, tilted, spin)
    report(f"tilt {lattice} {tilted['tilt_deg']:.0f} deg", vehicle)

same = vehicle.modules == dodeca.Configuration.builtin("hexarotor-6dof").modules
print(f"the result is the built-in hexarotor-6dof: {'yes' if same else 'no'}")
