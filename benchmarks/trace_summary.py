#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Summarises clang -ftime-trace files (benchmarks/compile_time.sh with TRACE=DIR): where the front end
spends its time in one translation unit.

  benchmarks/trace_summary.py TRACE.json [TOP]

Prints the totals (parse, instantiation, code generation), the headers with the largest inclusive
parse time (a header's time includes what it includes), the same per header but exclusive (only the
header's own text), and the root template instantiations (those a header's non-template code asks for,
in every unit that includes it) with their inclusive cost."""
import collections
import json
import sys


def main():
    path = sys.argv[1]
    top = int(sys.argv[2]) if len(sys.argv) > 2 else 12
    events = [e for e in json.load(open(path))["traceEvents"] if e.get("ph") == "X"]
    totals = {e["name"][len("Total "):]: e["dur"] for e in events if e["name"].startswith("Total ")}
    print(f"== {path}")
    for k in ("ExecuteCompiler", "Frontend", "Source", "ParseClass", "InstantiateClass", "InstantiateFunction",
              "PerformPendingInstantiations", "Backend", "CodeGen Function", "OptFunction"):
        if k in totals:
            print(f"  total {k:<30} {totals[k] / 1e3:9.1f} ms")
    sources = sorted((e for e in events if e["name"] == "Source"), key=lambda e: e["ts"])
    incl = collections.Counter()
    excl = collections.Counter()
    stack = []  # (end, detail)
    for e in sources:
        d = e["args"]["detail"]
        while stack and stack[-1][0] <= e["ts"]:
            stack.pop()
        if stack:
            excl[stack[-1][1]] -= e["dur"]
        incl[d] += e["dur"]
        excl[d] += e["dur"]
        stack.append((e["ts"] + e["dur"], d))
    print(f"  -- headers, inclusive parse time (top {top})")
    for d, t in incl.most_common(top):
        print(f"  {t / 1e3:9.1f} ms  {d}")
    print(f"  -- headers, exclusive parse time (top {top})")
    for d, t in excl.most_common(top):
        print(f"  {t / 1e3:9.1f} ms  {d}")
    # Instantiations nest; a root (one not inside another instantiation) is what a header's own code
    # asked for, and its time includes everything it pulled in. Summed by name over the unit.
    insts = sorted((e for e in events if e["name"] in ("InstantiateFunction", "InstantiateClass")),
                   key=lambda e: (e["ts"], -e["dur"]))
    roots = collections.Counter()
    count = collections.Counter()
    end = -1
    for e in insts:
        if e["ts"] >= end:
            key = (e["name"][len("Instantiate"):], e["args"].get("detail", "?"))
            roots[key] += e["dur"]
            count[key] += 1
            end = e["ts"] + e["dur"]
    print(f"  -- root template instantiations, inclusive (top {top}, summed by name)")
    for (kind, d), t in roots.most_common(top):
        print(f"  {t / 1e3:9.1f} ms  {kind:<8} x{count[(kind, d)]:<3} {d[:160]}")

if __name__ == "__main__":
    main()
