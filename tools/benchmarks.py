#!/usr/bin/env python3
"""Runs build/bench_kernels and build/bench_sincos once each and writes its section of
docs/benchmarks.md (between the `kernels:` marks; the rest of the page, hand-written or
bench/scaling.py's, is kept as it is): time per call of every kernel on every bundled arm, generated vs numeric reference vs KDL, the
generated kernels also from precomputed sines and cosines and as they were with libm's sin and
cos one angle at a time, medians of the repetitions, with the ratios against the generated
kernels; every kernel's batch entry point per state at each lane width (AVX-512, AVX2, SSE2)
beside one state's; then the candidates for the kernels' sines and cosines.
Usage: tools/benchmarks.py [--repetitions N] [--min-time S] [--out FILE]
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
KERNELS = ["fk", "frames", "J", "Jgeo", "Jdot", "M", "C", "g", "tau", "T", "V", "tau_f", "qdd",
           "Minv", "dtau", "Y", "Yb"]
BEGIN = "<!-- kernels: written by tools/benchmarks.py; everything up to the end mark is replaced -->"
END = "<!-- kernels: end -->"
BATCH_BEGIN = "<!-- batches: written by tools/benchmarks.py --batches; up to the end mark is replaced -->"
BATCH_END = "<!-- batches: end -->"
SCALING_MARK = "<!-- scaling:"
LABELS = {"fk": "FK", "frames": "frames", "J": "J (task rows)", "Jgeo": "J (geometric)", "Jdot": "J̇",
          "M": "M", "C": "C", "g": "g", "tau": "τ", "T": "T", "V": "V", "tau_f": "τ_f", "qdd": "q̈",
          "Minv": "M⁻¹", "dtau": "∂τ", "Y": "Y", "Yb": "Y_b"}


def cpu_model():
    """The processor's name, family and model, and which of the batches' instruction sets it
    has (from /proc/cpuinfo's first processor)."""
    fields = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if not line.strip():
                    break
                key, _, value = line.partition(":")
                fields[key.strip()] = value.strip()
    except OSError:
        pass
    if "model name" not in fields:
        return platform.processor() or "unknown"
    flags = fields.get("flags", "").split()
    sets = ", ".join(name for flag, name in (("avx512f", "AVX-512F"), ("avx2", "AVX2"), ("fma", "FMA"))
                     if flag in flags)
    return (f"{fields['model name']} (family {fields.get('cpu family', '?')}, model "
            f"{fields.get('model', '?')}; {sets or 'SSE2 only'})")


def run_medians(command, counters=False):
    """{(a, b, c): median CPU ns} of a benchmark run whose names are a/b/c (with counters:
    {(a, b, c): (ns, max_ulp)})."""
    run = subprocess.run(command, check=True, capture_output=True, text=True)
    medians = {}
    for b in json.loads(run.stdout)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        key = tuple(b["run_name"].split("/"))
        scale = {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
        if "per_state" in b:  # a batch: processor time per state (s), not per call
            medians[key] = b["per_state"] * 1e9
            continue
        medians[key] = (b["cpu_time"] * scale, b.get("max_ulp")) if counters else b["cpu_time"] * scale
    return medians


def operation_counts(robots):
    """Markdown lines: the operations (mul + add) of every kernel on every robot, as the
    comments of the generated sources under generated/ state them."""
    pattern = re.compile(r"^// .*: (\d+) mul, (\d+) add, \d+ calls\.\n(?://.*\n)?(?:static )?void (\w+?)(?:_body)?\(", re.M)
    counts, kernels = {}, []
    for robot in robots:
        with open(os.path.join(ROOT, "generated", robot, robot + ".cpp")) as f:
            for mul, add, kernel in pattern.findall(f.read()):
                counts[(robot, kernel)] = (int(mul), int(add))
                if kernel not in kernels:
                    kernels.append(kernel)
    lines = ["### Operation counts", "",
             "Multiplications + additions of each generated kernel (from the comments of",
             "`generated/<robot>/<robot>.cpp`).", "",
             "| kernel | " + " | ".join(robots) + " |", "|---|" + "---|" * len(robots)]
    for kernel in kernels:
        cells = [f"{sum(counts[(r, kernel)])}" if (r, kernel) in counts else "—" for r in robots]
        lines.append(f"| {kernel} | " + " | ".join(cells) + " |")
    return lines + [""]


def batch_tables(medians, robots):
    """Markdown lines: every kernel of every arm through its batch entry point (1024 states a
    call, processor time per state) at each lane width, beside one state's time per call."""
    if not any(key[2] == "batch" for key in medians):
        return []
    lines = ["### Batches: time per state", "",
             "`<arm>/<kernel>/batch`: the kernel at 1024 states (in cache) through one call of its",
             "batch entry point (`Kernels::call_batch` on one thread, docs/design.md Batches),",
             "processor time per state; `batch-avx2` and `batch-sse2` cap the lanes at 4 and 2",
             "(`DHGEN_BATCH_LANES`), `batch` takes the processor's widest (8 where it has",
             "AVX-512F). Ratios: one state's time (`<arm>/<kernel>/generated`) over the batch's",
             "per state, from the same run.", ""]
    for robot in robots:
        rows = []
        for kernel in KERNELS:
            gen = medians.get((robot, kernel, "generated"))
            batch = [medians.get((robot, kernel, b)) for b in ("batch", "batch-avx2", "batch-sse2")]
            if gen is None or batch[0] is None:
                continue
            cell = lambda x: f"{x:.1f}" if x is not None else "—"
            ratio = lambda x: f"{gen / x:.1f}×" if x else "—"
            rows.append(f"| {LABELS[kernel]} | {gen:.1f} | " + " | ".join(cell(x) for x in batch) +
                        " | " + " | ".join(ratio(x) for x in batch) + " |")
        if not rows:  # an arm compiled on demand has no batch benchmarks
            continue
        lines += [f"#### {robot}", "",
                  "| kernel | one state (ns) | widest (ns/state) | AVX2, 4 | SSE2, 2 "
                  "| one / widest | one / AVX2 | one / SSE2 |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|"] + rows + [""]
    return lines


def replace_section(path, section):
    """Writes `section` (from BEGIN to END) into the page at `path`: in place of the old one,
    or before bench/scaling.py's section, or at the end; a new page gets a title."""
    text = open(path).read() if os.path.exists(path) else "# Benchmarks\n\n"
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END) + 1:]
    elif SCALING_MARK in text:
        text = text[:text.index(SCALING_MARK)] + section + "\n" + text[text.index(SCALING_MARK):]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    with open(path, "w") as f:
        f.write(text)


def write_batches(command, args):
    """--batches: the batch table alone, from one run of the generated kernels and batches."""
    command = command + ["--benchmark_filter=/(generated|batch|batch-avx2|batch-sse2)$"]
    medians = run_medians(command)
    robots = list(dict.fromkeys(robot for robot, _, _ in medians))
    shown = " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in command[:4])
    lines = [BATCH_BEGIN, "", f"- command: `{shown} '{command[-1]}'` (`tools/benchmarks.py "
             f"--batches --repetitions {args.repetitions} --min-time {args.min_time}`)",
             f"- machine: {cpu_model()}, {os.cpu_count()} cores, shared; date: "
             f"{datetime.date.today().isoformat()}", ""]
    lines += batch_tables(medians, robots) + [BATCH_END]
    text = open(args.out).read()
    section = "\n".join(lines) + "\n"
    if BATCH_BEGIN in text and BATCH_END in text:
        text = text[:text.index(BATCH_BEGIN)] + section + text[text.index(BATCH_END) + len(BATCH_END) + 1:]
    else:
        text = text[:text.index(BEGIN)] + section + "\n" + text[text.index(BEGIN):]
    with open(args.out, "w") as f:
        f.write(text)
    print(f"wrote {args.out}")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repetitions", type=int, default=9)
    parser.add_argument("--min-time", type=float, default=0.5)
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bench_kernels"))
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "benchmarks.md"))
    parser.add_argument("--batches", action="store_true",
                        help="run only the generated kernels and their batches, and write only "
                             "the batches' section (between the `batches:` marks)")
    args = parser.parse_args()
    command = [args.binary, f"--benchmark_repetitions={args.repetitions}",
               f"--benchmark_min_time={args.min_time}",
               "--benchmark_report_aggregates_only=true", "--benchmark_format=json"]
    if args.batches:
        return write_batches(command, args)
    medians = run_medians(command)
    robots = []
    for robot, _, _ in medians:
        if robot not in robots:
            robots.append(robot)
    sincos_binary = os.path.join(os.path.dirname(args.binary), "bench_sincos")
    sincos = run_medians([sincos_binary] + command[1:], counters=True) if os.path.exists(sincos_binary) else {}

    shown = " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in command[:4])
    lines = [
        BEGIN,
        "",
        "## Time per call: every kernel of every arm",
        "",
        "Time per call of each kernel, generated vs the numeric reference vs Orocos KDL, measured",
        "side by side in one run of `bench/bench_kernels.cpp` (Google Benchmark; random states",
        "drawn in set-up; CPU time per call, the median of the repetitions). Written by",
        "`tools/benchmarks.py`. *generated*: the kernels as compiled in (sines and cosines of all",
        "a kernel's angles at once, templates/abi/kernel_sincos.h); *from sin/cos*: their `_sincos`",
        "entry points given sin q and cos q (computed in set-up); *libm sin/cos*: the same",
        "sources built with `DHGEN_SINCOS_LIBM`, libm's sin and cos one angle at a time, as the",
        "kernels were before (a module loaded beside the others, the same run).",
        "",
        f"- command: `{shown}` (run by `tools/benchmarks.py --repetitions {args.repetitions} "
        f"--min-time {args.min_time}`; `build/bench_sincos` the same way)",
        f"- machine: {cpu_model()}, {os.cpu_count()} cores; shared, so only ratios measured in",
        "  one run mean much",
        f"- date: {datetime.date.today().isoformat()}",
        "",
    ]
    cell = lambda x: f"{x:.0f}" if x is not None else "—"
    for robot in robots:
        lines += [f"### {robot}", "",
                  "| kernel | generated (ns) | from sin/cos (ns) | libm sin/cos (ns) | numeric (ns) | KDL (ns) "
                  "| libm / generated | numeric / generated | KDL / generated |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for kernel in KERNELS:
            gen = medians.get((robot, kernel, "generated"))
            if gen is None:
                continue
            ratio = lambda x: f"{x / gen:.1f}×" if x is not None and gen > 0 else "—"
            other = [medians.get((robot, kernel, b)) for b in
                     ("generated-sincos", "generated-libm", "numeric", "kdl")]
            lines.append(f"| {LABELS[kernel]} | {cell(gen)} | " + " | ".join(cell(x) for x in other) +
                         f" | {ratio(other[1])} | {ratio(other[2])} | {ratio(other[3])} |")
        lines.append("")
    avx2 = [(r, k) for r in robots for k in KERNELS if (r, k, "generated-avx2") in medians]
    if avx2:
        lines += ["### The generated kernels built with -mavx2", "",
                  "The same sources compiled with `-mavx2` (4 lanes of sines and cosines instead of 2, "
                  "no FMA, so the same results bit for bit).", "",
                  "| arm | " + " | ".join(LABELS[k] for k in KERNELS) + " |",
                  "|---|" + "---|" * len(KERNELS)]
        for robot in robots:
            row = [medians.get((robot, k, "generated-avx2")) for k in KERNELS]
            lines.append(f"| {robot} | " + " | ".join(cell(x) for x in row) + " |")
        lines.append("")
    lines += batch_tables(medians, robots)
    if sincos:
        lines += ["### Sines and cosines: the candidates", "",
                  "`bench/bench_sincos.cpp` in the same way: sin and cos of n angles in [−3, 3] rad "
                  "(n = 5: the PUMA 560's τ), and each candidate's largest distance from libm over "
                  "10⁶ angles in [−10⁴, 10⁴] rad.", "",
                  "| candidate | n = 5 (ns) | n = 1000 (ns per angle) | max ulp from libm |",
                  "|---|---|---|---|"]
        for (_, n, name), (ns, ulp) in sincos.items():
            if n != "5":
                continue
            big = sincos.get(("sincos", "1000", name))
            ulp_text = f"{ulp:.0f}" if ulp is not None else "—"
            lines.append(f"| {name} | {ns:.1f} | {big[0] / 1000:.2f} | {ulp_text} |" if big else
                         f"| {name} | {ns:.1f} | — | {ulp_text} |")
        lines.append("")
    lines += operation_counts(robots) + [END]
    replace_section(args.out, "\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    sys.exit(main())
