"""What each fault of a field record costs `flexring estimate`: revolutions reported, estimated
without a flag, and lost against the clean record, for one or more flexring binaries (a
baseline and today's), as the Markdown table of BENCHMARKS.md.

    python3 benchmarks/faults.py OLD_BINARY NEW_BINARY

Every record is made by `flexring signal` (INT1, 1500 N, 60 km/h, 10 kHz, 20 revolutions,
noise 2e-5) with the second binary, then damaged as a faulty logger or sensor would.
"""

import json
import math
import os
import random
import subprocess
import sys
import tempfile


def run(binary, path, *args):
    out = subprocess.run([binary, "estimate", "--input", path, "--format", "json", *args],
                         capture_output=True, text=True)
    revs = []
    for line in out.stdout.splitlines():
        try:
            revs.append(json.loads(line))
        except json.JSONDecodeError:
            pass
    return out.returncode, revs


def split(path):
    lines = open(path).read().splitlines()
    head = [l for l in lines if l.startswith("#") or l.startswith("t_s")]
    data = [l for l in lines if not (l.startswith("#") or l.startswith("t_s"))]
    return head, data


def write(path, head, data):
    with open(path, "w") as f:
        f.write("\n".join(head + data) + "\n")


def faults(base, d):
    """(name, file) of every damaged record."""
    head, data = split(base)
    rows = [l.split(",") for l in data]
    out = []

    def make(name, h, dat):
        p = os.path.join(d, name.replace(" ", "_") + ".csv")
        write(p, h, dat)
        out.append((name, p))

    make("clean", head, data)
    make("one duplicated time", head, data[:5000] + [data[5000]] + data[5000:])
    make("one backward time", head, data[:6000] + ["0.1,0.0,1e-4"] + data[6000:])
    make("one line dropped at a patch", head, data[:7370] + data[7371:])
    make("0.3 s of rows missing", head,
         [l for l in data if not 0.70 <= float(l.split(",")[0]) < 1.0])
    make("100 garbage lines", head, data[:5000] + ["garbage,line"] * 100 + data[5000:])
    make("one 2 MB line", head, data[:3000] + ["\0" * (2 << 20)] + data[3000:])
    random.seed(1)
    nohead = [h for h in head if not h.startswith("# sample_rate_hz")]
    make("±20 µs time jitter, no rate given", nohead,
         [",".join([repr(float(r[0]) + random.uniform(-20e-6, 20e-6))] + r[1:]) for r in rows])
    make("times rounded to 1 ms", head,
         [",".join([f"{round(float(r[0]), 3):.3f}"] + r[1:]) for r in rows])
    for secs in (1, 3):
        at = 8000
        still = [",".join([repr(float(rows[at][0]) + k * 1e-4), rows[at][1], rows[at][2]])
                 for k in range(secs * 10000)]
        later = [",".join([repr(float(r[0]) + secs)] + r[1:]) for r in rows[at:]]
        make(f"{secs} s standstill, one value", head, data[:at] + still + later)
    # The wheel's angle as a column: clean, wrapped, with NaN cells; the speed with NaN cells.
    phi = [float(r[1]) for r in rows]
    turns, unwrapped = 0.0, []
    for i, a in enumerate(phi):
        if i and a - phi[i - 1] < -math.pi:
            turns += 2 * math.pi
        unwrapped.append(a + turns)
    ahead = [h if not h.startswith("t_s") else "t_s,strain,wheel_angle_rad" for h in head]
    shead = [h if not h.startswith("t_s") else "t_s,strain,speed_kmh" for h in head]
    col = lambda vals: [",".join([r[0], r[2], v]) for r, v in zip(rows, vals)]
    random.seed(2)
    make("wheel angle column", ahead, col([repr(a) for a in unwrapped]))
    make("wheel angle wrapped to ±π", ahead,
         col([repr(math.atan2(math.sin(a), math.cos(a))) for a in unwrapped]))
    make("wheel angle, 0.1 % NaN", ahead,
         col(["nan" if random.random() < 0.001 else repr(a) for a in unwrapped]))
    make("speed column, 0.1 % NaN", shead,
         col(["nan" if random.random() < 0.001 else "60.0" for _ in rows]))
    return out


def main():
    binaries = sys.argv[1:]
    if not binaries:
        sys.exit(__doc__)
    with tempfile.TemporaryDirectory() as d:
        base = os.path.join(d, "base.csv")
        subprocess.run([binaries[-1], "signal", "--sensor", "strain", "--preset", "int1",
                        "--fz-n", "1500", "--speed-kmh", "60", "--sample-rate-hz", "10000",
                        "--revolutions", "20", "--noise", "2e-5", "--seed", "1", "--out", base],
                       check=True, capture_output=True)
        cases = faults(base, d)
        names = [os.path.basename(b) for b in binaries]
        print("| fault | " + " | ".join(f"{n}: revolutions, clean, lost, status" for n in names)
              + " |")
        print("|---|" + "---|" * len(binaries))
        clean_ok = {}
        for name, path in cases:
            cells = []
            for b in binaries:
                status, revs = run(b, path)
                ok = sum(1 for r in revs if r.get("fz_n") is not None and not r.get("flags")
                         and abs(r["fz_n"] - 1500.0) < 0.03 * 1500.0)
                wrong = sum(1 for r in revs if r.get("fz_n") is not None and not r.get("flags")
                            and abs(r["fz_n"] - 1500.0) >= 0.03 * 1500.0)
                if name == "clean":
                    clean_ok[b] = ok
                lost = clean_ok.get(b, ok) - ok
                extra = f", {wrong} wrong unflagged" if wrong else ""
                cells.append(f"{len(revs)}, {ok}, {lost}{extra}, exit {status}")
            print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
