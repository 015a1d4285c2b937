"""The start-up table of docs/install.md, from tests/install/bench_startup.sh's output."""

import os

from docblock import InputError

from .cases import PRODUCT
from .reading import provenance


def startup_rows(run):
    """(command, wall ms, CPU ms, libraries) per line of bench_startup.sh's table."""
    rows = []
    for line in run.data.splitlines()[1:]:
        fields = line.split()
        try:
            rows.append((" ".join(fields[:-3]), float(fields[-3]), float(fields[-2]), int(fields[-1])))
        except (ValueError, IndexError):
            raise InputError(f"{os.path.join(run.folder, PRODUCT[run.name])}: not a line of bench_startup.sh: {line!r}")
    if not rows:
        raise InputError(f"{os.path.join(run.folder, PRODUCT[run.name])}: no rows")
    return rows


def startup_block(runs):
    (run,) = runs
    repeats = run.info["command"][-1]
    lines = provenance(runs, f"`tests/install/bench_startup.sh` (each command started {repeats} times: the mean "
                       "wall-clock and CPU time of one start, and the shared libraries the dynamic loader "
                       "initialised, `LD_DEBUG=libs`)")
    lines += ["| command | shared libraries | wall [ms] | CPU [ms] |", "|---|---|---|---|"]
    rows = startup_rows(run)
    lines += [f"| `{cmd}` | {libs} | {wall:.1f} | {cpu:.1f} |" for cmd, wall, cpu, libs in rows]
    cpu = {cmd: c for cmd, _, c, _ in rows}
    fast = [c for c in ("advroad --help", "advroad kernel --help") if c in cpu]
    if fast:
        lines += ["", "CPU time per start of " + " and ".join(f"`{c}`: {cpu[c]:.1f} ms" for c in fast) +
                  f" ({'under' if max(cpu[c] for c in fast) < 50 else 'NOT under'} the 50 ms the dispatcher is meant "
                  "to keep)."]
    return lines
