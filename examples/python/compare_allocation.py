#!/usr/bin/python3
"""Compare the four allocation methods on the built-in omni-12: the radius of the ball around
hover, the authority per axis and the maximum average module power, and draw the authority of
each method per axis (matplotlib).

usage: compare_allocation.py [PICTURE.png]   (default allocation_methods.png)
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dodeca  # noqa: E402

picture = sys.argv[1] if len(sys.argv) > 1 else "allocation_methods.png"
vehicle = dodeca.Configuration.builtin("omni-12")
methods = ["pinv", "sphere", "ellipse", "power"]
axes = ["fx", "fy", "fz", "tx", "ty", "tz"]
results = {method: dodeca.allocate(vehicle, method) for method in methods}

print(f"{'method':<8}  {'radius':>8}  {'thrust_3d':>9}  {'torque_3d':>9}  {'max_avg_power':>13}")
for method, a in results.items():
    print(f"{method:<8}  {a.radius:>8.4f}  {a.authority['thrust_3d']:>9.4f}  {a.authority['torque_3d']:>9.4f}"
          f"  {a.max_avg_power:>13.4f}")

fig, ax = plt.subplots(figsize=(8, 4))
width = 0.2
x = np.arange(len(axes))
for k, (method, a) in enumerate(results.items()):
    ax.bar(x + (k - 1.5) * width, [a.authority[axis] for axis in axes], width, label=method)
ax.set_xticks(x, axes)
ax.set_ylabel("authority (N, N m)")
ax.set_title("omni-12: authority of each allocation method")
ax.legend()
fig.tight_layout()
fig.savefig(picture, dpi=100)
print(f"plot written to {picture}")
