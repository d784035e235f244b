#include "poincare/cli/parameters.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include "poincare/analysis/json.h"
#include "poincare/cli/arguments.h"

namespace poincare::cli {

const ParameterSpec* FindSpec(const DiagramEntry& entry, const std::string& name) {
  for (const ParameterSpec& s : entry.parameters)
    if (s.name == name) return &s;
  return nullptr;
}

std::string ParameterNames(const DiagramEntry& entry) {
  std::string out;
  for (const ParameterSpec& s : entry.parameters) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

std::string OptionName(const std::string& option, const std::string& text, const char* form) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError{option + " " + text + ": expected " + form};
  return text.substr(0, eq);
}

namespace {

const ParameterSpec& SpecOrThrow(const DiagramEntry& entry, const std::string& name,
                                 const std::string& where) {
  const ParameterSpec* spec = FindSpec(entry, name);
  if (spec == nullptr)
    throw UsageError{where + "diagram '" + entry.name + "' has no parameter '" + name +
                     "'; its parameters are " + ParameterNames(entry)};
  return *spec;
}

// Records that `name` is given by `origin`; a second time is a usage error.
void Record(GivenValues* given, const std::string& name, const std::string& origin) {
  const auto it = given->origin.find(name);
  if (it == given->origin.end()) {
    given->origin[name] = origin;
    return;
  }
  if (it->second.rfind("--set ", 0) == 0 && origin.rfind("--set ", 0) == 0)
    throw UsageError{"--set " + name + " is given twice (" + it->second.substr(6) + " and " +
                     origin.substr(6) + "); give it once"};
  throw UsageError{name + " is given twice (in " + it->second + " and with " + origin +
                   "); give it once"};
}

// The parameter file's JSON. nlohmann's messages start with an identifier in brackets
// ("[json.exception.parse_error.101] parse error at line 2, column 5: ..."), left out here.
Json ReadParameterFile(const std::string& path) {
  const std::string where = "--params " + path + ": ";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw UsageError{where + "is a folder, not a file"};
  std::ifstream in(path);
  if (!in) throw UsageError{where + "cannot read it (" + std::strerror(errno) + ")"};
  // A key given twice in one object is refused (JSON parsers keep one of them silently), as a
  // --set given twice is.
  std::vector<std::set<std::string>> keys;
  const Json::parser_callback_t refuse_duplicates = [&](int, Json::parse_event_t event,
                                                        Json& parsed) {
    if (event == Json::parse_event_t::object_start) keys.emplace_back();
    if (event == Json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == Json::parse_event_t::key && !keys.empty() &&
        !keys.back().insert(parsed.get<std::string>()).second)
      throw UsageError{where + "the key '" + parsed.get<std::string>() + "' is given twice; "
                       "give each parameter once"};
    return true;
  };
  try {
    return Json::parse(in, refuse_duplicates);
  } catch (const Json::exception& e) {
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos)
      what = what.substr(bracket + 2);
    throw UsageError{where + "not valid JSON: " + what};
  }
}

// The value of `spec` in a parameter file: a number, or a choice's name.
double FileValue(const ParameterSpec& spec, const Json& value, const std::string& where) {
  if (!spec.choices.empty()) {
    const int choice = value.is_string() ? spec.FindChoice(value.get<std::string>()) : -1;
    if (choice < 0)
      throw UsageError{where + spec.name + " must be one of " + spec.ListChoices() + " (a " +
                       "string), not " + DumpJson(value)};
    return static_cast<double>(choice);
  }
  if (!value.is_number())
    throw UsageError{where + spec.name + " must be a number, not " +
                     (value.is_string() ? "the string " : "") + DumpJson(value)};
  return value.get<double>();
}

}  // namespace

GivenValues ParseParameterValues(const DiagramEntry& entry, const std::vector<std::string>& sets,
                                 const std::string& params_file) {
  GivenValues given;
  for (const ParameterSpec& s : entry.parameters) given.values[s.name] = s.default_value;
  if (!params_file.empty()) {
    const Json file = ReadParameterFile(params_file);
    const std::string where = "--params " + params_file + ": ";
    if (!file.is_object())
      throw UsageError{where + "expected an object of parameter names to values, like "
                       "{\"kb\": -1.5}; it is " + std::string(file.is_null() ? "null" : "an ") +
                       (file.is_null() ? "" : file.type_name())};
    for (const auto& [name, value] : file.items()) {
      const ParameterSpec& spec = SpecOrThrow(entry, name, where);
      Record(&given, name, "--params " + params_file);
      const double number = FileValue(spec, value, where);
      const std::string why = spec.Check(number);
      if (!why.empty()) throw UsageError{where + name + " " + why};
      given.values[name] = number;
    }
  }
  for (const std::string& set : sets) {
    const std::string name = OptionName("--set", set, "NAME=VALUE");
    const ParameterSpec& spec = SpecOrThrow(entry, name, "");
    Record(&given, name, "--set " + set);
    const std::string text = set.substr(name.size() + 1);
    if (!spec.choices.empty() && spec.FindChoice(text) < 0)
      throw UsageError{"--set " + set + ": " + name + " must be one of " + spec.ListChoices()};
    const double value = spec.choices.empty() ? ParseNumber(text, "--set " + set)
                                              : static_cast<double>(spec.FindChoice(text));
    const std::string why = spec.Check(value);
    if (!why.empty()) throw UsageError{"--set " + set + ": " + name + " " + why};
    given.values[name] = value;
  }
  return given;
}

}  // namespace poincare::cli
