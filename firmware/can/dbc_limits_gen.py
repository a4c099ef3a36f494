"""Write a C header with the [min|max] of every DBC signal, in SI units, as double macros.

cantools' generated codec tells whether a value is in range but not what the range is; the
encoders that saturate telemetry to the DBC range need the bounds themselves. Usage:
    python firmware/can/dbc_limits_gen.py dbc/latctl.dbc build/gen/latctl_limits.h
Names follow cantools: LATCTL_<MESSAGE>_<SIGNAL>_MIN / _MAX.
"""
import sys

import cantools


def main(dbc_path: str, out_path: str) -> None:
    db = cantools.database.load_file(dbc_path)
    lines = [
        f"/* Generated from {dbc_path} by firmware/can/dbc_limits_gen.py; do not edit. */",
        "#ifndef LATCTL_LIMITS_H",
        "#define LATCTL_LIMITS_H",
        "",
    ]
    for msg in db.messages:
        for sig in msg.signals:
            stem = f"LATCTL_{msg.name}_{sig.name}".upper()
            lines.append(f"#define {stem}_MIN ({float(sig.minimum)!r})")
            lines.append(f"#define {stem}_MAX ({float(sig.maximum)!r})")
    lines += ["", "#endif /* LATCTL_LIMITS_H */", ""]
    with open(out_path, "w", encoding="ascii") as out:
        out.write("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
