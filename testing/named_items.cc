#include "poincare/testing/internal/named_items.h"

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/system_names.h"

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
          items.push_back({JoinSystemPath(path, leaf.get_guard(g).get_name()), k, g});
        break;
      case ItemKind::kStateElement:
        for (int i = 0; i < leaf.num_continuous_states(); ++i)
          items.push_back({JoinSystemPath(path, ContinuousStateElementName(leaf, i)), k, i});
        break;
      case ItemKind::kParameter:
        for (int p = 0; p < leaf.num_numeric_parameters(); ++p)
          items.push_back({JoinSystemPath(path, leaf.get_numeric_parameter_name(p)), k, p});
        break;
      case ItemKind::kLeaf:
        items.push_back({path, k, -1});
        break;
    }
  }
  return items;
}

NamedItem FindItem(const System& system, ItemKind kind, std::string_view name,
                   std::string_view function) {
  const std::vector<NamedItem> items = ListItems(system, kind);
  std::vector<std::string> full_names;
  for (const NamedItem& item : items) full_names.push_back(item.full_name);
  const std::string root_path = system.GetPathName();
  return items[ResolveSystemName(full_names, {function, root_path, to_string(kind)}, name)];
}

std::vector<std::string> ContinuousStateNames(const System& system) {
  std::vector<std::string> names;
  for (const NamedItem& item : ListItems(system, ItemKind::kStateElement))
    names.push_back(item.full_name);
  return names;
}

}  // namespace poincare::testing::internal
