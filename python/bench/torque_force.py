"""The Python boundary's cost: `Model.torque_force` over 10^6 states on
one thread, against a Python loop over the scalar call (and, for the
Rust side, criterion's `kernel/generated_torque_force`, `cargo bench
--bench door -- kernel/`, per sample).

    RAYON_NUM_THREADS=1 python python/bench/torque_force.py
"""

import os
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import door_opt  # noqa: E402

N = 1_000_000
LOOP = 20_000
BASE = (-0.911, -0.911)

model = door_opt.Model.paper()
rng = np.random.default_rng(0)
phi, phi_d, phi_dd = rng.uniform(0.05, 1.5, N), rng.uniform(-2, 2, N), rng.uniform(-3, 3, N)


def best_of(f, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


model.torque_force(phi[:1000], phi_d[:1000], phi_dd[:1000], BASE)
vector = best_of(lambda: model.torque_force(phi, phi_d, phi_dd, BASE), 7)


def scalar_loop():
    for k in range(LOOP):
        model.torque_force(phi[k], phi_d[k], phi_dd[k], BASE)


loop = best_of(scalar_loop, 3) / LOOP
print(f"threads: {os.environ['RAYON_NUM_THREADS']}; evaluator: {model.evaluator_name}")
print(f"torque_force over {N} states: {vector * 1e3:.1f} ms, {vector / N * 1e9:.1f} ns per state")
print(f"Python loop over the scalar call: {loop * 1e6:.2f} us per state ({loop * N:.1f} s per 10^6)")
