#!/usr/bin/env python3
"""Runs build/bench_pinocchio (dhgen beside Pinocchio, bench/bench_pinocchio.cpp) and prints the
table of docs/benchmarks.md's "Pinocchio side by side": medians of the repetitions' processor
times, ns per call (per state for the batches), and the ratios against Pinocchio, whose time is
the faster of its LOCAL and WORLD conventions where it has both (CRBA, ABA).
Usage: bench/pinocchio_table.py [--binary build/bench_pinocchio] [--repetitions 5]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ARMS = [("puma560", "PUMA 560"), ("panda", "Panda")]
KERNELS = [("tau", "τ", "RNEA"), ("M", "M", "CRBA"), ("qdd", "q̈", "ABA"),
           ("dtau", "∂τ", "computeRNEADerivatives")]


def run(binary, repetitions):
    """Medians in ns by benchmark name, and the load averages before and after the run."""
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        before = os.getloadavg()
        subprocess.run([binary, f"--benchmark_repetitions={repetitions}",
                        "--benchmark_enable_random_interleaving=true",
                        f"--benchmark_out={out.name}", "--benchmark_out_format=json",
                        "--benchmark_format=console"], check=True, stdout=subprocess.DEVNULL)
        after = os.getloadavg()
        runs = json.load(open(out.name))["benchmarks"]
    times = {}
    for b in runs:
        if b.get("run_type") != "iteration":
            continue
        scale = {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
        value = b["per_state"] * 1e9 if "per_state" in b else b["cpu_time"] * scale
        times.setdefault(b["run_name"], []).append(value)
    return {name: statistics.median(v) for name, v in times.items()}, before, after


def table(medians):
    lines = ["| arm | kernel | Pinocchio 3.7.0 (ns) | dhgen generated (ns) | ratio "
             "| dhgen batch, per state (ns) | ratio |", "|---|---|---|---|---|---|---|"]
    for arm, arm_label in ARMS:
        for kernel, label, algorithm in KERNELS:
            name = f"pinocchio/{arm}/{kernel}"
            pin = min(medians[n] for n in (name, name + "-world") if n in medians)
            generated = medians[f"{arm}/{kernel}/generated"]
            batch = medians[f"{arm}/{kernel}/batch"]
            lines.append(f"| {arm_label} | {label} ({algorithm}) | {pin:.0f} | {generated:.0f} "
                         f"| {pin / generated:.1f}× | {batch:.0f} | {pin / batch:.0f}× |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default="build/bench_pinocchio")
    parser.add_argument("--repetitions", type=int, default=5)
    args = parser.parse_args()
    medians, before, after = run(args.binary, args.repetitions)
    print(f"load average (1 min) {before[0]:.2f} before, {after[0]:.2f} after; "
          f"{args.repetitions} repetitions, interleaved")
    print(table(medians))


if __name__ == "__main__":
    sys.exit(main())
