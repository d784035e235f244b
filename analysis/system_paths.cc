#include "poincare/analysis/system_paths.h"

#include <charconv>

#include "poincare/framework/error.h"

namespace poincare {
namespace {

// Parses a trailing "[k]"; returns the stem and sets *index (or -1 without brackets).
std::string_view SplitIndexSuffix(std::string_view text, int* index) {
  *index = -1;
  if (text.empty() || text.back() != ']') return text;
  const size_t open = text.rfind('[');
  if (open == std::string_view::npos) return text;
  const std::string_view digits = text.substr(open + 1, text.size() - open - 2);
  int value = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || ptr != digits.data() + digits.size() || digits.empty()) return text;
  *index = value;
  return text.substr(0, open);
}

// One numeric parameter or continuous-state element of a leaf, under its full name.
struct LeafItem {
  int leaf = -1;  // in GetLeaves() order
  int index = -1;
};

// Every numeric parameter of `leaves`, with its full name in `full_names`.
std::vector<LeafItem> ListParameters(const std::vector<LeafLocator>& leaves,
                                     std::vector<std::string>* full_names) {
  std::vector<LeafItem> items;
  for (const LeafLocator& leaf : leaves)
    for (int p = 0; p < leaf.leaf->num_numeric_parameters(); ++p) {
      items.push_back({leaf.leaf_index, p});
      full_names->push_back(
          JoinSystemPath(leaf.leaf->GetPathName(), leaf.leaf->get_numeric_parameter_name(p)));
    }
  return items;
}

}  // namespace

std::vector<LeafLocator> GetLeaves(const System& root) {
  std::vector<const LeafSystem*> leaves;
  root.GetLeafSystems(&leaves);
  const std::string root_path = root.GetPathName();
  std::vector<LeafLocator> out;
  for (int k = 0; k < static_cast<int>(leaves.size()); ++k)
    out.push_back({leaves[k], k, GetRelativeName(leaves[k]->GetPathName(), root_path)});
  return out;
}

LeafLocator FindLeaf(const System& root, std::string_view path) {
  const std::vector<LeafLocator> leaves = GetLeaves(root);
  std::vector<std::string> full_names;
  for (const LeafLocator& leaf : leaves) full_names.push_back(leaf.leaf->GetPathName());
  const std::string root_path = root.GetPathName();
  return leaves[ResolveSystemName(full_names, {"FindLeaf()", root_path, "leaf system"}, path)];
}

std::vector<std::string> GetNumericParameterNames(const System& root) {
  std::vector<std::string> names;
  for (const LeafLocator& leaf : GetLeaves(root))
    for (int p = 0; p < leaf.leaf->num_numeric_parameters(); ++p) {
      const std::string base = JoinSystemPath(leaf.path, leaf.leaf->get_numeric_parameter_name(p));
      const int size = static_cast<int>(leaf.leaf->default_numeric_parameters()[p].size());
      if (size == 1) {
        names.push_back(base);
      } else {
        for (int e = 0; e < size; ++e) names.push_back(internal::StrCat(base, "[", e, "]"));
      }
    }
  return names;
}

ParameterLocator FindNumericParameter(const System& root, std::string_view name) {
  const char* fn = "FindNumericParameter()";
  int element = -1;
  const std::string_view stem = SplitIndexSuffix(name, &element);
  const std::vector<LeafLocator> leaves = GetLeaves(root);
  std::vector<std::string> full_names;
  const std::vector<LeafItem> items = ListParameters(leaves, &full_names);
  const std::string root_path = root.GetPathName();
  const LeafItem& item =
      items[ResolveSystemName(full_names, {fn, root_path, "numeric parameter"}, stem)];
  const LeafLocator& leaf = leaves[item.leaf];
  const std::string& parameter = leaf.leaf->get_numeric_parameter_name(item.index);
  const int size = static_cast<int>(leaf.leaf->default_numeric_parameters()[item.index].size());
  POINCARE_THROW_UNLESS(element >= 0 || size == 1, fn, ": parameter '", name, "' has ", size,
                        " elements; name one as '", name, "[k]'.");
  const int e = element < 0 ? 0 : element;
  POINCARE_THROW_UNLESS(e < size, fn, ": parameter '", stem, "' has ", size,
                        " elements, so element ", e, " does not exist.");
  ParameterLocator out;
  out.leaf = leaf;
  out.parameter_index = item.index;
  out.element = e;
  out.name = size == 1 ? JoinSystemPath(leaf.path, parameter)
                       : internal::StrCat(JoinSystemPath(leaf.path, parameter), "[", e, "]");
  return out;
}

std::vector<std::string> GetContinuousStateNames(const System& root) {
  std::vector<std::string> names;
  for (const LeafLocator& leaf : GetLeaves(root))
    for (int i = 0; i < leaf.leaf->num_continuous_states(); ++i)
      names.push_back(JoinSystemPath(leaf.path, ContinuousStateElementName(*leaf.leaf, i)));
  return names;
}

ContinuousStateLocator FindContinuousState(const System& root, std::string_view name) {
  const std::vector<LeafLocator> leaves = GetLeaves(root);
  // Each element by its name, and (if it has a declared name) by its index, "x<i>".
  std::vector<std::string> full_names, by_index;
  std::vector<LeafItem> items;  // in root order, so an item's index is its root index
  for (const LeafLocator& leaf : leaves)
    for (int i = 0; i < leaf.leaf->num_continuous_states(); ++i) {
      items.push_back({leaf.leaf_index, i});
      full_names.push_back(
          JoinSystemPath(leaf.leaf->GetPathName(), ContinuousStateElementName(*leaf.leaf, i)));
      by_index.push_back(JoinSystemPath(leaf.leaf->GetPathName(), internal::StrCat("x", i)));
    }
  const std::string root_path = root.GetPathName();
  NameLookup lookup = LookUpSystemName(full_names, root_path, name);
  if (!lookup.found() && !lookup.ambiguous()) {
    const NameLookup by_number = LookUpSystemName(by_index, root_path, name);
    if (by_number.found()) lookup = by_number;
  }
  if (!lookup.found())
    internal::ThrowLogicError(DescribeFailedLookup(
        lookup, full_names, {"FindContinuousState()", root_path, "continuous-state element"},
        name));
  const LeafItem& item = items[lookup.index];
  ContinuousStateLocator out;
  out.leaf = leaves[item.leaf];
  out.element = item.index;
  out.root_index = lookup.index;
  out.name = JoinSystemPath(out.leaf.path, ContinuousStateElementName(*out.leaf.leaf, item.index));
  return out;
}

}  // namespace poincare
