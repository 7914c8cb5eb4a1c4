#!/usr/bin/env python3
"""Fails if a function in runtime/, apps/, generator/ or python/ is longer than 80 lines or a
.cpp there longer than 500 lines (docs/design.md, Sizes; issue #20 §3).

A function's length is the lines from its opening brace to its closing one. Functions are
found by braces, with comments, strings and character literals blanked first: a brace block
at namespace, class or extern "C" level whose head (the text since the previous ';', '{' or
'}') holds a '(' is a function; one whose head names namespace/struct/class/union/enum is
looked into; any other (an initialiser: a data table) is neither. Lambdas count towards the
function that holds them.

Usage: function_lengths.py ROOT [--list N]  (--list: print the N longest and largest, pass)
"""
import re
import sys
from pathlib import Path

FOLDERS = ["runtime", "apps", "generator", "python"]
MAX_FUNCTION = 80
MAX_FILE = 500
# Explicit exceptions, each with its reason.
FUNCTION_EXCEPTIONS = {
    # The pybind11 module: one statement per bound name, a table in the form pybind11 needs.
    ("python/dhgen_module.cpp", "PYBIND11_MODULE"),
}
FILE_EXCEPTIONS = {
    # The pybind11 module: the bindings of the whole runtime, one definition per name.
    "python/dhgen_module.cpp",
}
# Not split yet (#20 §3): each entry here is work left, not a reason.
PENDING_FUNCTIONS: set = set()
PENDING_FILES: set = set()
CONTAINER = re.compile(r"\b(namespace|struct|class|union|enum)\b|\bextern\s*\"\"")


def blank(text):
    """Comments, strings and character literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and not (i and (text[i - 1].isalnum() or text[i - 1] == "_")):
            k = text.find("(", i + 2)
            delim = ")" + text[i + 2:k] + '"'
            j = text.find(delim, k)
            j = n if j < 0 else j + len(delim)
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i and text[i - 1].isalnum():  # a digit separator: 1'000
                out.append(c)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (j - i - 1) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """(name, first line, line count) of every function body in a C++ source."""
    code = blank(text)
    found = []
    stack = []  # for each open brace: "container", "function" or "other", start offset
    head_start = 0
    for i, c in enumerate(code):
        if c == ";":
            head_start = i + 1
        elif c == "{":
            inside = [k for k, _ in stack]
            if "function" in inside or "other" in inside:
                stack.append(("other", i))
            else:
                head = code[head_start:i]
                head = re.sub(r"^\s*(public|private|protected)\s*:", "", head)
                if CONTAINER.search(head) and "(" not in head.split("=")[0].replace("extern", ""):
                    kind = "container"
                elif "(" in head and not head.rstrip().endswith("="):
                    kind = "function"
                    name = re.findall(r"([A-Za-z_~][A-Za-z_0-9:~]*(?:operator\s*\S+?)?)\s*\(", head)
                    found.append([name[0] if name else "?", i, None])
                else:
                    kind = "other"
                stack.append((kind, i))
            head_start = i + 1
        elif c == "}":
            kind, start = stack.pop() if stack else ("other", 0)
            if kind == "function":
                for f in reversed(found):
                    if f[1] == start:
                        f[2] = i
                        break
            head_start = i + 1
    lines = []
    for name, start, end in found:
        if end is None:
            continue
        first = code.count("\n", 0, start) + 1
        last = code.count("\n", 0, end) + 1
        lines.append((name, first, last - first + 1))
    return lines


def main(argv):
    root = Path(argv[1])
    list_n = int(argv[argv.index("--list") + 1]) if "--list" in argv else 0
    all_functions, all_files = [], []
    for folder in FOLDERS:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".cpp", ".hpp", ".h", ".inc") or not path.is_file():
                continue
            rel = path.relative_to(root).as_posix()
            text = path.read_text(encoding="utf-8")
            if path.suffix == ".cpp":
                all_files.append((text.count("\n"), rel))
            for name, line, count in functions(text):
                all_functions.append((count, rel, line, name))
    all_functions.sort(reverse=True)
    all_files.sort(reverse=True)
    if list_n:
        for count, rel, line, name in all_functions[:list_n]:
            print(f"{count:5d}  {rel}:{line}  {name}")
        print()
        for count, rel in all_files[:list_n]:
            print(f"{count:5d}  {rel}")
        return 0
    failures = [f"{rel}:{line}: function {name} is {count} lines (at most {MAX_FUNCTION})"
                for count, rel, line, name in all_functions
                if count > MAX_FUNCTION
                and (rel, name.split("::")[-1]) not in FUNCTION_EXCEPTIONS | PENDING_FUNCTIONS]
    failures += [f"{rel}: {count} lines (at most {MAX_FILE} for a .cpp)"
                 for count, rel in all_files if count > MAX_FILE and rel not in FILE_EXCEPTIONS | PENDING_FILES]
    over = {(rel, name.split("::")[-1]) for count, rel, _, name in all_functions if count > MAX_FUNCTION}
    over |= {rel for count, rel in all_files if count > MAX_FILE}
    failures += [f"{entry}: within the limits now, remove it from PENDING in {Path(__file__).name}"
                 for entry in sorted(PENDING_FUNCTIONS | PENDING_FILES, key=str) if entry not in over]
    for line in failures:
        print(line)
    if failures:
        print(f"{len(failures)} over the limits: split them along their seams (docs/design.md, Sizes)")
        return 1
    print(f"{len(all_functions)} functions, {len(all_files)} .cpp files: all within the limits")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
