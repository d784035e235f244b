#include "poincare/cli/entries/builtin.h"

namespace poincare::cli {

void RegisterBuiltinEntries(DiagramRegistry* registry) {
  RegisterSingleHopper(registry);
  RegisterCoupledHoppers(registry);
  RegisterJuggler(registry);
  RegisterHopperMap(registry);
  RegisterJugglerMap(registry);
  RegisterVanDerPol(registry);
  RegisterSemiQuad(registry);
}

const DiagramRegistry& GetBuiltinEntries() {
  static const DiagramRegistry registry = [] {
    DiagramRegistry r;
    RegisterBuiltinEntries(&r);
    return r;
  }();
  return registry;
}

}  // namespace poincare::cli
