#!/usr/bin/python3
"""Prints the integrator tables of docs/performance.md ("Integrators") from the results folder
of run_peer_benchmarks.sh: the coupled hoppers' 100 s and limit cycle with Dormand-Prince 5(4)
and 8(5,3) against SciPy's DOP853 (its best method at rtol 1e-12), and the stiff DC motor with
Radau5 against SciPy's Radau, each against a reference solution.

CPU times are the minimum of the repeats, measured in the same run.
"""
import json
import os
import sys

from make_table import bottoms, compare, load, ms


def hopper_rows(folder):
    reference = bottoms(folder, "bottoms_reference.csv")
    scipy_best = load(folder, "hoppers_scipy_dop853.json")
    runs = [("poincare Dormand-Prince 5(4)", load(folder, "hoppers_cpp_dp5.json"),
             "bottoms_poincare_dp5.csv", "poincare_cpu_sec", "poincare_steps",
             "poincare_derivative_evaluations"),
            ("poincare DOP853", load(folder, "hoppers_cpp_dop853.json"),
             "bottoms_poincare_dop853.csv", "poincare_cpu_sec", "poincare_steps",
             "poincare_derivative_evaluations"),
            ("poincare DOP853, 8 guard samples a step", load(folder, "hoppers_cpp_dop853_8.json"),
             "bottoms_poincare_dop853_8.csv", "poincare_cpu_sec", "poincare_steps",
             "poincare_derivative_evaluations"),
            ("SciPy solve_ivp RK45 (rtol = atol = 1e-12)", load(folder, "hoppers_scipy.json"),
             "bottoms_scipy.csv", "scipy_cpu_sec", "steps", None),
            ("SciPy solve_ivp DOP853 (rtol 1e-12, atol 1e-14)", scipy_best,
             "bottoms_scipy_dop853.csv", "scipy_cpu_sec", "steps", None)]
    print("| coupled hoppers, 100 s | CPU [ms] | steps | derivatives | bottom times vs reference, "
          "max abs(dt) [s] | SciPy DOP853 / this (CPU) |")
    print("|---|---|---|---|---|---|")
    for label, r, events, cpu, steps, evals in runs:
        if r is None:
            continue
        c = compare(reference, bottoms(folder, events))
        err = "%.1e (%d/%d)" % (c[0], c[1], c[2]) if c else "-"
        ratio = "%.3g" % (scipy_best["scipy_cpu_sec"] / r[cpu]) if scipy_best else "-"
        print("| %s | %s | %d | %s | %s | %s |" % (label, ms(r[cpu]), r[steps],
                                                  r[evals] if evals else "-", err, ratio))
    print()
    print("Reference: SciPy DOP853 at rtol = atol = 3e-14 (bottoms_reference.csv).")


def limit_cycle_rows(folder):
    runs = [("poincare Dormand-Prince 5(4)", load(folder, "limit_cycle_cpp_dp5.json"), "poincare"),
            ("poincare DOP853", load(folder, "limit_cycle_cpp_dop853.json"), "poincare"),
            ("poincare DOP853, 8 guard samples a step",
             load(folder, "limit_cycle_cpp_dop853_8.json"), "poincare"),
            ("SciPy least_squares(lm), solve_ivp RK45", load(folder, "limit_cycle_scipy.json"),
             "scipy"),
            ("SciPy least_squares(lm), solve_ivp DOP853",
             load(folder, "limit_cycle_scipy_dop853.json"), "scipy")]
    runs = [r for r in runs if r[1] is not None]
    if not runs:
        return
    best = runs[1][1] if len(runs) > 1 else runs[0][1]
    print()
    print("| coupled hoppers' limit cycle | CPU [ms] | simulations | period [s] | "
          "period - DOP853's [s] | this / poincare DOP853 (CPU) |")
    print("|---|---|---|---|---|---|")
    for label, r, who in runs:
        cpu = r[who + "_cpu_sec"]
        print("| %s | %s | %d | %.13f | %.1e | %.3g |" % (
            label, ms(cpu), r["simulations"], r["period_sec"], r["period_sec"] - best["period_sec"],
            cpu / best["poincare_cpu_sec"]))


def dc_motor_rows(folder):
    radau = load(folder, "dc_motor_cpp_radau5.json")
    dop = load(folder, "dc_motor_cpp_dop853.json")
    sp = load(folder, "dc_motor_scipy.json")
    if radau is None:
        return
    scipy_radau = [r for r in (sp["runs"] if sp else []) if r["method"] == "Radau"]
    print()
    print("| DC motor, 1 s (stiff) | rtol = atol | CPU [ms] | steps | derivatives | "
          "error vs exact | SciPy Radau at equal or better accuracy: CPU [ms] (its rtol) | ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for label, data in (("poincare Radau5", radau), ("poincare DOP853", dop)):
        if data is None:
            continue
        for r in data["runs"]:
            match = [s for s in scipy_radau if s["error"] <= r["error"]]
            m = min(match, key=lambda s: s["scipy_cpu_sec"]) if match else None
            print("| %s | %.0e | %s | %d | %d | %.1e | %s | %s |" % (
                label, r["tolerance"], ms(r["poincare_cpu_sec"]), r["steps"],
                r["derivative_evaluations"], r["error"],
                "%s (%.0e)" % (ms(m["scipy_cpu_sec"]), m["tolerance"]) if m else "-",
                "%.3g" % (m["scipy_cpu_sec"] / r["poincare_cpu_sec"]) if m else "-"))
    for s in (sp["runs"] if sp else []):
        print("| SciPy %s %s | %.0e | %s | - | %d | %.1e | | |" % (
            sp["scipy"], s["method"], s["tolerance"], ms(s["scipy_cpu_sec"]),
            s["derivative_evaluations"], s["error"]))
    print()
    print("Error: the largest of |i - i_exact| / 12 A and |omega - omega_exact| / 240 rad/s at "
          "t = 1e-5, 3e-5, 1e-4, 1e-3, 0.01, 0.1 and 1 s (exact: the linear system's "
          "exponential).")


def main():
    folder = sys.argv[1]
    hopper_rows(folder)
    limit_cycle_rows(folder)
    dc_motor_rows(folder)


if __name__ == "__main__":
    main()
