#!/usr/bin/env python3
"""Runs build/bench_kernels once and writes docs/benchmarks.md: time per call of every kernel
on every bundled arm, generated vs numeric reference vs KDL, medians of the repetitions, with
the ratios against the generated kernels. Usage: tools/benchmarks.py [--repetitions N] [--out FILE]
"""
import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KERNELS = ["fk", "Jgeo", "Jdot", "M", "C", "g", "tau"]
SCALING_MARK = "<!-- scaling:"
LABELS = {"fk": "FK", "Jgeo": "J (geometric)", "Jdot": "J̇", "M": "M", "C": "C", "g": "g", "tau": "τ"}


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def operation_counts(robots):
    """Markdown lines: the operations (mul + add) of every kernel on every robot, as the
    comments of the generated sources under generated/ state them."""
    pattern = re.compile(r"^// .*: (\d+) mul, (\d+) add, \d+ calls\.\nvoid (\w+)\(", re.M)
    counts, kernels = {}, []
    for robot in robots:
        with open(os.path.join(ROOT, "generated", robot, robot + ".cpp")) as f:
            for mul, add, kernel in pattern.findall(f.read()):
                counts[(robot, kernel)] = (int(mul), int(add))
                if kernel not in kernels:
                    kernels.append(kernel)
    lines = ["## Operation counts", "",
             "Multiplications + additions of each generated kernel (from the comments of",
             "`generated/<robot>/<robot>.cpp`).", "",
             "| kernel | " + " | ".join(robots) + " |", "|---|" + "---|" * len(robots)]
    for kernel in kernels:
        cells = [f"{sum(counts[(r, kernel)])}" if (r, kernel) in counts else "—" for r in robots]
        lines.append(f"| {kernel} | " + " | ".join(cells) + " |")
    return lines + [""]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repetitions", type=int, default=9)
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bench_kernels"))
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "benchmarks.md"))
    args = parser.parse_args()
    command = [args.binary, f"--benchmark_repetitions={args.repetitions}",
               "--benchmark_report_aggregates_only=true", "--benchmark_format=json"]
    run = subprocess.run(command, check=True, capture_output=True, text=True)
    report = json.loads(run.stdout)
    medians = {}
    for b in report["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        robot, kernel, backend = b["run_name"].split("/")
        scale = {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
        medians[(robot, kernel, backend)] = b["cpu_time"] * scale
    robots = []
    for robot, _, _ in medians:
        if robot not in robots:
            robots.append(robot)

    shown = " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in command[:3])
    lines = [
        "# Benchmarks",
        "",
        "Time per call of each kernel, generated vs the numeric reference vs Orocos KDL, measured",
        "side by side in one run of `bench/bench_kernels.cpp` (Google Benchmark; random states",
        "drawn in set-up; CPU time per call, the median of the repetitions). Written by",
        "`tools/benchmarks.py`.",
        "",
        f"- command: `{shown}` (run by `tools/benchmarks.py --repetitions {args.repetitions}`)",
        f"- machine: {cpu_model()}, {os.cpu_count()} cores; shared, so only ratios measured in",
        "  one run mean much",
        f"- date: {datetime.date.today().isoformat()}",
        "",
    ]
    for robot in robots:
        lines += [f"## {robot}", "",
                  "| kernel | generated (ns) | numeric (ns) | KDL (ns) | numeric / generated | KDL / generated |",
                  "|---|---|---|---|---|---|"]
        for kernel in KERNELS:
            gen = medians.get((robot, kernel, "generated"))
            if gen is None:
                continue
            num = medians.get((robot, kernel, "numeric"))
            kdl = medians.get((robot, kernel, "kdl"))
            cell = lambda x: f"{x:.0f}" if x is not None else "—"
            ratio = lambda x: f"{x / gen:.1f}×" if x is not None and gen > 0 else "—"
            lines.append(f"| {LABELS[kernel]} | {cell(gen)} | {cell(num)} | {cell(kdl)} | {ratio(num)} | {ratio(kdl)} |")
        lines.append("")
    lines += operation_counts(robots)
    # The Scaling section, which bench/scaling.py writes, is kept as it is.
    kept = ""
    if os.path.exists(args.out):
        with open(args.out) as f:
            old = f.read()
        if SCALING_MARK in old:
            kept = "\n" + old[old.index(SCALING_MARK):]
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + kept)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    sys.exit(main())
