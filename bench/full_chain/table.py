#!/usr/bin/env python3
"""Table for bench/full_chain/run.sh: one argument "WHO KIND:RUN_DIR" per run (WHO ours or
baseline, KIND nohtml or html);
each RUN_DIR holds report.json, and RUN_DIR.time holds '/usr/bin/time -f "%e %M %U %S"'.
Prints a Markdown table, the kinds side by side: per stage the median seconds over the runs and
its share of the median wall time, the time outside the stages, the wall (median, min-max),
CPU seconds, peak RSS, and the ratios to the target (5 s, 2 GB)."""
import json
import statistics
import sys

TARGET_S = 5.0
TARGET_MB = 2000.0  # 2 GB, in 10^6 bytes (conservative against 2 GiB)
KINDS = [("baseline nohtml", "baseline --no-html"), ("ours nohtml", "--no-html"),
         ("baseline html", "baseline, report.html"), ("ours html", "with report.html (default)")]


def read_run(path):
    with open(path + "/report.json") as f:
        report = json.load(f)
    with open(path + ".time") as f:
        fields = f.read().split()[-4:]  # a failed run would add a line before them
    wall, rss_kb, user, system = float(fields[0]), float(fields[1]), float(fields[2]), float(fields[3])
    stages = [(s.get("tag", s["name"]), s["ms"] / 1000.0) for s in report["stages"]]
    return {"wall": wall, "peak_mb": rss_kb * 1024 / 1e6, "cpu": user + system, "stages": stages,
            "found": len(report["deformations"])}


def main(args):
    runs = {k: [] for k, _ in KINDS}
    for a in args:
        kind, path = a.split(":", 1)
        runs[kind].append(read_run(path))
    kinds = [(k, label) for k, label in KINDS if runs[k]]
    # Stages by name, in our chain's order then any only the baseline has: the two chains need
    # not have the same stages (a stage added or removed shows as "-" on the other side).
    names = []
    for k, _ in sorted(kinds, key=lambda kl: not kl[0].startswith("ours")):
        names += [n for n, _ in runs[k][0]["stages"] if n not in names]

    def med(kind, f):
        return statistics.median(f(r) for r in runs[kind])

    def stage_seconds(r, name):
        return sum(t for n, t in r["stages"] if n == name)

    header = "| stage |" + "".join(f" {label} s | share |" for _, label in kinds)
    print(header)
    print("|---|" + "---:|---:|" * len(kinds))
    for name in names:
        row = f"| {name} |"
        for k, _ in kinds:
            if not any(n == name for n, _ in runs[k][0]["stages"]):
                row += " - | |"
                continue
            s = med(k, lambda r: stage_seconds(r, name))
            row += f" {s:.3f} | {100 * s / med(k, lambda r: r['wall']):.0f} % |"
        print(row)
    row = "| outside the stages (start, read, report) |"
    for k, _ in kinds:
        s = med(k, lambda r: r["wall"] - sum(t for _, t in r["stages"]))
        row += f" {s:.3f} | {100 * s / med(k, lambda r: r['wall']):.0f} % |"
    print(row)

    def line(title, fmt):
        print(f"| **{title}** |" + "".join(f" {fmt(k)} | |" for k, _ in kinds))

    line("total wall (median; min-max)", lambda k: f"**{med(k, lambda r: r['wall']):.2f}** "
         f"({min(r['wall'] for r in runs[k]):.2f}-{max(r['wall'] for r in runs[k]):.2f})")
    line("CPU s (user+sys), cores busy", lambda k: f"{med(k, lambda r: r['cpu']):.2f}, "
         f"{med(k, lambda r: r['cpu'] / r['wall']):.2f}")
    line("peak RSS MB (largest run)", lambda k: f"**{max(r['peak_mb'] for r in runs[k]):.0f}**")
    line(f"wall / {TARGET_S:.0f} s target", lambda k: f"{med(k, lambda r: r['wall']) / TARGET_S:.2f}")
    line("peak / 2 GB target", lambda k: f"{max(r['peak_mb'] for r in runs[k]) / TARGET_MB:.2f}")
    line("deformations found", lambda k: "/".join(str(r["found"]) for r in runs[k]))
    if runs["baseline nohtml"] and runs["ours nohtml"]:
        for kind in ("nohtml", "html"):
            b, o = runs["baseline " + kind], runs["ours " + kind]
            if b and o:
                print(f"\nbaseline / ours, {kind}: wall {statistics.median(r['wall'] for r in b) / statistics.median(r['wall'] for r in o):.2f}x, "
                      f"CPU {statistics.median(r['cpu'] for r in b) / statistics.median(r['cpu'] for r in o):.2f}x")
    ok = all(med(k, lambda r: r["wall"]) < TARGET_S and max(r["peak_mb"] for r in runs[k]) < TARGET_MB
             for k, _ in kinds if k.startswith("ours"))
    print(f"\ntarget (< {TARGET_S:.0f} s, < 2 GB) {'met' if ok else 'NOT met'} by our medians above; runs per kind: "
          + ", ".join(f"{label} {len(runs[k])}" for k, label in kinds))


if __name__ == "__main__":
    main(sys.argv[1:])
