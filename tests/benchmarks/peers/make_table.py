#!/usr/bin/python3
"""Prints the peer-comparison table from the results folder of run_peer_benchmarks.sh.

Ratios are of CPU times (each the minimum of its repeats), measured in the same run; the
ratio of wall times is shown beside them. "x slower" columns read peer / poincare, the
framework overhead reads poincare / hand-written.
"""
import json
import os
import sys


def load(folder, name):
    path = os.path.join(folder, name)
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        return None
    with open(path) as f:
        return json.loads(f.read().strip().splitlines()[-1])


def bottoms(folder, name):
    path = os.path.join(folder, name)
    if not os.path.exists(path):
        return None
    out = {"hopper1": [], "hopper2": []}
    with open(path) as f:
        for line in f:
            who, t = line.strip().split(",")
            out[who].append(float(t))
    return out


def compare(ref, other):
    """(max |dt| over the common bottoms of each hopper, counts ref, counts other)."""
    if ref is None or other is None:
        return None
    d = 0.0
    for h in ("hopper1", "hopper2"):
        for a, b in zip(ref[h], other[h]):
            d = max(d, abs(a - b))
    n_ref = sum(len(v) for v in ref.values())
    n_other = sum(len(v) for v in other.values())
    first = max(abs(ref[h][0] - other[h][0]) for h in ("hopper1", "hopper2"))
    return d, n_ref, n_other, first


def ms(x):
    return "%.3g" % (1e3 * x) if x < 1 else "%.4g" % (1e3 * x)


def main():
    folder = sys.argv[1]
    rows = []
    cpp = [r for r in (load(folder, "hoppers_cpp.json"), load(folder, "hoppers_cpp_2.json")) if r]
    h = min(cpp, key=lambda r: r["poincare_cpu_sec"]) if cpp else None
    hand = min(r["hand_cpu_sec"] for r in cpp) if cpp else None
    hand_wall = min(r["hand_sec"] for r in cpp) if cpp else None
    ref = bottoms(folder, "bottoms_poincare.csv")
    sp = load(folder, "hoppers_scipy.json")
    oc = load(folder, "hoppers_octave.json")
    op = load(folder, "hoppers_octave_polished.json")

    def row(what, p_cpu, p_wall, peer, peer_cpu, peer_wall, overhead, events, goal, met):
        ratio = p_cpu / peer_cpu if overhead else peer_cpu / p_cpu
        wall = p_wall / peer_wall if overhead else peer_wall / p_wall
        rows.append([what, ms(p_cpu), peer, ms(peer_cpu), "%.3g" % ratio, "%.3g" % wall, events,
                     goal, "yes" if met(ratio) else "no"])

    if h:
        d = h["hand_bottom_difference_sec"]
        row("coupled hoppers, 100 s", h["poincare_cpu_sec"], h["poincare_sec"],
            "hand-written C++ loop", hand, hand_wall, True,
            "%.1e (%d bottoms)" % (d, sum(h["bottoms"])), "overhead <= 1.5", lambda r: r <= 1.5)
    if h and sp:
        c = compare(ref, bottoms(folder, "bottoms_scipy.csv"))
        row("coupled hoppers, 100 s", h["poincare_cpu_sec"], h["poincare_sec"],
            "SciPy %s solve_ivp RK45, events" % sp["scipy"], sp["scipy_cpu_sec"], sp["scipy_sec"],
            False, "%.1e (%d/%d bottoms; first %.1e)" % c, ">= 30x", lambda r: r >= 30)
    if h and oc:
        c = compare(ref, bottoms(folder, "bottoms_octave.csv"))
        row("coupled hoppers, 100 s", h["poincare_cpu_sec"], h["poincare_sec"],
            "Octave %s ode45, its own event location" % oc["octave"], oc["octave_cpu_sec"],
            oc["octave_sec"], False, "%.1e (%d/%d bottoms; first %.1e)" % c, ">= 100x", lambda r: r >= 100)
    if h and op:
        c = compare(ref, bottoms(folder, "bottoms_octave_polished.csv"))
        row("coupled hoppers, 100 s", h["poincare_cpu_sec"], h["poincare_sec"],
            "Octave ode45, events polished to 1e-12 s", op["octave_cpu_sec"], op["octave_sec"],
            False, "%.1e (%d/%d bottoms; first %.1e)" % c, ">= 100x", lambda r: r >= 100)
    w = load(folder, "walker.json")
    if w:
        row("SemiQuad walker, 10 steps (%.1f s)" % w["simulated_sec"], w["poincare_cpu_sec"],
            w["poincare_sec"], "bare MultibodyModel loop", w["bare_cpu_sec"], w["bare_sec"], True,
            "%.1e (%d/%d events)" % (w["event_difference_sec"], w["events"], w["bare_events"]),
            "overhead <= 1.5", lambda r: r <= 1.5)
    lc = [r for r in (load(folder, "limit_cycle_cpp.json"), load(folder, "limit_cycle_cpp_2.json")) if r]
    ls = load(folder, "limit_cycle_scipy.json")
    if lc and ls:
        l = min(lc, key=lambda r: r["poincare_cpu_sec"])
        d = max(abs(a - b) for a, b in zip(l["fixed_point"], ls["fixed_point"]))
        row("coupled hoppers' limit cycle", l["poincare_cpu_sec"], l["poincare_sec"],
            "SciPy least_squares(lm) around solve_ivp", ls["scipy_cpu_sec"], ls["scipy_sec"],
            False, "period %.1e, fixed point %.1e (sims %d/%d)" % (
                abs(l["period_sec"] - ls["period_sec"]), d, l["simulations"], ls["simulations"]),
            ">= 30x", lambda r: r >= 30)

    header = ["what", "poincare [ms CPU]", "peer", "peer [ms CPU]", "ratio", "ratio (wall)",
              "bottom times: max abs(dt) vs poincare [s]", "goal", "met"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    print()
    print("ratio: peer / poincare, except 'overhead' rows: poincare / hand-written.")

    steps = []
    if h:
        steps.append("poincare %d (the hand-written loop %d)" % (h["poincare_steps"], h["hand_steps"]))
    for label, r, key in (("SciPy", sp, "scipy_cpu_sec"), ("Octave", oc, "octave_cpu_sec")):
        if r and r.get("steps"):
            steps.append("%s %d (%.0f us CPU a step)" % (label, r["steps"], 1e6 * r[key] / r["steps"]))
    if steps:
        print()
        print("Integration steps for the hoppers' 100 s: " + ", ".join(steps) + ".")
    reference = bottoms(folder, "bottoms_reference.csv")
    if reference is not None:
        print()
        print("Bottom times against a reference (SciPy DOP853, tolerances 3e-14), max abs(dt) [s]:")
        for label, name in (("poincare", "bottoms_poincare.csv"), ("SciPy RK45", "bottoms_scipy.csv"),
                            ("Octave, polished events", "bottoms_octave_polished.csv"),
                            ("Octave, its own events", "bottoms_octave.csv")):
            c = compare(reference, bottoms(folder, name))
            if c is not None:
                print("- %s: %.1e (%d/%d bottoms; first %.1e)" % ((label,) + c))

    ring = load(folder, "ring.json")
    if ring:
        print()
        hdr = ["oscillators", "blocks", "simulated [s]", "poincare [sim s / CPU s]",
               "poincare [sim s / wall s]", "hand-written [sim s / CPU s]", "overhead (CPU)",
               "poincare per block and derivative [ns CPU]", "steps", "max abs(x - x_hand)"]
        print("| " + " | ".join(hdr) + " |")
        print("|" + "---|" * len(hdr))
        for r in ring["rings"]:
            evals = r.get("poincare_derivative_evaluations", 0)
            per_block = (1e9 * r["poincare_cpu_sec"] / evals / (2 * r["n"])) if evals else float("nan")
            print("| %d | %d | %g | %.4g | %.4g | %.4g | %.3g | %.0f | %d | %.1e |" % (
                r["n"], 2 * r["n"], r["simulated_sec"], r["simulated_sec"] / r["poincare_cpu_sec"],
                r["simulated_sec"] / r["poincare_sec"], r["simulated_sec"] / r["hand_cpu_sec"],
                r["poincare_cpu_sec"] / r["hand_cpu_sec"], per_block, r["poincare_steps"],
                r["state_difference"]))
    for name in ("load_before.txt", "load_after.txt"):
        path = os.path.join(folder, name)
        if os.path.exists(path):
            with open(path) as f:
                print("%s: %s" % (name[:-4].replace("_", " "), f.read().strip()))


if __name__ == "__main__":
    main()
