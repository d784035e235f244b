#pragma once
/// @file
/// What a simulation records: the events (EventLog) and sampled signals (SignalLog),
/// in memory and as CSV. Both survive a run that stops early.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace poincare {

/// One event: a guard that fired (or a witness that was crossed).
struct EventRecord {
  double time_sec{};           ///< The isolated crossing time t* [s].
  std::string guard_name;      ///< The guard's own name ("bottom").
  std::string system_path;     ///< Its system's path ("diagram/hopper1"); empty for witnesses.
  Eigen::VectorXd state_before;  ///< Continuous state of the whole system at t*, before reset.
  Eigen::VectorXd state_after;   ///< ... and after the reset (equal for a witness).
  /// The width [s] of the final bracket of this guard's own crossing: the crossing of the
  /// integrated trajectory (the dense output) is within it before time_sec; the error of
  /// the trajectory itself (integration, and the rounding of t, carried through resets) is
  /// not included. At most the event time tolerance, unless t is so large that doubles
  /// near it are spaced more widely.
  double isolation_width_sec{};
};

/// The list of events of a run, in order.
class EventLog {
 public:
  const std::vector<EventRecord>& records() const { return records_; }
  int size() const { return static_cast<int>(records_.size()); }
  const EventRecord& operator[](int i) const { return records_.at(i); }
  void Add(EventRecord record) { records_.push_back(std::move(record)); }
  /// The last record, for the simulator to complete (a reset withheld at a stop and
  /// applied on resume). The log must not be empty.
  EventRecord& mutable_last() { return records_.back(); }
  void Clear() { records_.clear(); }
  /// Events of the guards `guard` names (its full name "system_path/guard", or a suffix of it
  /// after a '/', such as the guard's own name: MatchesSystemName(), system_names.h).
  std::vector<EventRecord> Filter(const std::string& guard) const;
  /// Writes "time_sec,system,guard,before_0..,after_0.." with a header line, through an
  /// OutputFile (a failed write leaves no partial file under `path`).
  /// @throws std::exception if the file cannot be written completely (the message says why).
  void WriteCsv(const std::string& path) const;

 private:
  std::vector<EventRecord> records_;
};

/// Samples of named signals against time.
class SignalLog {
 public:
  SignalLog() = default;
  explicit SignalLog(std::vector<std::string> column_names) : names_(std::move(column_names)) {}
  const std::vector<std::string>& column_names() const { return names_; }
  int num_samples() const { return static_cast<int>(times_.size()); }
  const std::vector<double>& times() const { return times_; }
  const Eigen::VectorXd& sample(int i) const { return values_.at(i); }
  /// The column `name` as a vector over samples. @throws std::exception if unknown.
  Eigen::VectorXd Column(const std::string& name) const;
  void Add(double time_sec, const Eigen::VectorXd& value);
  void Clear() {
    times_.clear();
    values_.clear();
  }
  /// Writes "time_sec,<names>" then one row per sample, through an OutputFile (a failed
  /// write leaves no partial file under `path`).
  /// @throws std::exception if the file cannot be written completely (the message says why).
  void WriteCsv(const std::string& path) const;

 private:
  std::vector<std::string> names_;
  std::vector<double> times_;
  std::vector<Eigen::VectorXd> values_;
};

}  // namespace poincare
