"""The physical boundary: the portable firmware knows nothing of Linux, POSIX or the heap.

firmware/{core,core_q,can,app,safety,flash,config} are the code a microcontroller runs as it
is (platform/cortex-m builds them for Cortex-M4F and M0); everything Linux lives under
platform/linux/. Checked on the sources, independent of any build:
- every `#include <...>` is a C11 standard header (an allow-list: a POSIX or Linux header, e.g.
  <unistd.h>, <sys/...>, <linux/can.h>, <pthread.h>, fails, whatever its name);
- every `#include "..."` resolves inside the portable folders or to the generated CAN codec
  (build/gen/latctl.h, latctl_limits.h), never to a platform folder;
- no heap (malloc, calloc, realloc, free) and no file I/O (fopen) in their C sources.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PORTABLE = ["firmware/core", "firmware/core_q", "firmware/can", "firmware/app",
            "firmware/safety", "firmware/flash", "firmware/config"]
GENERATED = {"latctl.h", "latctl_limits.h"}
C11_HEADERS = {"assert.h", "complex.h", "ctype.h", "errno.h", "fenv.h", "float.h", "inttypes.h",
               "iso646.h", "limits.h", "locale.h", "math.h", "setjmp.h", "signal.h",
               "stdalign.h", "stdarg.h", "stdatomic.h", "stdbool.h", "stddef.h", "stdint.h",
               "stdio.h", "stdlib.h", "stdnoreturn.h", "string.h", "tgmath.h", "threads.h",
               "time.h", "uchar.h", "wchar.h", "wctype.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
BANNED_CALLS = re.compile(r"\b(malloc|calloc|realloc|free|fopen)\s*\(")


def sources() -> list[Path]:
    files = [f for d in PORTABLE for f in sorted((REPO / d).glob("*"))
             if f.suffix in (".c", ".h", ".S")]
    assert len(files) > 60, "the portable folders look empty: moved without this test?"
    return files


def strip_comments(text: str) -> str:
    return re.sub(r"/\*.*?\*/|//[^\n]*", "", text, flags=re.S)


PORTABLE_NAMES = {f.name for d in PORTABLE for f in (REPO / d).glob("*.h")}


@pytest.mark.parametrize("path", sources(), ids=lambda p: str(p.relative_to(REPO)))
def test_portable_file_includes_only_c11_and_portable_headers(path):
    bad = []
    for kind, name in INCLUDE.findall(strip_comments(path.read_text())):
        if kind == "<" and name not in C11_HEADERS:
            bad.append(f"<{name}>")
        if kind == '"' and Path(name).name not in PORTABLE_NAMES | GENERATED:
            bad.append(f'"{name}"')
        if kind == '"' and ".." in name:
            bad.append(f'"{name}" (reaches out of its folder)')
    assert not bad, f"{path.relative_to(REPO)} includes {', '.join(bad)}"


@pytest.mark.parametrize("path", [p for p in sources() if p.suffix == ".c"],
                         ids=lambda p: str(p.relative_to(REPO)))
def test_portable_source_uses_no_heap_and_no_files(path):
    calls = sorted(set(BANNED_CALLS.findall(strip_comments(path.read_text()))))
    assert not calls, f"{path.relative_to(REPO)} calls {', '.join(calls)}"


def test_the_linux_platform_holds_what_moved():
    linux = REPO / "platform" / "linux"
    for d in ("daemon", "shm", "telemetry", "flash", "config"):
        assert any((linux / d).glob("*.c")), f"platform/linux/{d} is empty"
    for gone in ("firmware/daemon", "firmware/shm", "firmware/telemetry"):
        assert not (REPO / gone).exists(), f"{gone} still exists"
