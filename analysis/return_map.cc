#include "poincare/analysis/return_map.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>

#include "poincare/analysis/system_paths.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/systems/hybrid_system.h"

namespace poincare {

const char* to_string(ReturnMapStatus status) {
  switch (status) {
    case ReturnMapStatus::kReturned:
      return "returned";
    case ReturnMapStatus::kNoReturn:
      return "no return";
    case ReturnMapStatus::kSimulationFailed:
      return "simulation failed";
    case ReturnMapStatus::kInvalidPoint:
      return "invalid point";
  }
  return "unknown";
}

bool ReturnMapOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = std::move(message);
    return false;
  };
  if (crossings < 1)
    return fail(internal::StrCat("ReturnMapOptions::crossings must be >= 1; it is ", crossings,
                                 "."));
  if (!(max_return_time_sec > 0.0) || !std::isfinite(max_return_time_sec))
    return fail(internal::StrCat("ReturnMapOptions::max_return_time_sec must be > 0 and "
                                 "finite; it is ", max_return_time_sec, "."));
  if (!(min_return_time_sec >= 0.0) || !(min_return_time_sec < max_return_time_sec))
    return fail(internal::StrCat("ReturnMapOptions::min_return_time_sec must be in [0, "
                                 "max_return_time_sec); it is ", min_return_time_sec, "."));
  std::string simulator_why;
  if (!simulator.IsValid(&simulator_why)) return fail("ReturnMapOptions::simulator: " + simulator_why);
  return true;
}

namespace {
ReturnMapOptions CheckedOptions(ReturnMapOptions options) {
  std::string why;
  POINCARE_THROW_UNLESS(options.IsValid(&why), "ReturnMap::ReturnMap(): ", why);
  options.simulator.record_events = true;
  return options;
}

std::string RecordName(const EventRecord& record) {
  return JoinSystemPath(record.system_path, record.guard_name);
}
}  // namespace

ReturnMap::ReturnMap(const System& system, PoincareSection section, ReturnMapOptions options)
    : ReturnMap(system, section, section, std::move(options)) {}

ReturnMap::ReturnMap(const System& system, PoincareSection from, PoincareSection to,
                     ReturnMapOptions options)
    : system_(&system),
      from_(system, std::move(from)),
      to_(system, std::move(to)),
      options_(CheckedOptions(std::move(options))) {}

ReturnMapResult ReturnMap::Calc(const Context& template_context,
                                const Eigen::Ref<const Eigen::VectorXd>& point) const {
  std::unique_ptr<Context> start;
  try {
    start = from_.MakeContext(template_context, point);
  } catch (const std::logic_error&) {
    internal::RethrowWithContext("ReturnMap::Calc()");
  } catch (const std::exception& e) {
    ReturnMapResult result;
    result.status = ReturnMapStatus::kInvalidPoint;
    result.message = e.what();
    return result;
  }
  return Run(*start, -1.0, nullptr);
}

ReturnMapResult ReturnMap::CalcFromContext(const Context& start,
                                           ReturnMapObserver* observer) const {
  return Run(start, -1.0, observer);
}

ReturnMapResult ReturnMap::CalcFixedTime(const Context& start, double duration_sec,
                                         ReturnMapObserver* observer) const {
  POINCARE_THROW_UNLESS(duration_sec >= 0.0 && std::isfinite(duration_sec),
                        "ReturnMap::CalcFixedTime(): the duration must be >= 0 and finite; it "
                        "is ", duration_sec, ".");
  return Run(start, duration_sec, observer);
}

ReturnMapResult ReturnMap::Run(const Context& start, double fixed_duration_sec,
                               ReturnMapObserver* observer) const {
  ReturnMapResult result;
  try {
    system_->ValidateContext(start, "ReturnMap::Calc()");
    Simulator simulator(*system_, start.Clone(), options_.simulator);
    const double t0 = start.get_time();
    long long events_seen = 0;
    int log_seen = 0;
    std::unique_ptr<Context> segment_start;
    if (observer != nullptr) {
      segment_start = start.Clone();
      simulator.set_stop_predicate([&simulator, &events_seen](const Context&) {
        return simulator.get_statistics().events > events_seen;
      });
    }
    auto take_new_events = [&]() {
      std::vector<EventRecord> out;
      const EventLog& log = simulator.get_event_log();
      for (int i = log_seen; i < log.size(); ++i) out.push_back(log[i]);
      log_seen = log.size();
      events_seen = simulator.get_statistics().events;
      return out;
    };
    result.start_time_sec = t0;
    auto finish = [&](ReturnMapStatus status, std::string message) {
      result.status = status;
      result.message = std::move(message);
      result.simulator_status = simulator.get_last_status();
      result.events = simulator.get_event_log();
      const Simulator::Statistics stats = simulator.get_statistics();
      result.num_steps = stats.steps;
      result.num_derivative_evaluations = stats.derivative_evaluations;
      result.num_discrete_updates = stats.discrete_updates;
      if (status == ReturnMapStatus::kReturned) {
        result.point = to_.CalcCoordinates(simulator.get_context());
        result.context = simulator.get_context().Clone();
      }
    };

    const PoincareSection& to = to_.get_section();
    const bool timed = fixed_duration_sec >= 0.0 || to.kind() == PoincareSection::Kind::kDiscreteUpdate;
    if (timed) {
      double t_end = 0.0;
      if (fixed_duration_sec >= 0.0) {
        t_end = t0 + fixed_duration_sec;
        result.return_time_sec = fixed_duration_sec;
      } else {
        // The simulator applies an update due at the start time first; k updates are done by
        // the middle of the interval after the k-th.
        const double p = to_.update_period_sec(), offset = to_.update_offset_sec();
        const long long k0 =
            t0 <= offset ? 0 : static_cast<long long>(std::ceil((t0 - offset) / p - 1e-12));
        t_end = offset + (k0 + options_.crossings - 1) * p + 0.5 * p;
        result.return_time_sec = options_.crossings * p;
        for (int k = 1; k <= options_.crossings; ++k) result.crossing_times_sec.push_back(k * p);
      }
      for (;;) {
        const SimulatorStatus status = simulator.AdvanceTo(t_end);
        const std::vector<EventRecord> events = take_new_events();
        if (observer != nullptr && !events.empty()) {
          observer->OnEvents(*segment_start, simulator.get_context(), events, -1);
          segment_start = simulator.get_context().Clone();
        }
        if (status.reason() == SimulatorStatus::Reason::kPredicateSatisfied) continue;
        if (status.reason() == SimulatorStatus::Reason::kReachedEndTime) {
          if (observer != nullptr) observer->OnEndTime(*segment_start, simulator.get_context());
          finish(ReturnMapStatus::kReturned,
                 internal::StrCat("ReturnMap: returned after ", FormatNumber(result.return_time_sec),
                                  " s."));
        } else {
          finish(ReturnMapStatus::kSimulationFailed, status.FormatMessage());
        }
        return result;
      }
    }

    std::string stop_name = to.name();
    if (to.kind() == PoincareSection::Kind::kFunction)
      simulator.AddWitness(to.name(), to.direction(), to.function());
    const int slot = simulator.FindGuardSlot(stop_name);
    POINCARE_DEMAND(slot >= 0);
    const std::string slot_name = simulator.GetGuardNames()[slot];
    const bool apply_reset = to.kind() != PoincareSection::Kind::kGuard || to.apply_reset();
    const double t_max = t0 + options_.max_return_time_sec;
    int counted = 0;
    simulator.StopAtGuard(stop_name, 1, apply_reset);
    for (;;) {
      const SimulatorStatus status = simulator.AdvanceTo(t_max);
      const std::vector<EventRecord> events = take_new_events();
      const bool hit = status.reason() == SimulatorStatus::Reason::kReachedGuard;
      const double t = simulator.get_context().get_time();
      const bool counts = hit && t - t0 >= options_.min_return_time_sec;
      const bool final = counts && counted + 1 == options_.crossings;
      if (observer != nullptr && !events.empty()) {
        int final_record = -1;
        if (final)
          for (int i = 0; i < static_cast<int>(events.size()); ++i)
            if (RecordName(events[i]) == slot_name) final_record = i;
        observer->OnEvents(*segment_start, simulator.get_context(), events, final_record);
      }
      if (hit) {
        if (counts) {
          ++counted;
          result.crossing_times_sec.push_back(t - t0);
        }
        if (final) {
          result.return_time_sec = t - t0;
          finish(ReturnMapStatus::kReturned,
                 internal::StrCat("ReturnMap: returned to ", to.GetDescription(), " after ",
                                  FormatNumber(t - t0), " s."));
          return result;
        }
        if (!apply_reset) {
          // Stopped before this guard's reset at a crossing that does not end the run: apply
          // it now, as the simulator would have.
          std::vector<const LeafSystem*> leaves;
          system_->GetLeafSystems(&leaves);
          for (int k = 0; k < static_cast<int>(leaves.size()); ++k)
            for (int g = 0; g < leaves[k]->num_guards(); ++g)
              if (JoinSystemPath(leaves[k]->GetPathName(), leaves[k]->get_guard(g).get_name()) ==
                  slot_name)
                leaves[k]->get_guard(g).ApplyReset(
                    &simulator.get_mutable_context().GetMutableLeafContext(k));
        }
        simulator.StopAtGuard(stop_name, 1, apply_reset);
        if (observer != nullptr) segment_start = simulator.get_context().Clone();
        continue;
      }
      if (status.reason() == SimulatorStatus::Reason::kPredicateSatisfied) {
        segment_start = simulator.get_context().Clone();
        continue;
      }
      if (status.reason() == SimulatorStatus::Reason::kReachedEndTime) {
        finish(ReturnMapStatus::kNoReturn,
               internal::StrCat("ReturnMap: no return: ", to.GetDescription(), " was crossed ",
                                counted, " of ", options_.crossings, " times in the ",
                                FormatNumber(options_.max_return_time_sec),
                                " s after the start (ReturnMapOptions::max_return_time_sec)",
                                counted == 0 ? "; the orbit may not reach the section" : "",
                                "."));
      } else {
        finish(ReturnMapStatus::kSimulationFailed,
               "ReturnMap: the simulation failed before the return: " + status.FormatMessage());
      }
      return result;
    }
  } catch (const std::logic_error&) {
    // A mistake (a context of another system, a model that resizes a vector): not an outcome.
    internal::RethrowWithContext("ReturnMap");
  } catch (const std::exception& e) {
    result.status = ReturnMapStatus::kSimulationFailed;
    result.message = std::string("ReturnMap: the simulation threw: ") + e.what();
    result.point.resize(0);
    result.context.reset();
    return result;
  }
}

EventSequence GetEventSequence(const System& system, const ReturnMapResult& result) {
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  auto has_reset = [&leaves](const EventRecord& record) {
    if (record.system_path.empty()) return false;  // a section function
    for (const LeafSystem* leaf : leaves)
      if (leaf->GetPathName() == record.system_path && leaf->HasGuard(record.guard_name))
        return leaf->GetGuard(record.guard_name).has_reset();
    return true;
  };
  EventSequence out;
  for (const EventRecord& record : result.events.records()) {
    if (!has_reset(record)) continue;
    out.names.push_back(RecordName(record));
    out.times_sec.push_back(record.time_sec - result.start_time_sec);
  }
  out.num_discrete_updates = result.num_discrete_updates;
  return out;
}

std::string DescribeEventSequenceDifference(const EventSequence& nominal,
                                            const EventSequence& perturbed) {
  const size_t n = nominal.names.size(), p = perturbed.names.size();
  auto event = [](const EventSequence& s, size_t k) {
    return internal::StrCat("'", s.names[k], "' at t = ", FormatNumber(s.times_sec[k]),
                            " s after the start");
  };
  for (size_t k = 0; k < std::min(n, p); ++k) {
    if (nominal.names[k] == perturbed.names[k]) continue;
    return internal::StrCat("event ", k + 1, " of the perturbed run is ", event(perturbed, k),
                            ", but event ", k + 1, " of the nominal run is ", event(nominal, k),
                            " (", n, " events in the nominal run, ", p, " in the perturbed one)");
  }
  if (p > n)
    return internal::StrCat("the perturbed run has ", p - n, " more event", p - n > 1 ? "s" : "",
                            " than the nominal run (", n, "), the first ", event(perturbed, n));
  if (n > p)
    return internal::StrCat("the perturbed run lacks ", n - p, " of the nominal run's ", n,
                            " events, the first ", event(nominal, p));
  if (nominal.num_discrete_updates != perturbed.num_discrete_updates)
    return internal::StrCat("the perturbed run has ", perturbed.num_discrete_updates,
                            " periodic discrete updates, the nominal run ",
                            nominal.num_discrete_updates);
  return "";
}

namespace {

// Compares state elements one by one and collects those that do not return.
class StateComparer {
 public:
  StateComparer(double tolerance, double elapsed_sec, std::set<std::string> ignored)
      : tolerance_(tolerance), elapsed_sec_(elapsed_sec), ignored_(std::move(ignored)) {}

  // True (and recorded as not compared) if `name` or its group is ignored.
  bool Ignored(const std::string& name) {
    for (const std::string& prefix : {name, name.substr(0, name.find('['))})
      if (ignored_.count(prefix) > 0) {
        used_.insert(prefix);
        check_.not_compared.push_back(name + " (ignored)");
        return true;
      }
    return false;
  }
  // Where the next elements are.
  void At(StateElementLocation location) { location_ = location; }
  // A real value; `difference` is end - start after any wrapping. `may_be_time_stamp`: it
  // also returns if it moved by the elapsed time.
  void Real(const std::string& name, double start, double end, double difference,
            bool may_be_time_stamp) {
    if (Ignored(name)) return;
    ++check_.num_compared;
    const double bound = tolerance_ * std::max(1.0, std::abs(start));
    if (std::abs(difference) <= bound) return;
    if (may_be_time_stamp && std::abs(difference - elapsed_sec_) <= bound) return;
    check_.mismatches.push_back({name, start, end, difference, bound, "", location_});
  }
  // A value that must be equal (a mode, an integer, a string).
  void Exact(const std::string& name, bool equal, double start, double end, std::string note) {
    if (Ignored(name)) return;
    ++check_.num_compared;
    if (equal) return;
    check_.mismatches.push_back({name, start, end, end - start, 0.0, std::move(note), location_});
  }
  void NotCompared(std::string what) { check_.not_compared.push_back(std::move(what)); }
  const std::set<std::string>& used() const { return used_; }
  StateReturnCheck& check() { return check_; }

 private:
  double tolerance_;
  double elapsed_sec_;
  std::set<std::string> ignored_;
  std::set<std::string> used_;
  StateReturnCheck check_;
  StateElementLocation location_;
};

// Abstract state `index` of a leaf: compared if its type is one the check knows.
void CompareAbstract(const std::string& name, const AbstractValue& a, const AbstractValue& b,
                     StateComparer* comparer) {
  if (a.type_info() != b.type_info()) {
    comparer->Exact(name, false, 0.0, 0.0,
                    "type " + a.type_name() + " became " + b.type_name());
    return;
  }
  const std::type_info& type = a.type_info();
  if (type == typeid(double)) {
    const double x = a.get_value<double>(), y = b.get_value<double>();
    comparer->Real(name, x, y, y - x, true);
  } else if (type == typeid(Eigen::VectorXd)) {
    const Eigen::VectorXd& x = a.get_value<Eigen::VectorXd>();
    const Eigen::VectorXd& y = b.get_value<Eigen::VectorXd>();
    if (x.size() != y.size()) {
      comparer->Exact(name, false, x.size(), y.size(), "its size changed");
      return;
    }
    for (int e = 0; e < x.size(); ++e)
      comparer->Real(internal::StrCat(name, "[", e, "]"), x[e], y[e], y[e] - x[e], true);
  } else if (type == typeid(bool)) {
    const bool x = a.get_value<bool>(), y = b.get_value<bool>();
    comparer->Exact(name, x == y, x, y, x == y ? "" : (x ? "true -> false" : "false -> true"));
  } else if (type == typeid(int)) {
    comparer->Exact(name, a.get_value<int>() == b.get_value<int>(), a.get_value<int>(),
                    b.get_value<int>(), "");
  } else if (type == typeid(long)) {
    comparer->Exact(name, a.get_value<long>() == b.get_value<long>(),
                    static_cast<double>(a.get_value<long>()),
                    static_cast<double>(b.get_value<long>()), "");
  } else if (type == typeid(std::string)) {
    const std::string& x = a.get_value<std::string>();
    const std::string& y = b.get_value<std::string>();
    comparer->Exact(name, x == y, 0.0, 0.0, "'" + x + "' -> '" + y + "'");
  } else {
    comparer->NotCompared(name + " (" + a.type_name() + ")");
  }
}

// The message of a check (see StateReturnCheck::message).
std::string DescribeStateCheck(const StateReturnCheck& out, double tolerance) {
  if (out.returned) {
    std::string message = internal::StrCat("all ", out.num_compared, " compared state elements return ",
                                   "(tolerance ", FormatNumber(tolerance), " x max(1, |value|))");
    if (!out.not_compared.empty()) message += "; not compared: " + QuoteNames(out.not_compared);
    return message;
  }
  std::string list;
  const size_t shown = std::min<size_t>(out.mismatches.size(), 6);
  for (size_t k = 0; k < shown; ++k) {
    const StateElementMismatch& m = out.mismatches[k];
    list += internal::StrCat(k > 0 ? ", " : "", "'", m.name, "' ",
                             m.note.empty() ? internal::StrCat(FormatNumber(m.start), " -> ",
                                                               FormatNumber(m.end), " (by ",
                                                               FormatNumber(m.difference), ")")
                                            : m.note);
  }
  if (out.mismatches.size() > shown)
    list += internal::StrCat(" and ", out.mismatches.size() - shown, " more");
  return internal::StrCat(
      out.mismatches.size(), " of ", out.num_compared,
      " state elements do not return after one period: ", list, " (tolerance ",
      FormatNumber(tolerance), " x max(1, |value|))");
}

}  // namespace

StateReturnCheck CheckStateReturn(const SectionChart& chart, const Context& start,
                                  const Context& end, double tolerance) {
  const System& system = chart.get_system();
  system.ValidateContext(start, "CheckStateReturn()");
  system.ValidateContext(end, "CheckStateReturn()");
  const std::vector<std::string>& ignored_list = chart.get_section().ignored_in_state_check();
  StateComparer comparer(tolerance, end.get_time() - start.get_time(),
                         std::set<std::string>(ignored_list.begin(), ignored_list.end()));
  std::vector<std::string> all_names;  // for the message on an unknown ignored name

  // The chart's coordinates: periodic continuous elements, and how discrete ones are read.
  const int nx = start.num_continuous_states();
  std::vector<double> xc_wrap(nx, 0.0);
  for (const SectionChart::Coordinate& c : chart.coordinates())
    if (c.kind == SectionCoordinateSpec::Kind::kContinuousState) xc_wrap[c.root_index] = c.wrap_period;
  auto wrap = [](double d, double period) {
    return period > 0.0 ? d - period * std::floor(d / period + 0.5) : d;
  };

  const std::vector<std::string> xc_names = GetContinuousStateNames(system);
  const Eigen::VectorXd xs = start.CopyContinuousStateVector();
  const Eigen::VectorXd xe = end.CopyContinuousStateVector();
  for (int i = 0; i < nx; ++i) {
    all_names.push_back(xc_names[i]);
    comparer.At({StateElementLocation::Kind::kContinuous, -1, -1, i});
    comparer.Real(xc_names[i], xs[i], xe[i], wrap(xe[i] - xs[i], xc_wrap[i]), false);
  }
  const double t0 = start.get_time(), t1 = end.get_time();
  for (const LeafLocator& leaf : GetLeaves(system)) {
    const LeafContext& a = start.get_leaf_context(leaf.leaf_index);
    const LeafContext& b = end.get_leaf_context(leaf.leaf_index);
    const auto* hybrid = dynamic_cast<const HybridSystem*>(leaf.leaf);
    for (int g = 0; g < a.num_discrete_state_groups(); ++g) {
      const Eigen::VectorXd& va = a.get_discrete_state(g);
      const Eigen::VectorXd& vb = b.get_discrete_state(g);
      comparer.At({StateElementLocation::Kind::kDiscrete, leaf.leaf_index, g, 0});
      if (hybrid != nullptr && g == hybrid->mode_state_group()) {
        const std::string name = JoinSystemPath(leaf.path, "mode");
        all_names.push_back(name);
        const int ma = static_cast<int>(va[0]), mb = static_cast<int>(vb[0]);
        auto mode_name = [hybrid](int mode) {
          return mode >= 0 && mode < hybrid->num_modes() ? "'" + hybrid->get_mode_name(mode) + "'"
                                                         : internal::StrCat(mode);
        };
        comparer.Exact(name, va[0] == vb[0], va[0], vb[0],
                       va[0] == vb[0] ? "" : mode_name(ma) + " -> " + mode_name(mb));
        continue;
      }
      all_names.push_back(JoinSystemPath(leaf.path, internal::StrCat("d", g)));
      for (int e = 0; e < va.size(); ++e) {
        const std::string name = JoinSystemPath(leaf.path, internal::StrCat("d", g, "[", e, "]"));
        comparer.At({StateElementLocation::Kind::kDiscrete, leaf.leaf_index, g, e});
        const SectionChart::Coordinate* coordinate = nullptr;
        for (const SectionChart::Coordinate& c : chart.coordinates())
          if (c.kind == SectionCoordinateSpec::Kind::kDiscreteState &&
              c.leaf_index == leaf.leaf_index && c.group == g && c.element == e)
            coordinate = &c;
        if (coordinate == nullptr) {
          comparer.Real(name, va[e], vb[e], vb[e] - va[e], true);
        } else if (coordinate->discrete_kind == DiscreteCoordinateKind::kTimeRelative) {
          comparer.Real(coordinate->name, va[e] - t0, vb[e] - t1,
                        wrap((vb[e] - t1) - (va[e] - t0), coordinate->wrap_period), false);
        } else {
          comparer.Real(name, va[e], vb[e], wrap(vb[e] - va[e], coordinate->wrap_period), false);
        }
      }
    }
    for (int k = 0; k < a.num_abstract_states(); ++k) {
      const std::string name = JoinSystemPath(leaf.path, internal::StrCat("a", k));
      all_names.push_back(name);
      comparer.At({StateElementLocation::Kind::kAbstract, leaf.leaf_index, -1, k});
      CompareAbstract(name, a.get_abstract_state_value(k), b.get_abstract_state_value(k),
                      &comparer);
    }
  }
  for (const std::string& name : ignored_list)
    POINCARE_THROW_UNLESS(comparer.used().count(name) > 0 ||
                              std::find(all_names.begin(), all_names.end(), name) !=
                                  all_names.end(),
                          "CheckStateReturn(): '", name, "' (given to IgnoreInStateCheck() of ",
                          chart.get_section().GetDescription(), ") is no state element of '",
                          system.GetPathName(), "'; its elements are ", QuoteNames(all_names),
                          ".");

  StateReturnCheck out = std::move(comparer.check());
  std::sort(out.mismatches.begin(), out.mismatches.end(),
            [](const StateElementMismatch& x, const StateElementMismatch& y) {
              auto ratio = [](const StateElementMismatch& m) {
                return m.tolerance > 0.0 ? std::abs(m.difference) / m.tolerance : HUGE_VAL;
              };
              return ratio(x) > ratio(y);
            });
  out.returned = out.mismatches.empty();
  out.message = DescribeStateCheck(out, tolerance);
  return out;
}

StateReturnCheck CheckStateReturnOfCycle(const ReturnMap& map, const Context& start,
                                         const Context& end, const Context& map_end,
                                         double tolerance, int* num_simulations) {
  StateReturnCheck check = CheckStateReturn(map.from_chart(), start, end, tolerance);
  if (check.returned) return check;
  // Start again with the elements that do not return at their end values.
  std::unique_ptr<Context> shifted = start.Clone();
  for (const StateElementMismatch& m : check.mismatches) {
    const StateElementLocation& at = m.location;
    switch (at.kind) {
      case StateElementLocation::Kind::kContinuous: {
        Eigen::VectorXd x = shifted->CopyContinuousStateVector();
        x[at.index] = end.CopyContinuousStateVector()[at.index];
        shifted->SetContinuousStateVector(x);
        break;
      }
      case StateElementLocation::Kind::kDiscrete: {
        LeafContext& leaf = shifted->GetMutableLeafContext(at.leaf);
        Eigen::VectorXd group = leaf.get_discrete_state(at.group);
        group[at.index] = end.get_leaf_context(at.leaf).get_discrete_state(at.group)[at.index];
        leaf.SetDiscreteState(at.group, group);
        break;
      }
      case StateElementLocation::Kind::kAbstract:
        shifted->GetMutableLeafContext(at.leaf).GetMutableAbstractStateValue(at.index).SetFrom(
            end.get_leaf_context(at.leaf).get_abstract_state_value(at.index));
        break;
    }
  }
  const ReturnMapResult rerun = map.CalcFromContext(*shifted);
  ++*num_simulations;
  if (!rerun.succeeded()) {
    check.message += "; with those elements at their values after the period, the run fails: " +
                     rerun.message;
    return check;
  }
  const StateReturnCheck effect = CheckStateReturn(map.to_chart(), map_end, *rerun.context, tolerance);
  auto among_mismatches = [&check](const std::string& name) {
    for (const StateElementMismatch& m : check.mismatches)
      if (m.name == name) return true;
    return false;
  };
  for (const StateElementMismatch& m : effect.mismatches)
    if (!among_mismatches(m.name)) {
      check.message += internal::StrCat("; they act on the flow: with them at their values "
                                        "after the period, '", m.name, "' ends ",
                                        FormatNumber(m.difference), " away");
      return check;
    }
  // Bookkeeping only.
  for (const StateElementMismatch& m : check.mismatches)
    check.not_compared.push_back(internal::StrCat(
        m.name, " (", m.note.empty() ? internal::StrCat(FormatNumber(m.start), " -> ",
                                                         FormatNumber(m.end))
                                     : m.note,
        "; does not act on the flow over one period)"));
  check.num_compared -= static_cast<int>(check.mismatches.size());
  check.mismatches.clear();
  check.returned = true;
  check.message = DescribeStateCheck(check, tolerance);
  return check;
}

}  // namespace poincare
