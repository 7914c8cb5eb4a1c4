#!/usr/bin/env python3
"""The generated kernels of this build against those of an older commit, side by side: builds
bench_kernels of COMMIT in a detached worktree (once), then runs the old and this build's
bench_kernels in alternating order, ROUNDS rounds, on one core, and prints, for every kernel
both time on every bundled arm, this build's median over the rounds (of the medians of the
repetitions) divided by the old one's, and by this build's libm module's (generated-libm: the
same sources with libm's sin and cos one angle at a time), and from precomputed sin q, cos q.
Usage: bench/side_by_side.py [--commit eec894e] [--old DIR] [--rounds 5] [--repetitions 9]
                             [--cpu 1] [--build build]
"""
import argparse
import json
import os
import statistics
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOTS = ["planar2r", "puma3", "puma560", "stanford", "panda"]
KERNELS = ["fk", "Jgeo", "Jdot", "M", "C", "g", "tau"]
FILTER = "^[a-z0-9]+/(fk|Jgeo|Jdot|M|C|g|tau)/generated"


def build_old(commit, directory):
    """bench_kernels of `commit`, built in the worktree `directory` (added when missing)."""
    if not os.path.isdir(directory):
        subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", directory, commit],
                       check=True)
    build = os.path.join(directory, "build")
    subprocess.run(["cmake", "-S", directory, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                    "-DDHGEN_BUILD_BENCHMARKS=ON"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", build, "-j2", "--target", "bench_kernels"], check=True,
                   stdout=subprocess.DEVNULL)
    return os.path.join(build, "bench_kernels")


def medians(program, suffix, args):
    """{name: median CPU ns} of one run of `program` over the generated kernels."""
    command = ["taskset", "-c", str(args.cpu), program, "--benchmark_filter=" + FILTER + suffix,
               "--benchmark_repetitions=%d" % args.repetitions, "--benchmark_min_time=0.05",
               "--benchmark_report_aggregates_only=true", "--benchmark_format=json"]
    run = subprocess.run(command, check=True, capture_output=True, text=True)
    scale = {"ns": 1, "us": 1e3, "ms": 1e6}
    return {b["run_name"]: b["cpu_time"] * scale[b["time_unit"]]
            for b in json.loads(run.stdout)["benchmarks"] if b.get("aggregate_name") == "median"}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--commit", default="eec894e")
    parser.add_argument("--old", default="/tmp/dhgen-eec894e", help="the old commit's worktree")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repetitions", type=int, default=9)
    parser.add_argument("--cpu", type=int, default=1)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = parser.parse_args()
    old = build_old(args.commit, args.old)
    new = os.path.join(args.build, "bench_kernels")
    runs = {"old": [], "new": []}
    for r in range(args.rounds):
        order = [("old", old, "$"), ("new", new, "(-libm|-sincos)?$")]
        for name, program, suffix in order if r % 2 == 0 else reversed(order):
            runs[name].append(medians(program, suffix, args))
    times = {}
    for name, rounds in runs.items():
        for bench in rounds[0]:
            key = tuple(bench.split("/")) + (name,)
            times[key] = statistics.median(r[bench] for r in rounds)
    load = os.getloadavg()[0]
    print("%d rounds, medians of %d repetitions, CPU %d, load average now %.1f\n"
          % (args.rounds, args.repetitions, args.cpu, load))
    for title, backend, base in [
            ("new / %s" % args.commit, ("generated", "new"), ("generated", "old")),
            ("new / libm build", ("generated", "new"), ("generated-libm", "new")),
            ("from sin q, cos q / libm build", ("generated-sincos", "new"),
             ("generated-libm", "new"))]:
        print("%s, ns (ratio):\n" % title)
        print("| kernel | " + " | ".join(ROBOTS) + " |")
        print("|---|" + "---|" * len(ROBOTS))
        for kernel in KERNELS:
            cells = []
            for robot in ROBOTS:
                a, b = times.get((robot, kernel) + backend), times.get((robot, kernel) + base)
                cells.append("%.0f → %.0f (%.0f %%)" % (b, a, 100 * a / b) if a and b else "")
            print("| %s | %s |" % (kernel, " | ".join(cells)))
        print()


if __name__ == "__main__":
    main()
