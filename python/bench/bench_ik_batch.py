"""Batch IK of the RRP arm from Python, ns per point, to set beside bench/bench_rrp's
BM_RrpIkBatch (the same 1e6 points: random in-limit configurations and their tool positions).

    PYTHONPATH=<build>/python /usr/bin/python3 python/bench/bench_ik_batch.py [points] [repeats]

Prints the median over the repeats of each call, divided by the number of points, in CPU time
(as BM_RrpIkBatch's ns_per_point counter) and in wall time; the machine may be shared.
"""

import statistics
import sys
import time

import numpy as np

import armkin


def median_ns_per_point(call, n, repeats):
    """(CPU, wall) medians in ns per point."""
    cpu, wall = [], []
    for _ in range(repeats):
        cpu_start, wall_start = time.process_time_ns(), time.perf_counter_ns()
        call()
        cpu.append(time.process_time_ns() - cpu_start)
        wall.append(time.perf_counter_ns() - wall_start)
    return statistics.median(cpu) / n, statistics.median(wall) / n


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 15
    robot = armkin.robots.rrp()
    generator = np.random.default_rng(42)
    q = np.column_stack([generator.uniform(-3.1, 3.1, n), generator.uniform(-1.5, 1.5, n),
                         generator.uniform(0.0, 0.3, n)])
    points = robot.fk_batch(q)                   # (N, 3), C order: rows of x, y, z
    columns = np.asfortranarray(points)          # (N, 3), F order: the C++ batch's own layout
    ik = robot.rrp

    rows = [
        ("Robot.ik_batch, (N, 3) C-order float64", lambda: robot.ik_batch(points)),
        ("Robot.ik_batch, (N, 3) F-order float64", lambda: robot.ik_batch(columns)),
        ("armkin.rrp_ik_batch, (N, 3) C-order", lambda: armkin.rrp_ik_batch(ik, points)),
        ("Robot.fk_batch, (N, 3) -> (N, 3)", lambda: robot.fk_batch(q)),
        ("armkin.rrp_fk_batch, (N, 3) -> (N, 3)",
         lambda: armkin.rrp_fk_batch(ik.parameters(), q)),
    ]
    print(f"{n} points, median of {repeats} runs, ns per point: CPU time, wall time")
    for name, call in rows:
        cpu, wall = median_ns_per_point(call, n, repeats)
        print(f"  {name:45s} {cpu:8.1f} {wall:8.1f}")
    few = points[:20_000]
    cpu, wall = median_ns_per_point(lambda: [robot.ik(p) for p in few], len(few), 3)
    print(f"  {'Robot.ik, one point per call (2e4 calls)':45s} {cpu:8.1f} {wall:8.1f}")


if __name__ == "__main__":
    main()
