#!/usr/bin/python3
"""The four time integrators measured: orders in dt, work against
precision, a contact impact, the numerical dissipation of one discrete mode
against its exact value, and a free spinning Neo-Hookean bar. Writes
doc/integrators.md between its markers, doc/integrators_*.png,
doc/results/integrators.json and section 6 of doc/accuracy.md.

    VBE=/path/to/vbe /usr/bin/python3 bench/integrators/run.py
    ... --sections orders,work           # some sections (the others' last
                                         # results come from the json)
    ... --doc-only                       # rewrite the doc from the json
    ... --sections contact --integrators implicit_midpoint
    ... --sections contact --integrators bdf2 --runs adaptive
                                         # rerun some integrators (and only
                                         # their fixed-dt or adaptive runs)
                                         # and merge into the json: the
                                         # others keep their results

Every run in the json carries the binary and the date that made it
(`binary`, `date`); runs from before these fields were recorded are
stamped with --previous-binary and their run folder's date.

Sections: orders (orders.py), work (work.py; needs the run folders of
orders), contact (contact.py), modes (modes.py), spin (spin.py). Every vbe
run is single-rank with one assembly thread, one at a time. Run folders go
to --work (default /tmp/vbe_bench_integrators, kept).
"""
import argparse
import importlib
import json
import os
import sys
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from icommon import DOC, INTEGRATORS, plt, vb  # noqa: E402

RESULTS = os.path.join(DOC, "results", "integrators.json")
ORDER = ("orders", "work", "contact", "modes", "spin")
BEGIN, END = "<!-- integrators:begin -->", "<!-- integrators:end -->"
ABEGIN, AEND = "<!-- accuracy-integrators:begin -->", "<!-- accuracy-integrators:end -->"


def module(name):
    return importlib.import_module(name)


def provenance(done):
    """Which binary made which rows (from the json's stamps)."""
    out = []
    for k in ORDER:
        if k not in done:
            continue
        bins = {}

        def walk(x):
            if isinstance(x, dict):
                if "binary" in x and ("rel" in x or "steps" in x or "rc" in x):
                    bins.setdefault(x["binary"], set()).add(x.get("date", "?")[:10])
                for v in x.values():
                    walk(v)
            elif isinstance(x, list):
                for v in x:
                    walk(v)
        walk(done[k]["result"])
        re = done[k].get("reruns", [])
        if re:
            out.append("- %s: rows rerun with %s: %s; the other rows from %s." % (
                k, ", ".join(sorted(set(r["binary"] for r in re))), "; ".join(
                    "%s (%s runs, %s, %.0f s)" % (", ".join(r["integrators"]),
                                                 " and ".join(r["runs"]), r["date"], r["seconds"])
                    for r in re),
                ", ".join(b for b in sorted(bins) if b not in set(r["binary"] for r in re)) or "-"))
        else:
            out.append("- %s: all rows from %s." % (
                k, ", ".join(sorted(bins)) or done[k].get("binary", "?")))
    if out:
        return ["Binaries (every run in `doc/results/integrators.json` carries "
                "`binary` and `date`; a rerun replaces only the rows named, the "
                "others are kept from the run before; during the reruns a test "
                "suite ran on the machine, so their wall times are noisy too):",
                ""] + out + [""]
    return []


def write_doc(results):
    done = results["sections"]
    lines = [BEGIN, "",
             "Made by `VBE=build/vbe /usr/bin/python3 bench/integrators/run.py` "
             "(`--sections orders,work,contact,modes,spin` for some; `--doc-only` "
             "rewrites this from `doc/results/integrators.json`) on %s. Every vbe "
             "run is one MPI rank with `Discretization/Assembly threads = 1`, one "
             "run at a time: wall times are single-thread runs on a 2-core "
             "machine with another single-thread benchmark beside them (noisy by "
             "tens of percent). Run time of the sections: %s." % (
                 results["machine"], ", ".join(
                     "%s %.0f s" % (k, done[k]["seconds"]) for k in ORDER if k in done)),
             ""] + provenance(done)
    for k in ORDER:
        if k in done:
            lines += module(k).doc(done[k]["result"])
        else:
            lines += ["### %s: not measured yet (run `--sections %s`)" % (k, k), ""]
    lines.append(END)
    doc = os.path.join(DOC, "integrators.md")
    vb.replace_marked(doc, BEGIN, END, lines)
    if "orders" in done:
        accuracy_section(done["orders"]["result"])


def accuracy_section(res):
    path = os.path.join(DOC, "accuracy.md")
    text = open(path).read()
    if ABEGIN not in text:
        with open(path, "a") as f:
            f.write(("" if text.endswith("\n") else "\n") + "\n" + ABEGIN + "\n" + AEND + "\n")
    import orders
    lines = [ABEGIN, "## 6. Second-order integrators", "",
             "`Time / Integrator` = backward_euler, bdf2, newmark or "
             "implicit_midpoint on `parameters/default.prm`, 0.2 s, the weight "
             "ramped in smoothly (as section 1), dt = 0.02 to 0.0025 s; fitted "
             "order of the largest tip error over the run (least squares, ± "
             "standard error), against each sweep's own reference (the same "
             "integrator at dt = %g s) and against one common reference (the "
             "implicit midpoint at that dt):" % res["dt_ref"], "",
             "| integrator | fitted order, own reference | fitted order, common reference | expected |",
             "|---|---|---|---|"] + orders.summary(res) + [
             "", "Work-precision, a contact impact, the dissipation of one mode "
             "per method against its exact value and a free spinning bar: "
             "[integrators.md](integrators.md).", AEND]
    vb.replace_marked(path, ABEGIN, AEND, lines)


def stamp_old(results, previous):
    """Stamps binary/date on every run dict of the json that lacks them
    (they came from the previous binary): the date of its run folder's
    statistics.csv, else of the json."""
    when = time.strftime("%Y-%m-%d %H:%M", time.gmtime(os.path.getmtime(RESULTS)))

    def walk(x):
        if isinstance(x, dict):
            if "folder" in x and "steps" in x or "rel" in x and ("dt" in x or "tol" in x):
                if "binary" not in x:
                    x["binary"] = previous
                    st = os.path.join(x.get("folder", ""), "statistics.csv")
                    x["date"] = (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(os.path.getmtime(st)))
                                 if x.get("folder") and os.path.isfile(st) else when + " UTC")
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
    walk(results.get("sections", {}))
    for entry in results.get("sections", {}).values():
        entry.setdefault("binary", previous)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sections", default=",".join(ORDER))
    ap.add_argument("--doc-only", action="store_true")
    ap.add_argument("--work", default="/tmp/vbe_bench_integrators")
    ap.add_argument("--integrators", default=None,
                    help="comma-separated: rerun only these (the others keep "
                         "their results in the json)")
    ap.add_argument("--runs", default="fixed,adaptive",
                    help="with --integrators: which runs of contact/work to "
                         "rerun (fixed, adaptive)")
    ap.add_argument("--previous-binary", default="an earlier build",
                    help="the binary stamped on results without one")
    args = ap.parse_args()
    results = {"sections": {}}
    if os.path.isfile(RESULTS):
        results = json.load(open(RESULTS))
        stamp_old(results, args.previous_binary)
    only = None
    if args.integrators:
        only = [s.strip() for s in args.integrators.split(",") if s.strip()]
        for n in only:
            if n not in INTEGRATORS:
                sys.exit("unknown integrator %r (of %s)" % (n, ", ".join(INTEGRATORS)))
    runs = [s.strip() for s in args.runs.split(",") if s.strip()]
    results["machine"] = vb.machine_note()
    if not args.doc_only:
        wanted = [s.strip() for s in args.sections.split(",") if s.strip()]
        for s in wanted:
            if s not in ORDER:
                sys.exit("unknown section %r (of %s)" % (s, ", ".join(ORDER)))
        os.makedirs(args.work, exist_ok=True)
        for s in ORDER:
            if s not in wanted:
                continue
            print("section %s ..." % s, flush=True)
            started = time.time()
            m = module(s)
            old = results["sections"].get(s)
            kw = {}
            if only is not None:
                if old is None and s != "spin":
                    sys.exit("--integrators needs earlier results of section %s" % s)
                kw = {"only": only, "runs": runs, "old": old and old["result"]}
            if s == "work":
                if "orders" not in results["sections"]:
                    sys.exit("section work needs the runs of section orders")
                res = m.run_section(args.work, results["sections"]["orders"]["result"], **kw)
            else:
                res = m.run_section(args.work, **kw)
            entry = {"result": res, "seconds": time.time() - started,
                     "binary": vb.VBE, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
            if only is not None:
                entry["reruns"] = (old or {}).get("reruns", []) + [{
                    "integrators": only, "runs": runs, "binary": vb.VBE,
                    "date": entry["date"], "seconds": entry["seconds"]}]
                entry["seconds"] = (old or {}).get("seconds", 0.0)
                entry["binary"] = (old or {}).get("binary", args.previous_binary)
                entry["date"] = (old or {}).get("date")
            results["sections"][s] = entry
            os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
            with open(RESULTS, "w") as f:
                json.dump(results, f, indent=1)
            if plt is not None:
                m.plot(res)
            write_doc(results)
    for s in ORDER:
        if s in results["sections"] and plt is not None and args.doc_only:
            module(s).plot(results["sections"][s]["result"])
    write_doc(results)
    # doc() may add what it read from the run folders (work.pinned): keep it.
    with open(RESULTS, "w") as f:
        json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
