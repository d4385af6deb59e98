"""The paper's coarse cost map (Sec. V): J at every base of the 0.05 m grid,
drawn with matplotlib if it is installed (else the map is printed as text).

    python python/examples/cost_map.py [out.png]
"""

import sys

import numpy as np

import door_opt

model = door_opt.Model.paper()
grid = model.grid(x=(-1, 0), y=(-1, 0), step=0.05)
best = grid.best
print(f"{model.evaluator_name}: {grid.counts['ok']} of {grid.cost.size} bases solved in {grid.elapsed_s:.2f} s")
print(f"best base ({best['x']:.2f}, {best['y']:.2f}) m, J = {best['cost']:.4f} N^2 m^2 s")
s = model.singular_location()
print(f"singular location S = ({s[0]:.4f}, {s[1]:.4f}) m")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed (pip install matplotlib); log10 J by row, '.' where none:")
    print("x =     " + " ".join(f"{x:4.1f}" for x in grid.x[::2]))
    for j in range(len(grid.y) - 1, -1, -1):
        row = grid.cost[j]
        cells = ["  . " if np.isnan(c) else f"{np.log10(c):4.1f}" for c in row[::2]]
        print(f"y = {grid.y[j]:5.2f} " + " ".join(cells))
    sys.exit(0)

out = sys.argv[1] if len(sys.argv) > 1 else "cost_map.png"
fig, ax = plt.subplots(figsize=(6, 5))
mesh = ax.pcolormesh(grid.x, grid.y, np.log10(grid.cost), shading="nearest", cmap="viridis")
fig.colorbar(mesh, label="log10 J [N² m² s]")
ax.plot(best["x"], best["y"], "wo", mfc="none", ms=10, label="best grid point")
ax.plot(*s, "rx", label="S")
ax.set(xlabel="x_b [m]", ylabel="y_b [m]", title="J at each base (paper model, quintic)", aspect="equal")
ax.legend(loc="upper right")
fig.savefig(out, dpi=120, bbox_inches="tight")
print(f"wrote {out}")
