#include "poincare/testing/internal/named_items.h"

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/internal/report_format.h"

namespace poincare::testing::internal {

const char* to_string(ItemKind kind) {
  switch (kind) {
    case ItemKind::kGuard:
      return "guard";
    case ItemKind::kStateElement:
      return "continuous-state element";
    case ItemKind::kParameter:
      return "numeric parameter";
    case ItemKind::kLeaf:
      return "leaf system";
  }
  return "item";
}

std::vector<NamedItem> ListItems(const System& system, ItemKind kind) {
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  std::vector<NamedItem> items;
  for (int k = 0; k < static_cast<int>(leaves.size()); ++k) {
    const LeafSystem& leaf = *leaves[k];
    const std::string path = leaf.GetPathName();
    switch (kind) {
      case ItemKind::kGuard:
        for (int g = 0; g < leaf.num_guards(); ++g)
          items.push_back({path + "/" + leaf.get_guard(g).get_name(), k, g});
        break;
      case ItemKind::kStateElement:
        for (int i = 0; i < leaf.num_continuous_states(); ++i) {
          const std::string& name = leaf.continuous_state_names()[i];
          items.push_back({path + "/" + (name.empty() ? "x" + std::to_string(i) : name), k, i});
        }
        break;
      case ItemKind::kParameter:
        for (int p = 0; p < leaf.num_numeric_parameters(); ++p)
          items.push_back({path + "/" + leaf.get_numeric_parameter_name(p), k, p});
        break;
      case ItemKind::kLeaf:
        items.push_back({path, k, -1});
        break;
    }
  }
  return items;
}

namespace {
bool Matches(const std::string& full, std::string_view name) {
  if (full == name) return true;
  return full.size() > name.size() &&
         full.compare(full.size() - name.size(), name.size(), name) == 0 &&
         full[full.size() - name.size() - 1] == '/';
}
}  // namespace

NamedItem FindItem(const System& system, ItemKind kind, std::string_view name,
                   std::string_view function) {
  const std::vector<NamedItem> items = ListItems(system, kind);
  std::vector<std::string> all, matching;
  const NamedItem* found = nullptr;
  for (const NamedItem& item : items) {
    all.push_back(item.full_name);
    if (Matches(item.full_name, name)) {
      matching.push_back(item.full_name);
      found = &item;
    }
  }
  if (matching.size() == 1) return *found;
  if (matching.empty()) {
    poincare::internal::ThrowLogicError(poincare::internal::StrCat(
        function, ": system '", system.GetPathName(), "' has no ", to_string(kind), " named '",
        name, "'; its ", to_string(kind), "s are ", FormatNames(all),
        ". Give the full name '<system path>/<name>' or a suffix of it after a '/'."));
  }
  poincare::internal::ThrowLogicError(poincare::internal::StrCat(
      function, ": the ", to_string(kind), " name '", name, "' is ambiguous in system '",
      system.GetPathName(), "': it matches ", FormatNames(matching),
      "; give more of the system path."));
}

std::vector<std::string> ContinuousStateNames(const System& system) {
  std::vector<std::string> names;
  for (const NamedItem& item : ListItems(system, ItemKind::kStateElement))
    names.push_back(item.full_name);
  return names;
}

}  // namespace poincare::testing::internal
