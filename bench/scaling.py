#!/usr/bin/env python3
"""How dhgen's cost grows with the number of joints (docs/benchmarks.md, Scaling).

Builds synthetic serial chains of 2 to 16 and 20 joints (random DH rows and inertias, both DH
conventions, about one prismatic joint in five), and for each one measures
  - generation: `dhgen generate --json`, CPU and wall time and peak resident memory of the
    process (getrusage), medians of --repeats runs,
  - compilation: the generated .cpp built as a shared library at -O2 (as the kernel cache does),
    CPU and wall time and peak memory of the compiler, median of --compile-repeats runs,
  - the op count of every kernel (as `dhgen generate` reports it),
  - time per call of every kernel of that library (bench/scaling_calls.cpp).
Writes CSV, gnuplot figures (SVG and PNG) and the Scaling section of docs/benchmarks.md, with
the growth exponent of each quantity fitted on log-log axes.

  bench/scaling.py [--joints 2,3,...] [--repeats 3] [--out docs/scaling]
  bench/scaling.py --chain 16 [--convention modified] [--seed 1]   # print one model file
"""
import argparse
import datetime
import json
import math
import os
import random
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_JOINTS = list(range(2, 17)) + [20]
# Kernels shown in the tables and figures (`dhgen generate` names), with their short names.
KERNELS = [("fk", "FK"), ("jacobian_geometric", "J"), ("jacobian_dot", "Jdot"),
           ("mass_matrix", "M"), ("coriolis", "C"), ("gravity", "g"),
           ("inverse_dynamics", "tau"), ("kinetic_energy", "T")]
BEGIN = "<!-- scaling: written by bench/scaling.py; everything up to the end mark is replaced -->"
END = "<!-- scaling: end -->"


def number(rng, low, high, digits=3):
    return round(rng.uniform(low, high), digits)


def chain_yaml(n, convention, seed):
    """A random n-joint arm: DH lengths of 0.05-0.5 m, twists mostly quarter turns (as real
    arms have) and now and then a generic one, every joint after the first prismatic with
    probability 0.2, masses 0.5-10 kg, COMs within 0.2 m and physical inertias (principal
    moments a+b, b+c, c+a satisfy the triangle inequality) with small products of inertia."""
    rng = random.Random(1000 * seed + 2 * n + (convention == "modified"))
    lines = [f"name: chain{n}_{convention}",
             f"description: synthetic {n}-joint chain ({convention} DH, seed {seed}) of bench/scaling.py",
             f"convention: {convention}", "gravity: [0, 0, -9.81]", "task: [x, y, z]", "links:"]
    for k in range(n):
        prismatic = k > 0 and rng.random() < 0.2
        alpha = rng.choice(["0", "pi/2", "-pi/2", "pi/2", "-pi/2"])
        if rng.random() < 0.15:
            alpha = str(number(rng, -1.5, 1.5))
        a, b, c = (number(rng, 0.005, 0.2, 4) for _ in range(3))
        diag = [round(b + c, 4), round(c + a, 4), round(a + b, 4)]
        off = [number(rng, -0.2, 0.2, 4) * min(a, b, c) for _ in range(3)]
        off = [round(x, 5) for x in off] if rng.random() < 0.5 else []
        lines += [f"  - joint: {'prismatic' if prismatic else 'revolute'}",
                  f"    a: {number(rng, 0.05, 0.5)}",
                  f"    alpha: {alpha}",
                  f"    d: {number(rng, 0.0, 0.3) if rng.random() < 0.6 else 0}",
                  f"    theta: {'0' if prismatic or rng.random() < 0.7 else str(number(rng, -1, 1))}",
                  f"    mass: {number(rng, 0.5, 10)}",
                  f"    com: [{', '.join(str(number(rng, -0.2, 0.2)) for _ in range(3))}]",
                  f"    inertia: [{', '.join(str(x) for x in diag + off)}]"]
    return "\n".join(lines) + "\n"


def median(values):
    values = sorted(values)
    m = len(values) // 2
    return values[m] if len(values) % 2 else (values[m - 1] + values[m]) / 2


def child_peak(argv):
    """(stdout, wall s, CPU s, peak RSS MB) of argv, measured in a helper process of its own:
    getrusage of its only child. CPU time (user + system) is the measure that the load of a
    shared machine disturbs least."""
    helper = ("import json, resource, subprocess, sys, time\n"
              "t = time.perf_counter()\n"
              "r = subprocess.run(sys.argv[1:], capture_output=True, text=True)\n"
              "w = time.perf_counter() - t\n"
              "u = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
              "print(json.dumps({'rc': r.returncode, 'out': r.stdout, 'err': r.stderr[-2000:],"
              " 'wall': w, 'cpu': u.ru_utime + u.ru_stime, 'rss': u.ru_maxrss / 1024.0}))\n")
    run = subprocess.run([sys.executable, "-c", helper] + argv, capture_output=True, text=True,
                         check=True)
    r = json.loads(run.stdout)
    if r["rc"] != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({r['rc']}):\n{r['err']}")
    return r["out"], r["wall"], r["cpu"], r["rss"]


def eigen_include():
    for d in ["/usr/include/eigen3", "/usr/local/include/eigen3"]:
        if os.path.isdir(d):
            return d
    raise RuntimeError("Eigen 3 headers not found")


def measure(n, convention, args, work):
    name = f"chain{n}_{convention}"
    model = os.path.join(work, name + ".yaml")
    with open(model, "w") as f:
        f.write(chain_yaml(n, convention, args.seed))
    row = {"joints": n, "convention": convention,
           "prismatic": chain_yaml(n, convention, args.seed).count("prismatic")}
    wall, cpu, rss = [], [], []
    for _ in range(args.repeats):
        out, w, c, m = child_peak([args.dhgen, "generate", model, "-o", work, "--json"])
        report = json.loads(out)
        wall.append(w)
        cpu.append(c)
        rss.append(m)
    row.update(generate_s=median(cpu), generate_wall_s=median(wall), peak_mb=median(rss))
    for kernel, short in KERNELS:
        ops = report["kernels"][kernel]
        row[f"{short}_flops"] = ops["mul"] + ops["add"]
    folder = os.path.join(work, name)
    source = os.path.join(folder, name + ".cpp")
    library = os.path.join(folder, name + ".so")
    row["source_kb"] = os.path.getsize(source) / 1024.0
    wall, cpu, rss = [], [], []
    for _ in range(args.compile_repeats):
        _, w, c, m = child_peak([args.compiler, "-std=c++17", "-O2", "-fPIC", "-shared", "-I", folder,
                                 "-I", eigen_include(), "-o", library, source])
        wall.append(w)
        cpu.append(c)
        rss.append(m)
    row.update(compile_s=median(cpu), compile_wall_s=median(wall), compile_peak_mb=median(rss))
    if args.calls:
        run = subprocess.run([args.driver, library, name], capture_output=True, text=True, check=True)
        ns = json.loads(run.stdout)
        for kernel, short in KERNELS:
            row[f"{short}_ns"] = ns[kernel]
    return row


def fit_exponent(ns, values, n_min):
    """Slope of log(value) against log(n) by least squares over n >= n_min."""
    pts = [(math.log(n), math.log(v)) for n, v in zip(ns, values) if n >= n_min and v and v > 0]
    if len({x for x, _ in pts}) < 2:
        return float("nan")
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx


def write_csv(rows, path):
    """One row per chain, the standard chains first (gnuplot draws each convention's line
    through consecutive rows)."""
    rows = sorted(rows, key=lambda r: (r["convention"] != "standard", r["joints"]))
    columns = list(rows[0].keys())
    for r in rows:
        columns += [c for c in r if c not in columns]
    with open(path, "w") as f:
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join(fmt_csv(r.get(c, "")) for c in columns) + "\n")
    return columns


def fmt_csv(v):
    if isinstance(v, float):
        return repr(v)
    return str(v)


def figures(csv_name, columns, out, have_calls):
    """gnuplot scripts reading the CSV by its relative name, run in `out`."""
    col = {c: i + 1 for i, c in enumerate(columns)}
    head = ("set datafile separator ','\nset key top left\nset logscale xy\n"
            "set xlabel 'joints n (lines: standard DH; points alone: modified DH)'\nset grid\n"
            "set xrange [1.8:26]\nset xtics (2,3,4,6,8,10,12,16,20,24)\n")
    std = f"(strcol({col['convention']}) eq 'standard' ? ${{}} : 1/0)"
    mod = f"(strcol({col['convention']}) eq 'modified' ? ${{}} : 1/0)"

    def series(column, title, style):
        c = col[column]
        return (f"'{csv_name}' every ::1 using 1:{std.format(c)} with linespoints {style} "
                f"title '{title}', "
                f"'{csv_name}' every ::1 using 1:{mod.format(c)} with points {style} notitle")

    plots = {
        "scaling_build": ("set ylabel 'seconds'\nset title 'Generation and -O2 compilation'\n",
                          [("generate_s", "generate", "lt 1 pt 7"), ("compile_s", "compile -O2", "lt 2 pt 5")]),
        "scaling_memory": ("set ylabel 'peak resident memory (MB)'\nset title 'Peak memory'\n",
                           [("peak_mb", "generator", "lt 1 pt 7"),
                            ("compile_peak_mb", "compiler", "lt 2 pt 5")]),
        "scaling_ops": ("set ylabel 'flops (mul + add)'\nset title 'Operation count per kernel'\n"
                        "set key top left maxrows 4\n",
                        [(f"{s}_flops", s, f"lt {i + 1} pt {i + 4}") for i, (_, s) in enumerate(KERNELS)]),
    }
    if have_calls:
        plots["scaling_calls"] = ("set ylabel 'ns per call'\nset title 'Time per call (generated)'\n"
                                  "set key top left maxrows 4\n",
                                  [(f"{s}_ns", s, f"lt {i + 1} pt {i + 4}") for i, (_, s) in enumerate(KERNELS)])
    script = ""
    for name, (setup, lines) in plots.items():
        for fmt, ext in [("svg size 720,480 dynamic background rgb 'white'", "svg"),
                         ("pngcairo size 720,480", "png")]:
            script += f"reset\nset terminal {fmt}\nset output '{name}.{ext}'\n{head}{setup}"
            script += "plot " + ", ".join(series(*l) for l in lines) + "\nunset output\n"
    with open(os.path.join(out, "scaling.gp"), "w") as f:
        f.write(script)
    gnuplot = shutil.which("gnuplot")
    if not gnuplot:
        print("gnuplot not found: figures not rendered", file=sys.stderr)
        return []
    subprocess.run([gnuplot, "scaling.gp"], cwd=out, check=True)
    return list(plots)


def markdown(rows, exponents, args, figure_names, command):
    rel = os.path.relpath(args.out, os.path.join(ROOT, "docs"))
    std = [r for r in rows if r["convention"] == "standard"]
    lines = [BEGIN, "", "## Scaling with the number of joints", "",
             "Synthetic chains with random DH rows and inertias (`bench/scaling.py`: lengths "
             "0.05–0.5 m, twists mostly ±π/2 or 0 and one in seven generic, about one prismatic "
             "joint in five, physical inertias with products of inertia on half the links), one "
             "chain per convention and size. Generation is the CPU time (user + system) of "
             "`dhgen generate` and its peak resident memory; compilation is the CPU time of "
             "the system compiler building the generated source as a shared library at -O2, "
             "as the kernel cache does (CPU time, because wall time on this shared machine "
             "is mostly waiting for a core; the CSV has both); time per call is "
             "`bench/scaling_calls.cpp`'s median of 5 rounds over 64 random states. Medians of "
             f"{args.repeats} generation runs and {args.compile_repeats} compilation(s).", "",
             f"- command: `{command}`",
             f"- date: {datetime.date.today().isoformat()}; machine: 2 shared cores, so the "
             "absolute times carry the load of the moment; the exponents and ratios within one "
             "run are what the run shows", "",
             "| n | prism. | generate (s) | peak (MB) | compile -O2 (s) | source (kB) | "
             + " | ".join(f"{s} flops" for _, s in KERNELS) + " |",
             "|" + "---|" * (6 + len(KERNELS))]
    for r in std:
        lines.append(f"| {r['joints']} | {r['prismatic']} | {r['generate_s']:.3f} | {r['peak_mb']:.0f} | "
                     f"{r['compile_s']:.2f} | {r['source_kb']:.0f} | "
                     + " | ".join(str(r[f'{s}_flops']) for _, s in KERNELS) + " |")
    lines += ["", "Standard-convention chains; the modified ones (in the CSV and the figures) "
              "differ by a few per cent.", ""]
    if "M_ns" in rows[0]:
        lines += ["Time per call of the generated kernels (ns):", "",
                  "| n | " + " | ".join(f"{s}" for _, s in KERNELS) + " |",
                  "|" + "---|" * (1 + len(KERNELS))]
        for r in std:
            lines.append(f"| {r['joints']} | " + " | ".join(f"{r[f'{s}_ns']:.0f}" for _, s in KERNELS) + " |")
        lines.append("")
    lines += [f"Growth exponents p of value ∝ n^p, least squares on log-log axes over n ≥ "
              f"{args.fit_from}, both conventions:", "",
              "| quantity | exponent |", "|---|---|"]
    for q, p in exponents:
        lines.append(f"| {q} | {p:.2f} |")
    lines.append("")
    for name in figure_names:
        lines.append(f"![{name}]({rel}/{name}.svg)")
    lines += ["", f"Data: [{rel}/scaling.csv]({rel}/scaling.csv).", "", END]
    return "\n".join(lines) + "\n"


def replace_section(path, section):
    text = open(path).read() if os.path.exists(path) else "# Benchmarks\n"
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END) + 1:]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    with open(path, "w") as f:
        f.write(text)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--chain", type=int, help="print the model file of one chain and stop")
    parser.add_argument("--convention", default="standard", choices=["standard", "modified"])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--joints", default=",".join(map(str, DEFAULT_JOINTS)))
    parser.add_argument("--conventions", default="standard,modified")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--compile-repeats", type=int, default=1)
    parser.add_argument("--no-calls", dest="calls", action="store_false",
                        help="skip the time per call (bench/scaling_calls.cpp)")
    parser.add_argument("--from-log", help="report the rows a previous run printed on stderr")
    parser.add_argument("--fit-from", type=int, default=6)
    parser.add_argument("--dhgen", default=os.path.join(ROOT, "build", "dhgen"))
    parser.add_argument("--compiler", default=os.environ.get("CXX", "c++"))
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "scaling"))
    parser.add_argument("--doc", default=os.path.join(ROOT, "docs", "benchmarks.md"))
    args = parser.parse_args()
    if args.chain:
        sys.stdout.write(chain_yaml(args.chain, args.convention, args.seed))
        return
    os.makedirs(args.out, exist_ok=True)
    rows = []
    if args.from_log:
        with open(args.from_log) as f:
            rows = [json.loads(line) for line in f if line.startswith("{")]
    else:
        rows = measure_all(args)
    report(rows, args)


def measure_all(args):
    """One row per chain; each is also printed on stderr as JSON (what --from-log reads)."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="dhgen-scaling-") as work:
        if args.calls:
            args.driver = os.path.join(work, "scaling_calls")
            subprocess.run([args.compiler, "-std=c++17", "-O2", "-o", args.driver,
                            os.path.join(ROOT, "bench", "scaling_calls.cpp"), "-ldl"], check=True)
        for n in [int(x) for x in args.joints.split(",")]:
            for convention in args.conventions.split(","):
                row = measure(n, convention, args, work)
                rows.append(row)
                print(json.dumps(row), file=sys.stderr, flush=True)
    return rows


def report(rows, args):
    """The CSV, the fitted exponents, the figures and the section of docs/benchmarks.md."""
    columns = write_csv(rows, os.path.join(args.out, "scaling.csv"))
    ns = [r["joints"] for r in rows]
    quantities = [("generation time", "generate_s"), ("generator peak memory", "peak_mb"),
                  ("compile time -O2", "compile_s"), ("source size", "source_kb")]
    # The compiler's fixed cost (the headers, ~2.5 s) hides the growth of the rest.
    base = min(r["compile_s"] for r in rows if r["joints"] == min(ns))
    for r in rows:
        r["compile_beyond_headers_s"] = max(r["compile_s"] - base, 1e-3)
    quantities.insert(3, (f"compile time -O2 beyond the {min(ns)}-joint one", "compile_beyond_headers_s"))
    quantities += [(f"{s} flops", f"{s}_flops") for _, s in KERNELS]
    if args.calls:
        quantities += [(f"{s} ns per call", f"{s}_ns") for _, s in KERNELS]
    exponents = [(q, fit_exponent(ns, [r[c] for r in rows], args.fit_from)) for q, c in quantities]
    for q, p in exponents:
        print(f"{q:28s} n^{p:.2f}")
    names = figures("scaling.csv", columns, args.out, args.calls)
    command = "bench/scaling.py " + " ".join(
        a for a in sys.argv[1:] if not a.startswith(("--dhgen", "--out", "--doc", "--from-log", "/")))
    replace_section(args.doc, markdown(rows, exponents, args, names, command.strip()))


if __name__ == "__main__":
    main()
