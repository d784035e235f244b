#include "poincare/cli/registry.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "poincare/framework/error.h"

namespace poincare::cli {

std::string ParameterSpec::Check(double value) const {
  if (!choices.empty()) {
    if (value == std::floor(value) && value >= 0 && value < static_cast<double>(choices.size()))
      return "";
    return "must be one of " + ListChoices();
  }
  if (!std::isfinite(value)) return std::isnan(value) ? "must be a number" : "must be finite";
  std::ostringstream out;
  out.precision(12);
  if (min_open ? !(value > min) : !(value >= min)) {
    out << "must be " << (min_open ? "> " : ">= ") << min;
    return out.str();
  }
  if (max_open ? !(value < max) : !(value <= max)) {
    out << "must be " << (max_open ? "< " : "<= ") << max;
    return out.str();
  }
  if (integer && value != std::floor(value)) return "must be a whole number";
  return "";
}

std::string ParameterSpec::FormatRange() const {
  if (!choices.empty()) return "";
  const bool low = std::isfinite(min), high = std::isfinite(max);
  std::ostringstream out;
  out.precision(6);
  if (low && high) {
    out << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
  } else if (low) {
    out << (min_open ? "> " : ">= ") << min;
  } else if (high) {
    out << (max_open ? "< " : "<= ") << max;
  }
  if (integer) out << (low || high ? ", " : "") << "whole";
  return out.str();
}

int ParameterSpec::FindChoice(const std::string& text) const {
  const auto it = std::find(choices.begin(), choices.end(), text);
  return it == choices.end() ? -1 : static_cast<int>(it - choices.begin());
}

std::string ParameterSpec::ListChoices() const {
  std::string out;
  for (const std::string& c : choices) out += (out.empty() ? "" : ", ") + c;
  return out;
}

std::string ParameterSpec::FormatValue(double value) const {
  if (!choices.empty() && Check(value).empty()) return choices[static_cast<size_t>(value)];
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

namespace {

// The entry of `items` named `name`, or null.
template <typename Entry>
const Entry* FindByName(const std::vector<Entry>& items, std::string_view name) {
  for (const Entry& e : items)
    if (e.name == name) return &e;
  return nullptr;
}

// Adds `entry` to `items` after checking its name and its function (`has_function`);
// `function` and `kind` name them in the messages ("Register", "diagram", "make").
template <typename Entry>
void AddEntry(std::vector<Entry>* items, Entry entry, bool has_function, const char* function,
              const char* kind, const char* function_name) {
  POINCARE_THROW_UNLESS(!entry.name.empty(), "DiagramRegistry::", function,
                        "(): the name is empty.");
  POINCARE_THROW_UNLESS(FindByName(*items, entry.name) == nullptr, "DiagramRegistry::", function,
                        "(): a ", kind, " '", entry.name, "' is registered already.");
  POINCARE_THROW_UNLESS(has_function, "DiagramRegistry::", function, "(): ", kind, " '",
                        entry.name, "' has no ", function_name, " function.");
  items->push_back(std::move(entry));
}

// The names of `items`, comma-separated.
template <typename Entry>
std::string JoinNames(const std::vector<Entry>& items) {
  std::string out;
  for (const Entry& e : items) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

}  // namespace

void DiagramRegistry::Register(DiagramEntry entry) {
  const bool has_make = static_cast<bool>(entry.make);
  AddEntry(&entries_, std::move(entry), has_make, "Register", "diagram", "make");
}

void DiagramRegistry::RegisterGait(GaitEntry entry) {
  const bool has_run = static_cast<bool>(entry.run);
  AddEntry(&gaits_, std::move(entry), has_run, "RegisterGait", "gait", "run");
}

const DiagramEntry* DiagramRegistry::Find(std::string_view name) const {
  return FindByName(entries_, name);
}

const GaitEntry* DiagramRegistry::FindGait(std::string_view name) const {
  return FindByName(gaits_, name);
}

std::string DiagramRegistry::ListNames() const { return JoinNames(entries_); }

std::string DiagramRegistry::ListGaitNames() const {
  return gaits_.empty() ? "none" : JoinNames(gaits_);
}

}  // namespace poincare::cli
