#!/usr/bin/env python3
"""check_certify.py DIR KMAX_COUNT MARGIN: the structure and plausibility of an
`advroad nn-certify` output folder (certify.json, certify.md, certify.png)."""
import json
import math
import os
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    out, count, margin = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    for name in ("certify.json", "certify.md", "certify.png"):
        if not os.path.getsize(os.path.join(out, name)):
            fail(name + " is empty")
    doc = json.load(open(os.path.join(out, "certify.json")))
    for key in ("model", "cutoff", "kmax_range", "d_range", "training_kmax", "grid", "planning_accel_fraction",
                "sampling", "definitions", "results", "summary", "seconds"):
        if key not in doc:
            fail("certify.json has no '%s'" % key)
    lo, hi = doc["kmax_range"]
    trained = doc["training_kmax"]
    if len(trained) != 13:
        fail("the committed model records 13 training kmax, got %d" % len(trained))
    results = doc["results"]
    if len(results) != 2 * count:
        fail("expected %d results (each kmax at 1 and %g a_max), got %d" % (2 * count, margin, len(results)))
    kmaxes = sorted({r["kmax"] for r in results})
    if len(kmaxes) != count:
        fail("expected %d distinct kmax, got %s" % (count, kmaxes))
    for k in kmaxes:
        if not lo <= k <= hi:
            fail("kmax %g outside the model's range [%g, %g]" % (k, lo, hi))
        if any(abs(k - t) <= 0.01 * t for t in trained):
            fail("kmax %g is (within 1 %%) a training kmax" % k)
    if sorted({r["accel_fraction"] for r in results}) != sorted({1.0, margin}):
        fail("a_max fractions are not 1 and %g" % margin)
    for r in results:
        where = "kmax %g, %g a_max" % (r["kmax"], r["accel_fraction"])
        cells, b = r["cells"], r["boundary"]
        if cells != doc["grid"][0] * doc["grid"][1] * doc["grid"][2]:
            fail(where + ": cells != the grid's")
        if not 0 < r["safe_cells"] < cells:
            fail(where + ": the kernel is empty or everything")
        if not (0 <= r["false_positive"] and 0 <= r["false_negative"] and r["false_positive"] + r["false_negative"] < 0.2 * cells):
            fail(where + ": more than 20 % of the cells misclassified")
        if abs(r["false_positive_rate"] - r["false_positive"] / cells) > 1e-12:
            fail(where + ": fp rate does not match the count")
        if b["samples"] < 100:
            fail(where + ": only %d boundary samples" % b["samples"])
        if not 0 <= b["beyond_grid"] <= b["false_positive"] <= b["samples"]:
            fail(where + ": boundary counts out of order")
        if sum(b["false_positive_by_cells_to_safe"]) != b["false_positive"]:
            fail(where + ": the distance histogram does not add up to the boundary fp")
        if (b["worst"] is None) != (b["false_positive"] == 0):
            fail(where + ": a worst boundary fp must be given exactly when there is one")
        if b["worst"] is not None:
            w = b["worst"]
            if not (doc["d_range"][0] - 1e-9 <= w["d"] <= doc["d_range"][1] + 1e-9 and w["v"] >= 0 and w["cells_to_safe"] >= 1):
                fail(where + ": worst boundary fp implausible: %s" % w)
    for s in doc["summary"]:
        if not (0 <= s["boundary_beyond_grid_rate"] <= s["boundary_false_positive_rate"] <= 1 and
                math.isfinite(s["false_positive_rate"])):
            fail("summary implausible: %s" % s)
    print("ok: %d results, %d boundary samples" % (len(results), sum(r["boundary"]["samples"] for r in results)))


main()
