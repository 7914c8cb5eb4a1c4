#!/usr/bin/env bash
# Formats C++ sources with clang-format and the project's .clang-format (Google style, 100
# columns). With no arguments: the generator's sources; otherwise the given files or folders.
# --check: change nothing, list the files that are not formatted, exit 1 if there are any.
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
[ $# -gt 0 ] || set -- generator
mapfile -t files < <(find "$@" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)
status=0
for f in "${files[@]}"; do
  if ((check)); then
    clang-format "$f" | cmp -s - "$f" || { echo "$f"; status=1; }
  else
    clang-format -i "$f"
  fi
done
exit $status
