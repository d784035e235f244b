#pragma once
/// @file
/// The `poincare` command-line tool as a library: the commands that run on a registry of
/// diagrams (registry.h) (list, simulate, limit-cycle, sweep, graph, gait-check). main.cc
/// only forwards its arguments to RunCli(); the tests call RunCli() directly.
///
///   poincare list
///   poincare simulate NAME [--set P=V]... [--csv FILE] [--plot FILE] [--json]
///   poincare limit-cycle NAME [--set P=V]... [--jacobian fd|variational] [--threads N]
///                             [--verbose] [--json]
///   poincare sweep NAME --param P=START:STOP:COUNT [--param ...] [--set P=V]...
///                       [--threads N] [--csv FILE] [--plot FILE] [--json]
///   poincare graph NAME [--set P=V]...
///   poincare gait-check GAIT [--json]
///
/// A diagram joins the tool with one DiagramRegistry::Register() call in its own file of
/// cli/entries/ (registry.h): its name, its parameters (name, default, meaning, valid range
/// or valid names) and a function that builds a CliModel from parameter values; a gait
/// joins with DiagramRegistry::RegisterGait(). entries/builtin.cc lists the registrations.
///
/// Errors (unknown names, bad values, values out of range, a model that refuses its
/// parameters, an option given twice, an output that cannot be written, a run larger than
/// the limits below) print one line to the error stream and
/// return a non-zero status: 2 for a usage error (found before anything is computed), 1 for
/// a command that ran and failed (no cycle found, a simulation that stopped early or ended
/// in a state the model cannot reach, a plot that could not be drawn, an output stream that
/// failed), 128 + the signal (130 for SIGINT, 143 for SIGTERM) for a sweep that was
/// interrupted (the points computed so far are written to its --csv file and printed).
///
/// Outputs. --csv and --plot files are checked before the computation starts (their folder
/// exists and a file can be created in it; the two are not the same file) and written
/// through OutputFile (a temporary file renamed on success: a failed write never leaves a
/// partial file). The plot's format comes from the extension of --plot (.png, .svg, .pdf).
/// Nothing from the command line reaches a shell: gnuplot is started with an argv, and the
/// file names in its script are quoted as gnuplot strings (gnuplot_runner.h).
///
/// Limits (refused before starting, with the limit in the message):
///  - simulate: the run's log holds one sample per integration step. Its memory is bounded
///    by kMaxLogBytes (1 GiB, registry.h); each diagram's `duration` has a maximum derived
///    from it and from the diagram's measured samples per simulated second (its entry in
///    cli/entries/), and a run whose log outgrows the budget anyway (other parameters, a
///    stiffer run) stops with status 1 saying so.
///  - sweep: at most kMaxSweepPoints grid points in all, and at most that many per axis.
///    Each point keeps its summary and its cycle's context: measured 1.8 kB a point for
///    juggler-map (maximum resident size of 1000 and 10000 points), more for a diagram with
///    a larger state; a limit-cycle search per point also takes 10 ms to seconds.
///
/// Units: SI, as each parameter's description says.

#include <iosfwd>
#include <string>
#include <vector>

#include "poincare/cli/registry.h"

namespace poincare::cli {

/// Runs the tool with `args` (without the program name) on the built-in entries
/// (GetBuiltinEntries(), entries/builtin.h), writing results to `out` and errors to `err`.
/// Returns the exit status (0, 1, 2 or 128 + a signal; see above).
int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// The same with another registry.
int RunCli(const DiagramRegistry& registry, const std::vector<std::string>& args,
           std::ostream& out, std::ostream& err);

}  // namespace poincare::cli
