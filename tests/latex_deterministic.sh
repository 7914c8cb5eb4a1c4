#!/bin/sh
# Generates one model's LaTeX document RUNS times, each in a new process, and requires every
# run to give the same bytes (docs/testing.md). Each process is loaded
# at other addresses, and GiNaC's hashes, hence its order of terms, follow them: a
# simplification that depended on that order gave puma3.tex two forms, in about one run of 20.
# Usage: latex_deterministic.sh DHGEN MODEL OUT_DIR RUNS
set -eu
dhgen=$1 model=$2 out=$3 runs=$4
robot=$(basename "$model" .yaml)
rm -rf "$out"
mkdir -p "$out"
i=0
while [ "$i" -lt "$runs" ]; do
  "$dhgen" generate "$model" -o "$out/$i" --latex --quiet
  if [ "$i" -gt 0 ] && ! cmp -s "$out/0/$robot/$robot.tex" "$out/$i/$robot/$robot.tex"; then
    echo "run $i wrote another $robot.tex than run 0:"
    diff "$out/0/$robot/$robot.tex" "$out/$i/$robot/$robot.tex" | head -n 20
    exit 1
  fi
  i=$((i + 1))
done
echo "$runs runs, one $robot.tex"
