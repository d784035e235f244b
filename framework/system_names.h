#pragma once
/// @file
/// Names inside a system: how they are joined, and the one rule by which a name a user gives
/// (a guard, a state element, a parameter, a leaf) is resolved. The Simulator, the analysis
/// tools (system_paths.h, sections, sweeps) and poincare::testing all resolve names here, so a
/// name that works in one works in all, and a name that does not gets the same message.
///
/// Joining. Names are joined with '/' (which a system's name cannot contain): a system's path
/// is its ancestors' names and its own ("coupled_hoppers/hopper1", System::GetPathName()), an
/// item's full name is its leaf's path and the item's name ("coupled_hoppers/hopper1/omega").
///
/// Resolving. Items are resolved within a root (the system simulated or analysed); each item
/// has a full name. A name matches an item if it is
///  1. its full name ("coupled_hoppers/hopper1/omega"), or
///  2. its name relative to the root: the full name without the root's path and the '/' after
///     it ("hopper1/omega"; for a leaf root, "omega"), or
///  3. a suffix of the full name that starts right after a '/' ("omega" matches ".../omega";
///     "mega" does not, and "c" does not match "a/bc").
/// A match by 1 or 2 wins over matches by 3; a name that matches no item by 1 or 2 and several
/// by 3 is ambiguous; a name that matches nothing (the empty name matches only an item whose
/// relative name is empty, a leaf root itself) is not found. Both failures are errors that
/// list the names: the candidates, or every item there is.
///
/// Costs: O(number of items x name length). Units: none.

#include <string>
#include <string_view>
#include <vector>

namespace poincare {

class LeafSystem;

/// `path` and `name` joined by '/' ("hopper1" and "omega": "hopper1/omega"); `name` alone if
/// `path` is empty (an item of a leaf root, named relative to it).
std::string JoinSystemPath(std::string_view path, std::string_view name);

/// `full_name` relative to the root whose path is `root_path` ("hopper1/omega" for
/// "coupled_hoppers/hopper1/omega" in "coupled_hoppers"): without the root's path and the '/'
/// after it; "" for the root itself; `full_name` unchanged if it is not inside the root.
std::string GetRelativeName(std::string_view full_name, std::string_view root_path);

/// True if `name` names the item `full_name` by rule 1 or 3 of the file comment (its full name,
/// or a suffix of it after a '/'), for filters that keep every item a name matches.
bool MatchesSystemName(std::string_view full_name, std::string_view name);

/// The name of element `i` of `leaf`'s continuous state: its declared name, or "x<i>" for a
/// state declared without names.
std::string ContinuousStateElementName(const LeafSystem& leaf, int i);

/// The names quoted and joined for messages: "'a', 'b', 'c'", or "(none)".
std::string QuoteNames(const std::vector<std::string>& names);

/// The outcome of resolving a name among items (see the file comment).
struct NameLookup {
  /// The item the name resolves to, or -1.
  int index = -1;
  /// When the name is ambiguous, the items it matches (two or more); empty otherwise.
  std::vector<int> candidates;
  bool found() const { return index >= 0; }
  bool ambiguous() const { return candidates.size() > 1; }
  /// The name matches at least one item (it is found or ambiguous).
  bool matches_any() const { return found() || ambiguous(); }
};

/// Where and what a name is resolved for the messages: "<function>: system '<root path>' has
/// no <kind> named ...".
struct NameScope {
  std::string_view function;   ///< The function resolving it, "Simulator::StopAtGuard()".
  std::string_view root_path;  ///< The root's path, System::GetPathName().
  std::string_view kind;       ///< "guard", "numeric parameter", "continuous-state element", ...
};

/// Resolves `name` among the items whose full names are `full_names`, within a root whose
/// path is `root_path`. Does not throw.
NameLookup LookUpSystemName(const std::vector<std::string>& full_names,
                            std::string_view root_path, std::string_view name);

/// The message for a lookup that failed (not found, or ambiguous):
///   "<function>: system '<root>' has no <kind> named '<name>'; its <kind>s are 'a', 'b'. Give
///    the full name '<system path>/<name>' or a suffix of it after a '/'."
///   "<function>: the <kind> name '<name>' is ambiguous in system '<root>': it matches 'a',
///    'b'; give more of the system path."
/// For callers that report a failure as a value (a status, a summary) instead of throwing.
std::string DescribeFailedLookup(const NameLookup& lookup,
                                 const std::vector<std::string>& full_names,
                                 const NameScope& scope, std::string_view name);

/// The index of the item `name` resolves to among `full_names` within `scope`.
/// @throws std::logic_error with DescribeFailedLookup()'s message if it is not found or is
///         ambiguous.
int ResolveSystemName(const std::vector<std::string>& full_names, const NameScope& scope,
                      std::string_view name);

}  // namespace poincare
