"""`tools/figures run`: one case's command into RUNS/NAME/<case>/, with run.json beside
its files (the command line, the source tree, the cores, the load, the wall and CPU
time), or a committed file copied there."""

import hashlib
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

from docblock import ROOT, InputError, shown_path, source_tree

from .cases import ADVROAD, CAPTURED, CASES, COMMITTED, INPUTS, PAGES, PRODUCT, TOOL, finished


# advroad run's progress line on stderr, every 10 simulated seconds.
PROGRESS = re.compile(r"^\s+t\s+[0-9.]+ s\s+s\s")


def argv_of(name, case, out, advroad):
    args = [a.replace("{out}", out) for a in CASES[name][case]]
    if args[0] == "advroad":
        return [advroad] + args[1:]
    if "{advroad}" in args:
        args = [advroad if a == "{advroad}" else a for a in args]
    elif os.path.abspath(advroad) != ADVROAD:  # bench_fleet runs advroad itself
        args += ["--advroad", advroad]
    return [os.path.join(ROOT, args[0])] + args[1:]


def load_average():
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def fresh_folder(out):
    if os.path.exists(out):
        if not os.path.isfile(os.path.join(out, "run.json")):
            raise InputError(f"{out}: exists and is not a folder of {TOOL} (no run.json); move it away")
        shutil.rmtree(out)


def sha256_of(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def copy_committed(name, case, runs):
    """A case whose product is a committed file: copied, with its SHA-256 (which file it was)."""
    out = os.path.join(runs, name, case)
    fresh_folder(out)
    source = os.path.join(ROOT, COMMITTED[name])
    if not os.path.isfile(source):
        raise InputError(f"{source}: file not found")
    print(f"figures: reading {COMMITTED[name]} (committed, not re-run)", flush=True)
    os.makedirs(out)
    shutil.copy(source, os.path.join(out, PRODUCT[name]))
    save_record(out, {"command": CASES[name][case], "source": source_tree(),
                      "file_sha256": sha256_of(source), "exit_code": 0})
    return True


def run_case(name, case, runs, advroad):
    if name in COMMITTED:
        return copy_committed(name, case, runs)
    out = os.path.join(runs, name, case)
    fresh_folder(out)
    argv = argv_of(name, case, out, advroad)
    shown = [shown_path(a) if os.path.isabs(a) else a for a in argv]
    print(f"figures: {' '.join(shown)}", flush=True)
    record = {"command": shown, "source": source_tree(), "cores": os.cpu_count(), "load_average_start": load_average()}
    os.makedirs(out)
    save_record(out, record)  # without an exit code until it ends: a folder of an unfinished run
    # A case with its own files runs in a scratch folder outside the source tree, as a
    # user's scenario would (a relative outputs.dir of a scenario inside the data folder
    # is laid over the current folder, docs/install.md), and is moved into out after.
    scratch = tempfile.mkdtemp(prefix=f"advroad-figures-{name}-") if name in INPUTS else None
    for file, text in INPUTS.get(name, {}).items():
        with open(os.path.join(scratch, file), "w") as f:
            f.write(text)
    cpu = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    if name in CAPTURED:
        p = subprocess.run(argv, cwd=scratch or ROOT, capture_output=True, text=True)
        print(p.stdout + p.stderr, end="", flush=True)
        # What the page shows: what a terminal shows (the messages on stderr come first:
        # the results on stdout are printed at the end), without advroad run's progress
        # lines.
        shown_text = "".join(l for l in p.stderr.splitlines(True) if not PROGRESS.match(l)) + p.stdout
        with open(os.path.join(out, PRODUCT[name]), "w") as f:
            f.write(shown_text.replace(scratch or out, "..."))  # the run's folder, as the page shows it
        with open(os.path.join(out, "stderr.txt"), "w") as f:
            f.write(p.stderr)
        code = p.returncode
    else:
        code = subprocess.run(argv, cwd=ROOT).returncode
    if scratch:
        for entry in os.listdir(scratch):
            shutil.move(os.path.join(scratch, entry), out)
        os.rmdir(scratch)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    record.update({"exit_code": code, "wall_time_s": round(time.monotonic() - start, 1),
                   "cpu_time_s": round(after.ru_utime + after.ru_stime - cpu.ru_utime - cpu.ru_stime, 1),
                   "load_average_end": load_average()})
    save_record(out, record)
    if code not in finished(name) or not os.path.isfile(os.path.join(out, PRODUCT[name])):
        print(f"figures: error: {shown[0]} exited with {code}; {PAGES[name]} left as it was", file=sys.stderr)
        return False
    return True


def save_record(folder, record):
    with open(os.path.join(folder, "run.json"), "w") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
