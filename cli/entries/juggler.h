#pragma once
/// @file
/// The juggler's physical check of a run, for its entries (juggler.cc) and their tests.

#include <string>

#include "poincare/framework/simulation_log.h"

namespace poincare::cli {

/// The juggler's check of a run (CliModel::CheckRun()): empty if every logged ball height
/// (the columns named ".../b") stays at or above the paddle, b >= -1e-6 m; else which ball
/// went below it, when, and where it ends.
std::string FindBallBelowPaddle(const SignalLog& state_log);

}  // namespace poincare::cli
