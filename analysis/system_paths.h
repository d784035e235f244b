#pragma once
/// @file
/// Finding things inside a system by name: a leaf system by its path, a numeric parameter
/// ("hopper1/omega"), an element of the continuous state ("hopper1/x"), an element of a
/// discrete-state group. Analysis tools (sections, sweeps, the command-line tool) take names
/// so that a user can point at any part of a diagram without holding C++ handles to it.
///
/// Names are resolved by the one rule of framework/system_names.h: the full name
/// ("coupled_hoppers/hopper1/omega", starting with the root's own name), the name relative to
/// the root ("hopper1/omega"; "sub/hopper1/omega" in a nested diagram), or a unique suffix after
/// a '/' ("omega" if one leaf has it). For a root that is itself a leaf, the empty path and its
/// own name both name it. The names these functions return are relative to the root.
///
/// Every function here costs O(number of leaves + their names) and throws std::exception
/// with the message of system_names.h when a name does not resolve (it lists the valid names,
/// or the candidates of an ambiguous one).
/// Units: none (names only).

#include <string>
#include <string_view>
#include <vector>

#include "poincare/framework/leaf_system.h"
#include "poincare/framework/system.h"
#include "poincare/framework/system_names.h"

namespace poincare {

/// A leaf of a root system and its position in System::GetLeafSystems() order (the order of
/// the root context's leaf contexts and of its continuous state).
struct LeafLocator {
  const LeafSystem* leaf = nullptr;
  int leaf_index = -1;
  std::string path;  ///< The path relative to the root ("hopper1"; "" for a leaf root).
};

/// One element of a numeric parameter of a leaf.
struct ParameterLocator {
  LeafLocator leaf;
  int parameter_index = -1;  ///< LeafSystem::GetNumericParameterIndex().
  int element = 0;           ///< The element of the parameter vector.
  std::string name;          ///< "hopper1/omega" (with "[k]" when the vector has size > 1).
};

/// One element of the root context's continuous state.
struct ContinuousStateLocator {
  LeafLocator leaf;
  int element = -1;     ///< Index within the leaf's continuous state.
  int root_index = -1;  ///< Index within Context::CopyContinuousStateVector() of the root.
  std::string name;     ///< "hopper1/x" (the element's name, or "hopper1/x3" by index).
};

/// All leaves of `root`, with their relative paths.
std::vector<LeafLocator> GetLeaves(const System& root);

/// Finds the leaf `path` names.
/// @throws std::exception if no leaf or several match; the message lists them.
LeafLocator FindLeaf(const System& root, std::string_view path);

/// Finds a numeric parameter by "leaf_path/parameter" or "leaf_path/parameter[k]" (element k
/// of a vector parameter; without "[k]" the parameter must have size 1), the part before "[k]"
/// resolved as the file comment says.
/// @throws std::exception if the parameter does not resolve (the message lists the
///         parameters) or the element does not exist.
ParameterLocator FindNumericParameter(const System& root, std::string_view name);

/// Names of every numeric parameter element of `root`, as FindNumericParameter() accepts
/// them.
std::vector<std::string> GetNumericParameterNames(const System& root);

/// Finds a continuous-state element by "leaf_path/element_name", resolved as the file comment
/// says; "leaf_path/x<k>" names element k by index (the name of an element declared without
/// one, and accepted for a named one too).
/// @throws std::exception if it does not resolve; the message lists the valid names.
ContinuousStateLocator FindContinuousState(const System& root, std::string_view name);

/// Names of every continuous-state element of `root`, in root order.
std::vector<std::string> GetContinuousStateNames(const System& root);

}  // namespace poincare
