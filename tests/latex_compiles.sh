#!/bin/sh
# Generates one model's LaTeX document and compiles it with pdflatex: it must give a PDF with
# no error and no line wider than the page (docs/design.md, Stages of the generator). Exits
# 77, which ctest reports as skipped, where pdflatex is not installed (Debian:
# texlive-latex-base and texlive-latex-recommended; tools/setup.sh installs them).
# Usage: latex_compiles.sh DHGEN MODEL OUT_DIR
set -eu
dhgen=$1 model=$2 out=$3
if ! command -v pdflatex >/dev/null 2>&1; then
  echo "skipped: pdflatex is not installed (texlive-latex-base, texlive-latex-recommended)"
  exit 77
fi
robot=$(basename "$model" .yaml)
rm -rf "$out"
mkdir -p "$out"
"$dhgen" generate "$model" -o "$out" --latex --quiet
cd "$out/$robot"
if ! pdflatex -halt-on-error -interaction=nonstopmode -no-shell-escape "$robot.tex" \
    >pdflatex.out 2>&1 </dev/null; then
  echo "pdflatex failed on $out/$robot/$robot.tex:"
  grep -A 4 '^!' "$robot.log" || tail -n 30 pdflatex.out
  exit 1
fi
grep -o 'Output written on .*' "$robot.log"
if grep -q '^Overfull \\hbox' "$robot.log"; then
  echo "lines wider than the page in $out/$robot/$robot.tex:"
  grep -A 1 '^Overfull \\hbox' "$robot.log"
  exit 1
fi
