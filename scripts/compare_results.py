#!/usr/bin/env python3
"""Compares catlas result files (catlas run -o, a sweep's cells/*.result.json)
of two runs, timings aside: every key ending in "seconds" is dropped, at any
depth. Usage: compare_results.py [--ignore KEY,...] A B, where A and B are
both result files (or plan files) or both sweep folders; --ignore drops those
keys too, at any depth (e.g. statistics a newer catlas adds). Prints one line per compared file, "identical" or the
first keys that differ, and for a file that differs the iterations whose
round was cut by the time limit's safety net (stopped_by "time_limit"), the
rows a reproducible run may not match. Exits 1 when any file differs."""
import json
import os
import sys

IGNORED = set()


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items()
                if not k.endswith("seconds") and k not in IGNORED}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def differences(a, b, path="", out=None):
    out = [] if out is None else out
    if len(out) >= 5:
        return out
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(path + "/" + k + " (only in one)")
            else:
                differences(a[k], b[k], path + "/" + k, out)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (u, v) in enumerate(zip(a, b)):
            differences(u, v, "%s[%d]" % (path, i), out)
    elif a != b:
        out.append(path or "/")
    return out


def cut_by_time(result):
    rows = []
    for it in result.get("iterations", []):
        if it.get("stopped_by") == "time_limit":
            rows.append("iteration %s" % it.get("iteration"))
        for r in it.get("repairs", []) or []:
            if isinstance(r, dict) and r.get("stopped_by") == "time_limit":
                rows.append("iteration %s repair" % it.get("iteration"))
    return rows


def compare(name, fa, fb):
    with open(fa) as f:
        a = json.load(f)
    with open(fb) as f:
        b = json.load(f)
    # The provenance names the files and the command line: not the result.
    for r in (a, b):
        r.pop("provenance", None)
    d = differences(strip(a), strip(b))
    if not d:
        print("%-40s identical" % name)
        return True
    cut = sorted(set(cut_by_time(a)) | set(cut_by_time(b)))
    print("%-40s DIFFERS at %s; cut by time: %s" %
          (name, ", ".join(d), ", ".join(cut) if cut else "none"))
    return False


def main():
    args = sys.argv[1:]
    if len(args) >= 2 and args[0] == "--ignore":
        IGNORED.update(k for k in args[1].split(",") if k)
        args = args[2:]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    a, b = args
    ok = True
    if os.path.isdir(a):
        cells = sorted(f for f in os.listdir(os.path.join(a, "cells"))
                       if f.endswith(".result.json"))
        if not cells:
            print("no result files in %s/cells" % a)
            return 1
        for c in cells:
            ok &= compare(c[:-len(".result.json")],
                          os.path.join(a, "cells", c),
                          os.path.join(b, "cells", c))
    else:
        ok = compare(os.path.basename(a), a, b)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
