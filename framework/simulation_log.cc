#include "poincare/framework/simulation_log.h"

#include "poincare/framework/error.h"
#include "poincare/framework/output_file.h"
#include "poincare/framework/system_names.h"

namespace poincare {

std::vector<EventRecord> EventLog::Filter(const std::string& guard) const {
  std::vector<EventRecord> result;
  for (const auto& r : records_)
    if (MatchesSystemName(JoinSystemPath(r.system_path, r.guard_name), guard)) result.push_back(r);
  return result;
}

void EventLog::WriteCsv(const std::string& path) const {
  OutputFile file(path, "EventLog::WriteCsv()");
  std::ostream& out = file.stream();
  const int n = records_.empty() ? 0 : static_cast<int>(records_[0].state_before.size());
  out << "time_sec,system,guard";
  for (int i = 0; i < n; ++i) out << ",before_" << i;
  for (int i = 0; i < n; ++i) out << ",after_" << i;
  out << '\n';
  for (const auto& r : records_) {
    out << r.time_sec << ',' << r.system_path << ',' << r.guard_name;
    for (int i = 0; i < r.state_before.size(); ++i) out << ',' << r.state_before[i];
    for (int i = 0; i < r.state_after.size(); ++i) out << ',' << r.state_after[i];
    out << '\n';
  }
  file.Commit();
}

Eigen::VectorXd SignalLog::Column(const std::string& name) const {
  for (int c = 0; c < static_cast<int>(names_.size()); ++c) {
    if (names_[c] != name) continue;
    Eigen::VectorXd column(num_samples());
    for (int i = 0; i < num_samples(); ++i) column[i] = values_[i][c];
    return column;
  }
  internal::ThrowLogicError(internal::StrCat("SignalLog::Column(): no column named '", name,
                                             "'; the columns are ", QuoteNames(names_), "."));
}

void SignalLog::Add(double time_sec, const Eigen::VectorXd& value) {
  POINCARE_THROW_UNLESS(names_.empty() || value.size() == static_cast<int>(names_.size()),
                        "SignalLog::Add(): the log has ", names_.size(),
                        " columns but the sample has ", value.size(), " values.");
  times_.push_back(time_sec);
  values_.push_back(value);
}

void SignalLog::WriteCsv(const std::string& path) const {
  OutputFile file(path, "SignalLog::WriteCsv()");
  std::ostream& out = file.stream();
  out << "time_sec";
  for (const auto& n : names_) out << ',' << n;
  out << '\n';
  for (int i = 0; i < num_samples(); ++i) {
    out << times_[i];
    for (int c = 0; c < values_[i].size(); ++c) out << ',' << values_[i][c];
    out << '\n';
  }
  file.Commit();
}

}  // namespace poincare
