#!/usr/bin/python3
"""The rings' scaling figure of docs/performance.md: CPU time per derivative evaluation
against the number of blocks, poincare and the hand-written loop, from the JSON that
`peer_comparison ring --sizes ...` prints.

    plot_ring_scaling.py RING_JSON OUTPUT.svg

Both sides take the same steps (the script refuses the file if they do not), so one count
of derivative evaluations (poincare's) divides both times. The figure is drawn by gnuplot
into a temporary file next to OUTPUT, checked to be a complete SVG, then renamed.
"""
import json
import os
import subprocess
import sys
import tempfile


def gnuplot_string(text):
    """text as a gnuplot single-quoted string: data, never code."""
    return "'" + text.replace("'", "''") + "'"


def rows(ring):
    out = []
    for r in ring["rings"]:
        if r["poincare_steps"] != r["hand_steps"]:
            raise SystemExit("plot_ring_scaling: n = %d: poincare took %d steps and the hand-written "
                             "loop %d; the per-derivative costs would not be comparable"
                             % (r["n"], r["poincare_steps"], r["hand_steps"]))
        evals = r["poincare_derivative_evaluations"]
        if evals <= 0:
            raise SystemExit("plot_ring_scaling: n = %d: no derivative evaluations recorded" % r["n"])
        blocks = 2 * r["n"]
        poincare_ns = 1e9 * r["poincare_cpu_sec"] / evals
        hand_ns = 1e9 * r["hand_cpu_sec"] / evals
        out.append((blocks, poincare_ns, hand_ns, poincare_ns / blocks, hand_ns / blocks))
    return out


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    source, target = sys.argv[1], sys.argv[2]
    with open(source) as f:
        data = rows(json.load(f))
    if not data:
        raise SystemExit("plot_ring_scaling: %s has no rings" % source)
    folder = os.path.dirname(os.path.abspath(target))
    with tempfile.TemporaryDirectory() as work:
        table = os.path.join(work, "ring_scaling.dat")
        with open(table, "w") as f:
            f.write("# blocks  poincare_ns_per_derivative  hand_ns_per_derivative  "
                    "poincare_ns_per_block  hand_ns_per_block\n")
            for row in data:
                f.write("%d %.6g %.6g %.6g %.6g\n" % row)
        fd, partial = tempfile.mkstemp(prefix=".ring_scaling.", suffix=".svg", dir=folder)
        os.close(fd)
        try:
            script = "\n".join([
                "set terminal svg size 900,420 font 'sans,12'",
                "set output " + gnuplot_string(partial),
                "set multiplot layout 1,2",
                "set logscale xy",
                "set grid",
                "set key top left",
                "set xlabel 'blocks in the diagram'",
                "set ylabel 'CPU time per derivative evaluation [ns]'",
                "plot %s using 1:2 with linespoints pt 7 title 'poincare', "
                "'' using 1:3 with linespoints pt 5 title 'hand-written loop'" % gnuplot_string(table),
                "set ylabel 'CPU time per block and derivative [ns]'",
                "set key top right",
                "plot %s using 1:4 with linespoints pt 7 title 'poincare', "
                "'' using 1:5 with linespoints pt 5 title 'hand-written loop'" % gnuplot_string(table),
                "unset multiplot",
                "set output",
                ""])
            subprocess.run(["gnuplot"], input=script, text=True, check=True)
            with open(partial, "rb") as f:
                f.seek(0, os.SEEK_END)
                f.seek(max(0, f.tell() - 64))
                if b"</svg>" not in f.read():
                    raise SystemExit("plot_ring_scaling: gnuplot left an incomplete SVG; %s "
                                     "is not written" % target)
            os.chmod(partial, 0o644)
            os.replace(partial, target)
        finally:
            if os.path.exists(partial):
                os.remove(partial)
    print("blocks | poincare [ns/derivative] | hand-written [ns/derivative] | poincare "
          "[ns/block] | hand-written [ns/block]")
    for row in data:
        print("%d | %.4g | %.4g | %.3g | %.3g" % row)


if __name__ == "__main__":
    main()
