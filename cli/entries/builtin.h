#pragma once
/// @file
/// The command-line tool's built-in entries. Each model or study registers its own diagrams
/// and gaits in its file of cli/entries/ with one function declared here;
/// RegisterBuiltinEntries() calls them from one list (builtin.cc), so a new entry joins with
/// its file, its declaration and one line there. The order of the list is the order of
/// `poincare list`.

#include "poincare/cli/registry.h"

namespace poincare::cli {

/// single-hopper (hoppers.cc).
void RegisterSingleHopper(DiagramRegistry* registry);
/// coupled-hoppers (hoppers.cc).
void RegisterCoupledHoppers(DiagramRegistry* registry);
/// juggler (juggler.cc).
void RegisterJuggler(DiagramRegistry* registry);
/// hopper-map (hoppers.cc).
void RegisterHopperMap(DiagramRegistry* registry);
/// juggler-map (juggler.cc).
void RegisterJugglerMap(DiagramRegistry* registry);
/// van-der-pol (van_der_pol.cc).
void RegisterVanDerPol(DiagramRegistry* registry);
/// semiquad-walker and the gait semiquad (semiquad.cc).
void RegisterSemiQuad(DiagramRegistry* registry);

/// Registers every built-in entry into `registry`, in `list`'s order.
void RegisterBuiltinEntries(DiagramRegistry* registry);
/// The registry with the built-in entries, made on first use.
const DiagramRegistry& GetBuiltinEntries();

}  // namespace poincare::cli
