#pragma once
/// @file
/// Internal to poincare::testing: finding the guards, continuous-state elements, numeric
/// parameters and leaves of a System (a leaf or a diagram) by name, with the error messages
/// the harness and the checks share.
///
/// Naming rule: framework/system_names.h's, as everywhere: the full name of an item of a leaf
/// is "<leaf path>/<name>", the leaf path being LeafSystem::GetPathName(); a name given by a
/// user matches an item if it is its full name, its name relative to the system, or a unique
/// suffix of it that starts right after a '/'. Continuous-state elements without a declared
/// name are "<leaf path>/x<i>", as in Simulator::EnableStateLogging().

#include <string>
#include <string_view>
#include <vector>

#include "poincare/framework/system.h"

namespace poincare::testing::internal {

/// What a name refers to.
enum class ItemKind { kGuard, kStateElement, kParameter, kLeaf };

/// One named item of a leaf of the system.
struct NamedItem {
  std::string full_name;  ///< "<leaf path>/<name>" (for kLeaf: the leaf path).
  int leaf = -1;          ///< Index in System::GetLeafSystems() order.
  int index = -1;         ///< Guard index, state element (within the leaf), parameter index.
};

/// Every item of `kind` in `system`, leaves in GetLeafSystems() order.
std::vector<NamedItem> ListItems(const System& system, ItemKind kind);

/// The item `name` matches.
/// @throws std::exception, starting with `function`, if no item or several match; the
///         message names the system and lists the valid names.
NamedItem FindItem(const System& system, ItemKind kind, std::string_view name,
                   std::string_view function);

/// "guard", "continuous-state element", "numeric parameter" or "leaf system".
const char* to_string(ItemKind kind);

/// The names of the continuous-state elements of the whole system, in
/// Context::CopyContinuousStateVector() order.
std::vector<std::string> ContinuousStateNames(const System& system);

}  // namespace poincare::testing::internal
