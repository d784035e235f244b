#pragma once
/// @file
/// Internal to poincare::testing: the random sample points of the checks, from a generator
/// seeded by the check's options, so that a failing check fails the same way every time.

#include <random>

#include <Eigen/Core>

namespace poincare::testing::internal {

/// Uniform random numbers in [-1, 1] from a seeded generator.
class Sampler {
 public:
  explicit Sampler(unsigned seed) : engine_(seed) {}
  double Next() { return distribution_(engine_); }
  Eigen::VectorXd Vector(int size, double scale) {
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = scale * Next();
    return v;
  }

 private:
  std::mt19937 engine_;
  std::uniform_real_distribution<double> distribution_{-1.0, 1.0};
};

}  // namespace poincare::testing::internal
