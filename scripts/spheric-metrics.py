#!/usr/bin/env python3
"""SPHERIC test 2 against the MARIN measurements: the numbers docs/validation.md reports for the
`long` runs of the paper variant (scripts/spheric-paper-run.sh).

Usage: spheric-metrics.py RUN_DIR MARIN_FILE

Reads RUN_DIR/out/probes.csv (sph-solve) and the MARIN table (whitespace separated, header
line; columns 1 time, 2-9 P1..P8, 10 H3, 11 H2, 12 H1, 13 H4: the file's H1 and H3 labels are
swapped, cases/spheric-test2/reference/README.md §4). Both signals get the same 5 ms centred
moving average (as sph-post plot). Prints:
  - RMS of H2 and H4 against MARIN over [0, end of the run], at the MARIN sample times;
  - P1 and P3: the first time above 500 Pa, the first-impact peak (the largest value within
    0.1 s of that time) and its time, for the run and for MARIN;
  - the fluid particles lost and the solver's wall time, from RUN_DIR/logs/solve.log (every
    `done:` line: a resumed run has one per invocation).
Standard library only (no numpy), so it runs where the project builds.
"""
import bisect
import csv
import re
import sys
from pathlib import Path

MARIN_COLUMNS = {"P1": 1, "P3": 3, "H2": 10, "H4": 12}  # 0-based columns of the MARIN table
WINDOW = 0.005  # s, centred moving average
THRESHOLD = 500.0  # Pa, the first impact


def moving_average(t, v, width=WINDOW):
    """Centred moving average over [t - width/2, t + width/2] (prefix sums)."""
    prefix = [0.0]
    for x in v:
        prefix.append(prefix[-1] + x)
    out = []
    for ti in t:
        lo = bisect.bisect_left(t, ti - width / 2)
        hi = bisect.bisect_right(t, ti + width / 2)
        out.append((prefix[hi] - prefix[lo]) / (hi - lo))
    return out


def interpolate(t, v, x):
    k = bisect.bisect_left(t, x)
    if k <= 0:
        return v[0]
    if k >= len(t):
        return v[-1]
    w = (x - t[k - 1]) / (t[k] - t[k - 1])
    return v[k - 1] * (1 - w) + v[k] * w


def first_impact(t, v):
    """(time above THRESHOLD, peak, peak time) of a smoothed signal; None when it never is."""
    start = next((i for i, x in enumerate(v) if x > THRESHOLD), None)
    if start is None:
        return None
    end = bisect.bisect_right(t, t[start] + 0.1)
    peak = max(range(start, end), key=lambda i: v[i])
    return t[start], v[peak], t[peak]


def load_run(run):
    with open(run / "out" / "probes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"spheric-metrics: {run}/out/probes.csv has no rows")
    time_key = next(k for k in rows[0] if k.startswith("time"))
    t = [float(r[time_key]) for r in rows]
    sig = {}
    for name in MARIN_COLUMNS:
        key = next((k for k in rows[0] if k.split(" ")[0] == name), None)
        if key is None:
            sys.exit(f"spheric-metrics: {run}/out/probes.csv has no column {name}")
        sig[name] = [float(r[key]) for r in rows]
    return t, sig


def load_marin(path):
    t, sig = [], {n: [] for n in MARIN_COLUMNS}
    with open(path) as f:
        next(f)  # header
        for line in f:
            x = line.split()
            if len(x) != 13:
                continue
            t.append(float(x[0]))
            for n, c in MARIN_COLUMNS.items():
                sig[n].append(float(x[c]))
    return t, sig


def log_summary(run):
    log = run / "logs" / "solve.log"
    if not log.exists():
        return "no logs/solve.log (not run through sph-run)"
    text = log.read_text(errors="replace")
    lost = [int(n) for n in re.findall(r"done: [^\n]*?(\d+) fluid particles left through open faces", text)]
    per_run = []  # wall time of each invocation (a paused process counts its pause)
    for d in re.findall(r"done: .*? steps in ([^,]+),", text):
        seconds = 0.0
        for value, unit in re.findall(r"([0-9.]+) (h|min|s)\b", d):
            seconds += float(value) * {"h": 3600, "min": 60, "s": 1}[unit]
        per_run.append(seconds)
    guards = re.findall(r"(?m)^.*(?:would leave|non-finite|fell below).*$", text)
    runs = " + ".join(f"{x / 3600:.2f}" for x in per_run) or "n/a"
    return (f"fluid particles lost through open faces: {sum(lost) if lost else 'n/a'} "
            f"(over {len(lost)} invocation(s)); guards: {len(guards)}; "
            f"solver wall time {sum(per_run) / 3600:.2f} h ({runs} h per invocation)")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.split("\n\n")[1])
    run, marin = Path(sys.argv[1]), Path(sys.argv[2])
    t, sim = load_run(run)
    mt, mea = load_marin(marin)
    end = t[-1]
    print(f"run {run}: probes to t = {end:.4f} s ({len(t)} rows)")
    sim_ma = {n: moving_average(t, v) for n, v in sim.items()}
    mea_ma = {n: moving_average(mt, v) for n, v in mea.items()}
    for n in ("H2", "H4"):
        diffs = [interpolate(t, sim_ma[n], x) - y for x, y in zip(mt, mea_ma[n]) if x <= end]
        rms = (sum(d * d for d in diffs) / len(diffs)) ** 0.5
        print(f"{n}: RMS against MARIN over 0-{end:.2f} s = {rms:.4f} m ({len(diffs)} samples)")
    for n in ("P1", "P3"):
        s, m = first_impact(t, sim_ma[n]), first_impact(mt, mea_ma[n])
        if s is None:
            print(f"{n}: never above {THRESHOLD:.0f} Pa")
            continue
        print(f"{n}: above {THRESHOLD:.0f} Pa at {s[0]:.4f} s (MARIN {m[0]:.4f} s); first peak "
              f"{s[1]:.0f} Pa at {s[2]:.4f} s (MARIN {m[1]:.0f} Pa at {m[2]:.4f} s): "
              f"{100 * (s[1] / m[1] - 1):+.1f} %, {1000 * (s[2] - m[2]):+.1f} ms")
    print(log_summary(run))


if __name__ == "__main__":
    main()
