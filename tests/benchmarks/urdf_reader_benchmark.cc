// The cost of reading a URDF, against the number of links: a hanging chain of n links
// (continuous joints, each link 1 kg with its centre of mass 0.5 m below its joint).
// BM_ReadUrdfString is the reader alone (XML, numbers, tree checks, and urdfdom's parse as
// the last check); BM_ModelFromUrdfString adds building the Simbody model and the check
// that its mass matrix is positive definite. Both should be linear in n (Google Benchmark
// fits the complexity and prints it as BigO).
//
//   build/tests/benchmarks/urdf_reader_benchmark

#include <string>

#include <benchmark/benchmark.h>

#include "poincare/systems/multibody/multibody_model.h"

namespace poincare {
namespace {

std::string HangingChainUrdf(int num_links) {
  std::string xml = "<robot name=\"chain\">\n  <link name=\"world\"/>\n";
  for (int i = 0; i < num_links; ++i) {
    xml += "  <link name=\"l" + std::to_string(i) +
           "\"><inertial><origin xyz=\"0 0 -0.5\"/><mass value=\"1\"/><inertia ixx=\"0.1\" "
           "ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n";
  }
  for (int i = 0; i < num_links; ++i) {
    const std::string parent = i == 0 ? "world" : "l" + std::to_string(i - 1);
    xml += "  <joint name=\"j" + std::to_string(i) + "\" type=\"continuous\"><parent link=\"" +
           parent + "\"/><child link=\"l" + std::to_string(i) +
           "\"/><origin xyz=\"0 0 -1\"/><axis xyz=\"0 1 0\"/></joint>\n";
  }
  return xml + "</robot>\n";
}

void BM_ReadUrdfString(benchmark::State& state) {
  const std::string xml = HangingChainUrdf(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ReadUrdfString(xml));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ReadUrdfString)->RangeMultiplier(2)->Range(1000, 16000)->Complexity()
    ->Unit(benchmark::kMillisecond);

void BM_ModelFromUrdfString(benchmark::State& state) {
  const std::string xml = HangingChainUrdf(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const MultibodyModel model = MultibodyModel::FromUrdfString(xml);
    benchmark::DoNotOptimize(model.num_velocities());
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ModelFromUrdfString)->RangeMultiplier(2)->Range(1000, 16000)->Complexity()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace poincare
