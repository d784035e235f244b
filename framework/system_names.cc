#include "poincare/framework/system_names.h"

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {
namespace {

// `full` without the root's path and the '/' after it; "" for the root itself; `full` itself
// for a name outside the root (a witness's).
std::string_view RelativeName(std::string_view full, std::string_view root_path) {
  if (full == root_path) return {};
  if (full.size() > root_path.size() && full.substr(0, root_path.size()) == root_path &&
      full[root_path.size()] == '/')
    return full.substr(root_path.size() + 1);
  return full;
}

// Rule 3: `name` is a non-empty suffix of `full` that starts right after a '/'.
bool IsSegmentSuffix(std::string_view full, std::string_view name) {
  return !name.empty() && full.size() > name.size() &&
         full.substr(full.size() - name.size()) == name &&
         full[full.size() - name.size() - 1] == '/';
}

}  // namespace

std::string JoinSystemPath(std::string_view path, std::string_view name) {
  std::string out;
  out.reserve(path.size() + 1 + name.size());
  out += path;
  if (!path.empty()) out += '/';
  out += name;
  return out;
}

std::string GetRelativeName(std::string_view full_name, std::string_view root_path) {
  return std::string(RelativeName(full_name, root_path));
}

bool MatchesSystemName(std::string_view full_name, std::string_view name) {
  return full_name == name || IsSegmentSuffix(full_name, name);
}

std::string ContinuousStateElementName(const LeafSystem& leaf, int i) {
  const std::vector<std::string>& names = leaf.continuous_state_names();
  const bool named = i < static_cast<int>(names.size()) && !names[i].empty();
  return named ? names[i] : internal::StrCat("x", i);
}

std::string QuoteNames(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out;
}

NameLookup LookUpSystemName(const std::vector<std::string>& full_names,
                            std::string_view root_path, std::string_view name) {
  NameLookup lookup;
  std::vector<int> suffix_matches;
  for (int k = 0; k < static_cast<int>(full_names.size()); ++k) {
    const std::string& full = full_names[k];
    if (full == name || RelativeName(full, root_path) == name) {
      lookup.index = k;
      return lookup;
    }
    if (IsSegmentSuffix(full, name)) suffix_matches.push_back(k);
  }
  if (suffix_matches.size() == 1) {
    lookup.index = suffix_matches[0];
  } else if (suffix_matches.size() > 1) {
    lookup.candidates = std::move(suffix_matches);
  }
  return lookup;
}

std::string DescribeFailedLookup(const NameLookup& lookup,
                                 const std::vector<std::string>& full_names,
                                 const NameScope& scope, std::string_view name) {
  if (lookup.ambiguous()) {
    std::vector<std::string> matching;
    for (int k : lookup.candidates) matching.push_back(full_names[k]);
    return internal::StrCat(scope.function, ": the ", scope.kind, " name '", name,
                            "' is ambiguous in system '", scope.root_path, "': it matches ",
                            QuoteNames(matching), "; give more of the system path.");
  }
  return internal::StrCat(scope.function, ": system '", scope.root_path, "' has no ", scope.kind,
                          " named '", name, "'; its ", scope.kind, "s are ",
                          QuoteNames(full_names),
                          ". Give the full name '<system path>/<name>' or a suffix of it after "
                          "a '/'.");
}

int ResolveSystemName(const std::vector<std::string>& full_names, const NameScope& scope,
                      std::string_view name) {
  const NameLookup lookup = LookUpSystemName(full_names, scope.root_path, name);
  if (!lookup.found())
    internal::ThrowLogicError(DescribeFailedLookup(lookup, full_names, scope, name));
  return lookup.index;
}

}  // namespace poincare
