#pragma once
/// @file
/// The studies' reports as JSON (nlohmann::ordered_json), opt in as analysis/json.h is (which
/// says how to write them: DumpJson()): the SemiQuad gait check and the SemiQuad walk.

#include <cmath>

#include <nlohmann/json.hpp>

#include "poincare/analysis/json.h"
#include "poincare/studies/gait_check.h"
#include "poincare/studies/semiquad_walk.h"

namespace poincare {

/// {"phase", "theta_start", "thetadot_start", "theta_end", "thetadot_end", "duration",
/// "min_normal_force", "max_abs_friction_ratio", "max_abs_integral", "ending", "feasible"}.
inline void to_json(nlohmann::ordered_json& j, const SemiQuadGaitCheckPhase& p) {
  j = {{"phase", p.phase},
       {"theta_start", p.theta_start},
       {"thetadot_start", p.thetadot_start},
       {"theta_end", p.theta_end},
       {"thetadot_end", p.thetadot_end},
       {"duration", p.duration},
       {"min_normal_force", p.min_normal_force},
       {"max_abs_friction_ratio", p.max_abs_friction_ratio},
       {"max_abs_integral", p.max_abs_integral},
       {"ending", p.ending},
       {"feasible", p.feasible}};
}

/// {"model": {"mass_centre", "inertia", "phase1_start", "friction_coefficient"}, "phases":
/// [...], "single_support_duration", "ok", "message"}.
inline void to_json(nlohmann::ordered_json& j, const SemiQuadGaitCheck& check) {
  j = {{"model",
        {{"mass_centre", check.mass_centre_reading},
         {"inertia", check.inertia_reading},
         {"phase1_start", check.phase1_start},
         {"friction_coefficient", check.friction_coefficient}}},
       {"phases", check.phases},
       {"single_support_duration", check.single_support_duration},
       {"ok", check.ok},
       {"message", check.message}};
}

/// {"controller", "motors", "double_support", "steps_requested", "steps_completed", "fell",
/// "zeno", "fall_reason", "message", "final_time", "step_length", "step_time", "speed"
/// (these three null, with "step_measures_unavailable" saying why, when fewer than two steps
/// were completed), "min_normal_force", "min_normal_force_by_mode", "min_rear_normal_force"
/// (null where not modelled), "max_abs_integral" (phases 1-4), "deviation_growth", "steps":
/// [{"step", "time", "theta", "thetadot", "theta_deviation", "thetadot_deviation"}]}.
inline void to_json(nlohmann::ordered_json& j, const SemiQuadWalkReport& w) {
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const SemiQuadStepRecord& r : w.steps)
    steps.push_back({{"step", r.step},
                     {"time", r.time_sec},
                     {"theta", r.theta},
                     {"thetadot", r.theta_dot},
                     {"theta_deviation", r.theta_deviation},
                     {"thetadot_deviation", r.theta_dot_deviation}});
  nlohmann::ordered_json by_mode = nlohmann::ordered_json::object();
  const char* names[5] = {"phase1", "phase2", "phase3", "phase4", "double_support"};
  for (int m = 0; m < 5; ++m) by_mode[names[m]] = w.min_normal_force_by_mode_N[m];
  j = nlohmann::ordered_json::object();
  j["controller"] = w.controller;
  j["motors"] = w.motors;
  j["double_support"] = w.double_support;
  j["steps_requested"] = w.steps_requested;
  j["steps_completed"] = w.steps_completed;
  j["fell"] = w.fell;
  j["zeno"] = w.zeno;
  j["fall_reason"] = w.fall_reason;
  j["message"] = w.message;
  j["final_time"] = w.final_time_sec;
  j["step_length"] = w.step_length_m;
  j["step_time"] = w.step_time_sec;
  j["speed"] = w.speed_m_per_s;
  j["step_measures_unavailable"] = w.step_measures_unavailable.empty()
                                       ? nlohmann::ordered_json()
                                       : nlohmann::ordered_json(w.step_measures_unavailable);
  j["min_normal_force"] = w.min_normal_force_N;  // non-finite: null (DumpJson())
  j["min_normal_force_by_mode"] = std::move(by_mode);
  j["min_rear_normal_force"] = w.min_rear_normal_force_N;
  j["max_abs_integral"] = w.max_abs_integral;
  j["deviation_growth"] = w.deviation_growth;
  j["steps"] = std::move(steps);
}

}  // namespace poincare
