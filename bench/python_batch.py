#!/usr/bin/env python3
"""The Python module's batches against the memory bound (issue #22 §4, docs/benchmarks.md
Batches): arm.tau(Q, QD, QDD) of the PUMA 560 at 10⁶ states, one call, on 1 and on 2 threads
(DHGEN_THREADS, read at every call), beside the time numpy takes to copy the same bytes: the
three inputs (count x 6 doubles each) and the output (count x 6) into new arrays, as the call
reads its inputs once and writes a new output. Prints each time's median over --repeats runs
(interleaved, so that the machine's load falls on all of them alike) and the ratios.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_batch.py [--states 1000000] [--repeats 9]
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

import dhgen


def seconds(function):
    """Wall time of one call of `function` (the process's CPU time is the threads' sum)."""
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--states", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--robot", default="puma560")
    args = parser.parse_args()
    arm = dhgen.load(args.robot)
    rng = np.random.default_rng(1)
    Q, QD, QDD = (rng.uniform(-2, 2, (args.states, arm.dof)) for _ in range(3))
    out = arm.tau(Q, QD, QDD)

    def copy():
        Q.copy(), QD.copy(), QDD.copy(), out.copy()

    def tau(threads):
        def run():
            os.environ["DHGEN_THREADS"] = str(threads)
            arm.tau(Q, QD, QDD)
        return run

    times = {"numpy copy": [], "tau, 1 thread": [], "tau, 2 threads": []}
    runs = {"numpy copy": copy, "tau, 1 thread": tau(1), "tau, 2 threads": tau(2)}
    for _ in range(args.repeats):
        for name in times:
            times[name].append(seconds(runs[name]))
    median = {name: statistics.median(t) for name, t in times.items()}
    megabytes = 4 * Q.nbytes / 1e6
    print(f"{args.robot} tau at {args.states} states ({megabytes:.0f} MB in and out), "
          f"medians of {args.repeats} runs, wall:")
    for name, t in median.items():
        print(f"  {name:16s} {t * 1e3:8.1f} ms  (range {min(times[name]) * 1e3:.1f}-"
              f"{max(times[name]) * 1e3:.1f}; {t / args.states * 1e9:.1f} ns a state)")
    fastest = {name: min(t) for name, t in times.items()}
    for label, values in (("medians", median), ("fastest runs", fastest)):
        print(f"  {label}: 1 thread / numpy copy {values['tau, 1 thread'] / values['numpy copy']:.2f}, "
              f"1 thread / 2 threads {values['tau, 1 thread'] / values['tau, 2 threads']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
