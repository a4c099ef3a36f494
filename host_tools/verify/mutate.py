#!/usr/bin/env python3
"""Mutation testing of C sources against their cmocka unit tests.

    mutate.py --files firmware/can/*.c --test build/tests/can/test_crc8 \
              --test 'build/tests/flash/test_table_source tables/sedan.bin ...' \
              --test 'LATCTL_ENVELOPE_CLI=build/tests/envelope_cli .venv/bin/pytest -q tests/...' \
              --survivors tests/verify/mutation-survivors.txt --out build/mutation \
              [--sample 40 --seed 14] [--jobs 2] [--min-kill 95]

For every source file, every mutant of the operator classes below is written to its own copy
under --out (the tracked file is never touched), the test programs whose build depends on that
file (found with `make -n -W FILE`) are rebuilt from the copy into the mutant's own directory,
and run one after another until one fails (killed), all pass (survived), one runs past its
time limit (timeout, counted as killed) or the copy does not compile (compile error, not
counted). -Werror is dropped for mutants, so a mutant that only warns still runs, and they
build at -O0 (compile time dominates).

Operator classes:
  relational   <  <=  >  >=   (boundary: < to <=, <= to <, > to >=, >= to >)
  equality     == to !=, != to ==
  logical      && to ||, || to &&
  arithmetic   binary + to -, - to +, * to /, / to *
  bitwise      binary & to |, | to &, ^ to &, << to >>, >> to <<
  negation     !x to x
  constant     integer 0 to 1, 1 to 0 (any suffix); 0.0f to 1.0f, 1.0f to 0.0f
  return       return true to return false and back

A mutant's id does not change when lines move: file|function|hash of the line's text|the
index among equal (function, line text, change) matches|what changed. The survivors list has one `ID  REASON` per line
(why the mutant is equivalent, or why its survival is accepted). The run fails when the kill
rate (killed + timeout over the mutants that compiled, less those the list names: the usual
mutation score, equivalent mutants left out) is below --min-kill, when a mutant survives that
the list does not name, or when a list line names a mutant that no longer exists or was killed
(stale). Reports: OUT/report.txt (every mutant) and
OUT/survivors.txt (ready to paste, with a placeholder reason).
"""
from __future__ import annotations

import argparse
import hashlib
import os
import random
import re
import shlex
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

# ---- C tokens -------------------------------------------------------------------------------
_TOKEN = re.compile(r"""
    (?P<comment>/\*.*?\*/|//[^\n]*)
  | (?P<string>"(?:\\.|[^"\\\n])*"|'(?:\\.|[^'\\\n])*')
  | (?P<number>(?:0[xX][0-9A-Fa-f]+|\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)[uUlLfF]*)
  | (?P<ident>[A-Za-z_]\w*)
  | (?P<op><<=|>>=|->|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||[-+*/%&|^!~<>=?:;,.(){}\[\]])
  | (?P<space>\s+)
  | (?P<other>.)
""", re.S | re.X)

_OPERAND_END = {")", "]"}
_TYPE_WORDS = {"int", "char", "float", "double", "void", "unsigned", "signed", "long", "short",
               "bool", "const", "volatile", "struct", "union", "enum", "return", "sizeof",
               "case", "restrict"}


def _is_type(word: str) -> bool:
    return word in _TYPE_WORDS or word.endswith("_t")


@dataclass(frozen=True)
class Mutant:
    path: str
    line: int
    start: int  # offset in the file text
    end: int
    orig: str
    repl: str
    klass: str
    ident: str

    def describe(self) -> str:
        return f"{self.path}:{self.line}: {self.klass} {self.orig} -> {self.repl}"


def _preprocessor_spans(text: str) -> list[tuple[int, int]]:
    spans = []
    for m in re.finditer(r"^[ \t]*#(?:[^\n\\]|\\.)*(?:\\\n(?:[^\n\\]|\\.)*)*", text, re.M):
        spans.append((m.start(), m.end()))
    return spans


def _function_at(lines: list[str], lineno: int) -> str:
    for i in range(lineno - 1, -1, -1):
        m = re.match(r"^(?!typedef|struct|enum|union|#|\s|/\*)[^;=]*?\b([A-Za-z_]\w*)\s*\(", lines[i])
        if m:
            return m.group(1)
        if lines[i].startswith("}") and i != lineno - 1:
            return "-"
    return "-"


def mutants_of(path: str, text: str) -> list[Mutant]:
    pp = _preprocessor_spans(text)
    toks = [(m.lastgroup, m.group(), m.start()) for m in _TOKEN.finditer(text)]
    code = [(k, v, s) for k, v, s in toks if k not in ("comment", "space")]
    lines = text.splitlines()
    out: list[Mutant] = []
    per_line_index: dict[tuple[str, str, str], int] = {}

    def in_pp(pos: int) -> bool:
        return any(a <= pos < b for a, b in pp)

    def add(i: int, repl: str, klass: str, start: int | None = None, end: int | None = None,
            orig: str | None = None) -> None:
        k, v, s = code[i]
        start = s if start is None else start
        end = s + len(v) if end is None else end
        orig = v if orig is None else orig
        line = text.count("\n", 0, start) + 1
        src = lines[line - 1].strip()
        h = hashlib.sha1(src.encode()).hexdigest()[:8]
        func = _function_at(lines, line)
        # Equal lines in one function (two `return false;`) are told apart by their order.
        key = (func, h, f"{orig}>{repl}")
        n = per_line_index.get(key, 0)
        per_line_index[key] = n + 1
        ident = f"{path}|{func}|{h}|{n}|{klass}:{orig}>{repl}"
        out.append(Mutant(path, line, start, end, orig, repl, klass, ident))

    depth_static = False
    for i, (k, v, s) in enumerate(code):
        if in_pp(s):
            continue
        prev = code[i - 1] if i > 0 else ("op", ";", 0)
        nxt = code[i + 1] if i + 1 < len(code) else ("op", ";", 0)
        if k == "ident" and v in ("_Static_assert", "static_assert"):
            depth_static = True
        if depth_static:
            if k == "op" and v == ";":
                depth_static = False
            continue
        # A `*` or `&` after a type name declares a pointer or takes an address: not an operator.
        binary = (prev[0] == "number" or prev[1] in _OPERAND_END
                  or (prev[0] == "ident" and not _is_type(prev[1])))
        if k == "op":
            if v in ("<", "<=", ">", ">="):
                add(i, {"<": "<=", "<=": "<", ">": ">=", ">=": ">"}[v], "relational")
            elif v in ("==", "!="):
                add(i, "!=" if v == "==" else "==", "equality")
            elif v in ("&&", "||"):
                add(i, "||" if v == "&&" else "&&", "logical")
            elif v in ("+", "-", "*", "/") and binary and not (v == "*" and prev[1] == "sizeof"):
                add(i, {"+": "-", "-": "+", "*": "/", "/": "*"}[v], "arithmetic")
            elif v in ("&", "|", "^") and binary:
                add(i, {"&": "|", "|": "&", "^": "&"}[v], "bitwise")
            elif v in ("<<", ">>"):
                add(i, ">>" if v == "<<" else "<<", "bitwise")
            elif v == "!":
                add(i, "", "negation")
        elif k == "number":
            m = re.fullmatch(r"([01])([uUlL]*)", v)
            if m:
                add(i, ("1" if m.group(1) == "0" else "0") + m.group(2), "constant")
            m = re.fullmatch(r"([01])\.0*([fF]?)", v)
            if m:
                add(i, ("1" if m.group(1) == "0" else "0") + ".0" + m.group(2), "constant")
        elif k == "ident" and v in ("true", "false") and prev[1] == "return":
            add(i, "false" if v == "true" else "true", "return")
    return out


def apply(text: str, m: Mutant) -> str:
    return text[:m.start] + m.repl + text[m.end:]


# ---- builds ---------------------------------------------------------------------------------
def logical_lines(text: str) -> list[str]:
    return [ln for ln in text.replace("\\\n", " ").splitlines() if ln.strip()]


def build_plan(src: str, binaries: list[str]) -> list[list[str]]:
    """The commands that rebuild `binaries` when `src` changes (make's own recipes)."""
    r = subprocess.run(["make", "--no-print-directory", "-n", "-W", src, *binaries],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"make -n -W {src}: {r.stderr.strip()}")
    cmds = []
    for ln in logical_lines(r.stdout):
        words = shlex.split(ln)
        # Only compiles, links and archives: anything else make would run (a code generator, the
        # deps installer) is shared with the unmutated build and never repeated per mutant.
        if not words or Path(words[0]).name not in ("cc", "gcc", "c++", "g++", "clang", "ar"):
            continue
        cmds.append(words)
    return cmds


def output_of(words: list[str]) -> str | None:
    if "-o" in words:
        return words[words.index("-o") + 1]
    if words and words[0].endswith("ar") and len(words) > 2:
        return words[2]
    return None


@dataclass
class Test:
    """A test program make builds (`binary`), run with `args`; or, with `env_var` set, a command
    (`args`, e.g. pytest) that finds the built program through that environment variable."""
    binary: str
    args: list[str]
    env_var: str | None = None
    base_seconds: float = 1.0

    @staticmethod
    def parse(spec: str) -> "Test":
        w = shlex.split(spec)
        m = re.fullmatch(r"([A-Z_][A-Z0-9_]*)=(.+)", w[0])
        if m:
            return Test(m.group(2), w[1:], m.group(1))
        return Test(w[0], w[1:])

    def command(self, binary: str) -> tuple[list[str], dict[str, str]]:
        if self.env_var is None:
            return [binary, *self.args], dict(os.environ)
        return list(self.args), {**os.environ, self.env_var: os.path.abspath(binary)}


class ObjectCache:
    """Objects of the unmutated sources, compiled once per flag set and shared by all mutants.

    A test that make builds from sources in one command (cc FLAGS a.c b.c ... -o test) is
    rebuilt per mutant from these objects plus the one mutated file."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.lock = threading.Lock()
        self.locks: dict[str, threading.Lock] = {}

    def object_for(self, src: str, flags: list[str]) -> str:
        # The key holds the file's content too: a source edited between two runs is rebuilt.
        content = hashlib.sha1(Path(src).read_bytes()).hexdigest()
        key = hashlib.sha1(("\0".join(flags) + "\0" + src + "\0" + content).encode()).hexdigest()[:16]
        obj = self.root / f"{Path(src).stem}-{key}.o"
        with self.lock:
            lk = self.locks.setdefault(key, threading.Lock())
        with lk:
            if not obj.exists():
                obj.parent.mkdir(parents=True, exist_ok=True)
                tmp = obj.with_suffix(".tmp.o")
                r = subprocess.run([*flags, "-c", src, "-o", str(tmp)], capture_output=True, text=True)
                if r.returncode != 0:
                    raise RuntimeError(f"unmutated {src} does not compile: {r.stderr[:300]}")
                tmp.rename(obj)
        return str(obj)


def _compile_flags(words: list[str]) -> list[str]:
    """The compiler and its flags out of a compile-and-link command (no inputs, -o, -l, -pthread)."""
    out, skip = [words[0]], False
    for w in words[1:]:
        if skip:
            skip = False
            continue
        if w == "-o":
            skip = True
        elif w.startswith("-") and not w.startswith("-l"):
            out.append(w)
    return out


def _rewrite(words: list[str], m: Mutant, copy: Path, mapped: dict[str, str],
             cache: ObjectCache) -> list[str]:
    is_cc = Path(words[0]).name in ("cc", "gcc", "clang", "c++", "g++")
    flags = None
    if is_cc and "-c" not in words and sum(w.endswith(".c") for w in words) > 1:
        flags = [("-O0" if w in ("-O1", "-O2", "-O3") else w) for w in _compile_flags(words)
                 if w != "-Werror"]
    cmd = []
    for w in words:
        if w == m.path:
            cmd.append(str(copy))
        elif w in mapped:
            cmd.append(mapped[w])
        elif w == "-Werror":
            continue
        elif w in ("-O1", "-O2", "-O3"):
            cmd.append("-O0")  # a mutant is compiled once and run briefly: compile time rules
        elif flags is not None and w.endswith(".c"):
            cmd.append(cache.object_for(w, flags))
        else:
            cmd.append(w)
    if is_cc:
        cmd.insert(1, "-iquote" + str(Path(m.path).parent))
    return cmd


def _needed(plan: list[list[str]], target: str) -> list[int]:
    """Indices of the plan's commands that lead to `target`, in plan order."""
    outs = {output_of(w): i for i, w in enumerate(plan) if output_of(w) is not None}
    need, todo = set(), [target]
    while todo:
        t = todo.pop()
        i = outs.get(t)
        if i is None or i in need:
            continue
        need.add(i)
        todo.extend(w for w in plan[i] if w in outs)
    return sorted(need)


def run_mutant(m: Mutant, plan: list[list[str]], tests: list[Test], out: Path,
               timeout_factor: float, cache: ObjectCache) -> tuple[str, str]:
    mdir = out / "mutants" / hashlib.sha1(m.ident.encode()).hexdigest()[:12]
    shutil.rmtree(mdir, ignore_errors=True)
    mdir.mkdir(parents=True)
    copy = mdir / "src" / Path(m.path).name
    copy.parent.mkdir(parents=True)
    copy.write_text(apply(Path(m.path).read_text(), m))
    mapped = {o: str(mdir / o) for o in (output_of(w) for w in plan) if o is not None}
    done: set[int] = set()
    verdict, why = "survived", ""
    try:
        for t in tests:
            if t.binary not in mapped:
                continue
            # Build only what this test needs, and only when the tests before it did not fail.
            for i in _needed(plan, t.binary):
                if i in done:
                    continue
                done.add(i)
                Path(mapped[output_of(plan[i])]).parent.mkdir(parents=True, exist_ok=True)
                r = subprocess.run(_rewrite(plan[i], m, copy, mapped, cache),
                                   capture_output=True, text=True)
                if r.returncode != 0:
                    return "compile-error", (r.stderr.strip().splitlines() or ["?"])[0][:160]
            limit = max(10.0, timeout_factor * t.base_seconds)
            cmd, env = t.command(mapped[t.binary])
            try:
                r = subprocess.run(cmd, capture_output=True, text=True, timeout=limit, env=env)
            except subprocess.TimeoutExpired:
                verdict, why = "timeout", f"{t.binary} ran past {limit:.0f} s"
                break
            if r.returncode != 0:
                verdict, why = "killed", t.binary
                break
    finally:
        shutil.rmtree(mdir, ignore_errors=True)
    return verdict, why


def load_survivors(path: Path) -> dict[str, str]:
    out = {}
    if not path.exists():
        return out
    for n, raw in enumerate(path.read_text().splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        parts = line.split(None, 1)
        if len(parts) < 2:
            raise SystemExit(f"{path}:{n}: want 'ID REASON'")
        out[parts[0]] = parts[1]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--files", nargs="+", required=True)
    ap.add_argument("--test", action="append", required=True,
                    help="a test program and its arguments, as one shell word list; or "
                         "'VAR=BUILT_PROGRAM COMMAND ARGS' to run COMMAND with VAR naming the "
                         "mutant's build of BUILT_PROGRAM")
    ap.add_argument("--survivors", type=Path, required=True)
    ap.add_argument("--out", type=Path, default=Path("build/mutation"))
    ap.add_argument("--sample", type=int, default=0, help="run this many mutants (0: all)")
    ap.add_argument("--seed", type=int, default=14)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--min-kill", type=float, default=95.0)
    ap.add_argument("--timeout-factor", type=float, default=10.0)
    ap.add_argument("--list", action="store_true", help="only list the mutants")
    ap.add_argument("--no-gate", action="store_true", help="report only, never fail")
    args = ap.parse_args()

    tests = [Test.parse(t) for t in args.test]
    # Tests that draw random inputs draw the same ones for every mutant (and every run).
    os.environ.setdefault("LATCTL_TEST_SEED", str(args.seed))
    files = sorted({f for f in args.files if f.endswith(".c")})
    mutants = [m for f in files for m in mutants_of(f, Path(f).read_text())]
    chosen = mutants
    if args.sample and args.sample < len(mutants):
        chosen = sorted(random.Random(args.seed).sample(mutants, args.sample),
                        key=lambda m: (m.path, m.line, m.start))
    if args.list:
        for m in chosen:
            print(m.describe(), " ", m.ident)
        return 0

    # The unmutated programs must build and pass first; their times set the limits.
    binaries = sorted({t.binary for t in tests})
    r = subprocess.run(["make", "--no-print-directory", *binaries], capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout[-3000:] + r.stderr[-3000:])
        raise SystemExit("mutate: the unmutated tests do not build")
    for t in tests:
        t0 = time.monotonic()
        cmd, env = t.command(t.binary)
        r = subprocess.run(cmd, capture_output=True, text=True, env=env)
        t.base_seconds = time.monotonic() - t0
        if r.returncode != 0:
            sys.stderr.write(r.stdout[-2000:] + r.stderr[-2000:])
            raise SystemExit(f"mutate: {t.binary} fails without a mutant")
    plans = {f: build_plan(f, binaries) for f in {m.path for m in chosen}}

    args.out.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(args.out / "objects", ignore_errors=True)
    cache = ObjectCache(args.out / "objects")
    results: list[tuple[Mutant, str, str]] = []
    t_start = time.monotonic()

    def one(m: Mutant) -> tuple[Mutant, str, str]:
        # Tests of the mutated file's own folder run first: they kill most mutants soonest.
        own = [t for t in tests if Path(m.path).parent.name in t.binary]
        rest = [t for t in tests if t not in own]
        v, why = run_mutant(m, plans[m.path], own + rest, args.out, args.timeout_factor, cache)
        return m, v, why

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for n, res in enumerate(pool.map(one, chosen), 1):
            results.append(res)
            if n % 20 == 0 or n == len(chosen):
                print(f"mutate: {n}/{len(chosen)} mutants, {time.monotonic() - t_start:.0f} s",
                      file=sys.stderr, flush=True)

    survivors = load_survivors(args.survivors)
    counts = {k: 0 for k in ("killed", "timeout", "survived", "compile-error")}
    by_file: dict[str, dict[str, int]] = {}
    by_class: dict[str, dict[str, int]] = {}
    for m, v, _ in results:
        counts[v] += 1
        by_file.setdefault(m.path, {k: 0 for k in counts})[v] += 1
        by_class.setdefault(m.klass, {k: 0 for k in counts})[v] += 1
    valid = counts["killed"] + counts["timeout"] + counts["survived"]
    unlisted = [(m, v) for m, v, _ in results if v == "survived" and m.ident not in survivors]
    listed = counts["survived"] - len(unlisted)
    # The mutation score: mutants named in the list (equivalent, or accepted with a reason) leave
    # the denominator; every other survivor counts against it.
    scored = valid - listed
    killed = counts["killed"] + counts["timeout"]
    rate = 100.0 * killed / scored if scored else 100.0
    raw_rate = 100.0 * killed / valid if valid else 100.0
    # List lines that name a mutant which no longer exists, or which was run and killed.
    all_ids = {m.ident for m in mutants}
    run_ids = {m.ident: v for m, v, _ in results}
    stale = sorted(i for i in survivors if i.split("|", 1)[0] in files
                   and (i not in all_ids or run_ids.get(i, "survived") != "survived"))

    def row(name: str, c: dict[str, int]) -> str:
        val = c["killed"] + c["timeout"] + c["survived"]
        pct = 100.0 * (c["killed"] + c["timeout"]) / val if val else 100.0
        return (f"  {name:<36} {c['killed']:5d} killed {c['timeout']:3d} timeout "
                f"{c['survived']:4d} survived {c['compile-error']:4d} compile-error   {pct:6.1f} %")

    lines = [f"mutation: {len(chosen)} of {len(mutants)} mutants"
             + (f" (seeded sample, seed {args.seed})" if chosen is not mutants else "")
             + f", {time.monotonic() - t_start:.0f} s",
             row("all", counts), "per file:"]
    lines += [row(f, c) for f, c in sorted(by_file.items())]
    lines += ["per operator class:"] + [row(k, c) for k, c in sorted(by_class.items())]
    lines.append(f"kill rate {rate:.1f} % of {scored} scored mutants (gate {args.min_kill:.0f} %; "
                 f"{listed} listed survivors left out; {raw_rate:.1f} % of all {valid}), "
                 f"{len(unlisted)} survivors not in {args.survivors}")
    for m, _ in unlisted:
        lines.append(f"  SURVIVED {m.describe()}   {Path(m.path).read_text().splitlines()[m.line - 1].strip()}")
    for i in stale:
        lines.append(f"  STALE list line (no such mutant any more, or it is killed now): {i}")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    (args.out / "report.txt").write_text(
        text + "every mutant:\n" + "".join(f"  {v:<13} {m.describe()}  {why}  {m.ident}\n"
                                           for m, v, why in results))
    (args.out / "survivors.txt").write_text(
        "".join(f"{m.ident}  REASON ({m.describe()})\n" for m, v, _ in results if v == "survived"))
    if args.no_gate:
        return 0
    return 1 if rate < args.min_kill or unlisted or stale else 0


if __name__ == "__main__":
    sys.exit(main())
