#!/usr/bin/env python3
"""Static-analysis gate: cppcheck's MISRA C:2012 addon or clang-tidy, against a committed list.

    static_gate.py misra --deviations tests/verify/misra-deviations.txt -I... -- FILE.c ...
    static_gate.py tidy  --deviations tests/verify/tidy-suppressions.txt --header-filter RE \
                         -I... -- FILE.c ...

Every finding the tool reports must be covered by a line of the list; every line of the list
must cover at least one finding (a stale deviation fails too, so the list shrinks as code is
fixed). A list line is

    RULE  PLACE  REASON...

RULE    a MISRA rule number ("15.5") or a clang-tidy check name ("cert-err33-c"); fnmatch
        globs allowed ("*" = every rule, for generated code)
PLACE   a path glob relative to the repository ("firmware/flash/*", "build/gen/*"), optionally
        ":FUNCTION" (a function name glob) to narrow it to findings inside that function
REASON  why the rule does not apply there (required: a deviation without a reason is refused)

`#` starts a comment line. The summary (findings per rule and folder, which deviation covers
how many) goes to stdout and, with --report, to a file. Exit status: 0 clean, 1 uncovered
findings or stale deviations, 2 a usage error or a tool that failed to run.
"""
from __future__ import annotations

import argparse
import collections
import fnmatch
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Finding:
    path: str  # relative to the repository root
    line: int
    rule: str  # "15.5" or "cert-err33-c"
    message: str

    def where(self) -> str:
        return f"{self.path}:{self.line}"


@dataclass
class Deviation:
    lineno: int
    rule: str
    path_glob: str
    func_glob: str | None
    reason: str
    used: int = 0

    def covers(self, f: Finding, func: str | None) -> bool:
        if not fnmatch.fnmatchcase(f.rule, self.rule):
            return False
        if not fnmatch.fnmatchcase(f.path, self.path_glob):
            return False
        return self.func_glob is None or (func is not None and fnmatch.fnmatchcase(func, self.func_glob))

    def text(self) -> str:
        place = self.path_glob + (f":{self.func_glob}" if self.func_glob else "")
        return f"{self.rule} {place}"


def load_deviations(path: Path) -> list[Deviation]:
    out = []
    for n, raw in enumerate(path.read_text().splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        parts = line.split(None, 2)
        if len(parts) < 3 or not parts[2].strip():
            raise SystemExit(f"{path}:{n}: want 'RULE PLACE REASON', got {raw!r}")
        place = parts[1]
        func = None
        if ":" in place:
            place, func = place.split(":", 1)
        out.append(Deviation(n, parts[0], place, func, parts[2].strip()))
    return out


# A function definition in this code base: a line at column 0 that names a function and is no
# declaration, then its body up to the next "}" at column 0 (or a one-line body).
_FUNC_ONE_LINE = re.compile(r"^(?!typedef|struct|enum|union|#|/\*|\s)[^=;{]*?\b([A-Za-z_]\w*)\s*\([^;{]*\)\s*\{.*\}\s*$")
_FUNC_HEAD = re.compile(r"^(?!typedef|struct|enum|union|_Static_assert|#|/\*|\s)[^;=]*?\b([A-Za-z_]\w*)\s*\([^;]*$")


def function_ranges(path: Path) -> list[tuple[int, int, str]]:
    ranges = []
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError:
        return ranges
    start = name = None
    for i, text in enumerate(lines, 1):
        if start is None:
            one = _FUNC_ONE_LINE.match(text)
            m = _FUNC_HEAD.match(text)
            if one:
                ranges.append((i, i, one.group(1)))
            elif m:
                start, name = i, m.group(1)
        elif text.startswith("}"):
            ranges.append((start, i, name))
            start = name = None
        elif text and not text[0].isspace() and text[0] not in "{)" and not text.startswith("//"):
            if not _FUNC_HEAD.match(text) and "(" not in text and not text.rstrip().endswith(","):
                start = name = None  # it was no function after all
    return ranges


class FunctionIndex:
    def __init__(self, root: Path) -> None:
        self.root = root
        self.cache: dict[str, list[tuple[int, int, str]]] = {}

    def lookup(self, f: Finding) -> str | None:
        if f.path not in self.cache:
            self.cache[f.path] = function_ranges(self.root / f.path)
        for lo, hi, name in self.cache[f.path]:
            if lo <= f.line <= hi:
                return name
        return None


def rel(path: str, root: Path) -> str:
    p = Path(path)
    if not p.is_absolute():
        p = (Path.cwd() / p)
    try:
        return os.path.relpath(p.resolve(), root)
    except ValueError:
        return str(p)


# ---- the tools ------------------------------------------------------------------------------
_CPPCHECK_LINE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<id>[^:]+):(?P<msg>.*)$")


def run_misra(files: list[str], incs: list[str], defines: list[str], root: Path) -> list[Finding]:
    cmd = ["cppcheck", "--addon=misra", "--std=c11", "--quiet", "--error-exitcode=0",
           "--template={file}:{line}:{id}:{message}", *[f"-I{i}" for i in incs],
           *[f"-D{d}" for d in defines], *files]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout + r.stderr)
        raise SystemExit(2)
    out = []
    for line in r.stderr.splitlines():
        m = _CPPCHECK_LINE.match(line)
        if not m:
            continue
        ident = m.group("id")
        if ident.startswith("misra-c2012-"):
            rule = ident[len("misra-c2012-"):]
        elif ident in ("missingInclude", "missingIncludeSystem", "checkersReport"):
            continue
        else:
            rule = "cppcheck-" + ident  # a parse problem would hide findings: it must be seen
        msg = m.group("msg").strip()
        if "--rule-texts" in msg:  # Debian ships no rule texts: show the source line instead
            msg = "misra violation"
        out.append(Finding(rel(m.group("file"), root), int(m.group("line")), rule, msg))
    return out


_TIDY_LINE = re.compile(r"^(?P<file>/[^:]+|[^:\s][^:]*):(?P<line>\d+):\d+: (?:warning|error): "
                        r"(?P<msg>.*) \[(?P<check>[^\]]+)\]$")


def run_tidy(files: list[str], incs: list[str], defines: list[str], root: Path,
             header_filter: str, jobs: int) -> list[Finding]:
    flags = ["-std=c11", *[f"-I{i}" for i in incs], *[f"-D{d}" for d in defines]]

    def one(src: str) -> tuple[str, int, str]:
        cmd = ["clang-tidy", "--quiet", f"--header-filter={header_filter}", src, "--", *flags]
        r = subprocess.run(cmd, capture_output=True, text=True)
        return src, r.returncode, r.stdout + r.stderr

    out = []
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for src, rc, text in pool.map(one, files):
            hits = 0
            for line in text.splitlines():
                m = _TIDY_LINE.match(line)
                if m:
                    hits += 1
                    for check in m.group("check").split(","):
                        out.append(Finding(rel(m.group("file"), root), int(m.group("line")),
                                           check, m.group("msg").strip()))
            if rc != 0 and hits == 0:
                sys.stderr.write(f"clang-tidy failed on {src}:\n{text}")
                raise SystemExit(2)
    return out


def nolint_comments(files: list[str], root: Path) -> list[Finding]:
    """A NOLINT in the code is itself a finding: its reason belongs in the suppression list."""
    out = []
    for src in files:
        for n, text in enumerate(Path(src).read_text(errors="replace").splitlines(), 1):
            if "NOLINT" in text:
                out.append(Finding(rel(src, root), n, "NOLINT", "a NOLINT comment in the source"))
    return out


def source_line(root: Path, f: Finding) -> str:
    try:
        return (root / f.path).read_text(errors="replace").splitlines()[f.line - 1].strip()
    except (OSError, IndexError):
        return ""


# ---- the gate -------------------------------------------------------------------------------
def folder(path: str) -> str:
    parts = path.split("/")
    return "/".join(parts[:2]) if len(parts) > 2 else parts[0]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="example:\n  static_gate.py misra --deviations "
                                        "tests/verify/misra-deviations.txt -I firmware/core -- "
                                        "firmware/core/*.c")
    ap.add_argument("tool", choices=["misra", "tidy"])
    ap.add_argument("--deviations", type=Path, required=True)
    ap.add_argument("-I", dest="incs", action="append", default=[])
    ap.add_argument("-D", dest="defines", action="append", default=[])
    ap.add_argument("--header-filter", default="^$")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--report", type=Path, help="also write the summary and findings here")
    ap.add_argument("--root", type=Path, default=Path.cwd())
    ap.add_argument("files", nargs="+")
    args = ap.parse_args()
    root = args.root.resolve()

    devs = load_deviations(args.deviations)
    if args.tool == "misra":
        found = run_misra(args.files, args.incs, args.defines, root)
    else:
        found = run_tidy(args.files, args.incs, args.defines, root, args.header_filter, args.jobs)
        found += nolint_comments(args.files, root)
    findings = sorted(set(found), key=lambda f: (f.path, f.line, f.rule))

    funcs = FunctionIndex(root)
    uncovered = []
    matched: set[int] = set()  # deviations that cover at least one finding
    for f in findings:
        func = funcs.lookup(f)
        match = [d for d in devs if d.covers(f, func)]
        if not match:
            uncovered.append((f, func))
            continue
        matched.update(id(d) for d in match)
        # The count goes to the most specific line: function-scoped, then the longest literal path.
        best = max(match, key=lambda d: (d.func_glob is not None,
                                         len(d.path_glob.replace("*", "")), -d.lineno))
        best.used += 1
    stale = [d for d in devs if id(d) not in matched]

    lines = []
    per = collections.Counter((folder(f.path), f.rule) for f in findings)
    lines.append(f"{args.tool}: {len(findings)} findings in {len({f.path for f in findings})} files, "
                 f"{len(findings) - len(uncovered)} covered by {len(devs)} deviations, "
                 f"{len(uncovered)} not covered, {len(stale)} stale deviations")
    lines.append("findings per folder and rule:")
    for (fold, rule), n in sorted(per.items()):
        lines.append(f"  {fold:<22} {rule:<28} {n:4d}")
    lines.append("deviations (findings each covers as the most specific match):")
    for d in devs:
        lines.append(f"  {args.deviations}:{d.lineno}: {d.text():<60} {d.used:4d}")
    if uncovered:
        lines.append("NOT COVERED (fix the code, or add a deviation with its reason):")
        for f, func in uncovered:
            lines.append(f"  {f.where()}: {f.rule} [{func or '-'}] {f.message}: {source_line(root, f)}")
        groups = collections.Counter((f.rule, folder(f.path)) for f, _ in uncovered)
        lines.append("as list lines (write the reason, or fix the code):")
        for (rule, fold), n in sorted(groups.items()):
            lines.append(f"  {rule:<5} {fold + '/*':<22} PENDING ({n}): REASON")
    if stale:
        lines.append("STALE (matches no finding any more: delete the line):")
        for d in stale:
            lines.append(f"  {args.deviations}:{d.lineno}: {d.text()}")
    text = "\n".join(lines) + "\n"
    if args.report:
        args.report.parent.mkdir(parents=True, exist_ok=True)
        body = "".join(f"{f.where()}: {f.rule} [{funcs.lookup(f) or '-'}] {source_line(root, f)}\n"
                       for f in findings)
        args.report.write_text(text + "all findings:\n" + body)
    sys.stdout.write(text)
    return 1 if uncovered or stale else 0


if __name__ == "__main__":
    sys.exit(main())
