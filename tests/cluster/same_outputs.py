#!/usr/bin/env python3
"""same_outputs.py A B: the output folders A (a single run) and B (advroad merge of its
shards) hold the same files with the same contents, but for wall-clock figures.

Compared: every file's presence (but the shards' own shard.json and restarts/); JSON
files key by key without the timing keys and "provenance" (what made the file: the
single run's command line in A, the merge's in B; checked on its own: the same source
revision and configuration files, B's command an advroad merge); CSV files cell by cell without the timing
columns and rows; Markdown and text line by line without the lines and table columns that report times.
PNG plots are only checked for presence (a plot of solve times differs)."""
import csv
import json
import re
import sys
from pathlib import Path

TIMING = re.compile(r"solve_time|solve_cpu|wall_time|wall_s|real_time_factor")
TIMING_LINE = re.compile(r"solve time|wall|took", re.IGNORECASE)  # a row or sentence that reports times
TIMING_COLUMN = re.compile(r"solve|wall", re.IGNORECASE)  # a Markdown column of times
SKIP = {"shard.json", "run.log"}
PROVENANCE = "provenance"
WITH_PROVENANCE = {"stress.json", "falsify.json"}  # the files that must carry it


def without_timing(value):
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if not TIMING.search(k)}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


def provenance_problems(rel, ja, jb):
    """What is wrong with B's provenance against A's (tools/advroad/provenance.hpp)."""
    pa = ja.pop(PROVENANCE, None) if isinstance(ja, dict) else None
    pb = jb.pop(PROVENANCE, None) if isinstance(jb, dict) else None
    if pa is None and pb is None:
        return [f"{rel}: no provenance"] if rel.name in WITH_PROVENANCE else []
    if pa is None or pb is None:
        return [f"{rel}: provenance in one folder only"]
    problems = [f"{rel}: provenance {key} {pa.get(key)!r} against {pb.get(key)!r}"
                for key in ("source", "config_files") if pa.get(key) != pb.get(key)]
    if not pa.get("source") or not pa.get("config_files", {}).get("mpc"):
        problems.append(f"{rel}: the single run's provenance names no source revision or no mpc file: {pa}")
    for folder, p, merged in (("single", pa, False), ("merged", pb, True)):
        command = p.get("command", [])
        if len(command) < 2 or (command[1] == "merge") != merged:
            problems.append(f"{rel}: the {folder} provenance's command is {command}")
    return problems


def csv_rows(path):
    rows = list(csv.reader(path.open()))
    if not rows:
        return rows
    keep = [i for i, name in enumerate(rows[0]) if not TIMING.search(name)]
    return [[row[i] for i in keep if i < len(row)] for row in rows if not any(TIMING.search(cell) for cell in row)]


def text_lines(path):
    text = path.read_text()
    if path.suffix == ".xml":  # SUMO's header comment: the date and the run's staging folder
        text = re.sub(r"<!--.*?-->", "", text, count=1, flags=re.DOTALL)
    lines, kept, drop = text.splitlines(), [], []
    for i, line in enumerate(lines):
        if not line.startswith("|"):
            drop = []
        elif i + 1 < len(lines) and lines[i + 1].startswith("|---"):  # a table's header: its timing columns
            drop = [c for c, cell in enumerate(line.split("|")) if TIMING_COLUMN.search(cell)]
        cells = [cell for c, cell in enumerate(line.split("|")) if c not in drop]
        if not TIMING_LINE.search(line) or drop:
            kept.append("|".join(cells))
    return kept


def files(root):
    return {p.relative_to(root) for p in root.rglob("*") if p.is_file() and p.name not in SKIP and "restarts" not in p.parts}


def main():
    a, b = Path(sys.argv[1]), Path(sys.argv[2])
    fa, fb = files(a), files(b)
    problems = [f"only in {a}: {f}" for f in sorted(fa - fb)] + [f"only in {b}: {f}" for f in sorted(fb - fa)]
    for rel in sorted(fa & fb):
        pa, pb = a / rel, b / rel
        if rel.suffix == ".json":
            ja, jb = json.loads(pa.read_text()), json.loads(pb.read_text())
            problems += provenance_problems(rel, ja, jb)
            same = without_timing(ja) == without_timing(jb)
        elif rel.suffix == ".csv":
            same = csv_rows(pa) == csv_rows(pb)
        elif rel.suffix in (".md", ".xml", ".txt"):
            same = text_lines(pa) == text_lines(pb)
        else:
            continue
        if not same:
            problems.append(f"differs: {rel}")
    compared = len(fa & fb)
    if problems:
        print(f"FAIL: {a} and {b}: " + "; ".join(problems))
        return 1
    print(f"ok: {a} and {b} hold the same {compared} files (but wall-clock figures)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
