#include "poincare/systems/mux.h"

#include <string>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {

Mux::Mux(std::vector<int> input_sizes) {
  POINCARE_THROW_UNLESS(!input_sizes.empty(), "Mux::Mux(): input_sizes is empty; give the "
                        "size of each input (at least one).");
  int total = 0;
  for (int i = 0; i < static_cast<int>(input_sizes.size()); ++i) {
    POINCARE_THROW_UNLESS(input_sizes[i] >= 1, "Mux::Mux(): input_sizes[", i, "] is ",
                          input_sizes[i], "; expected at least 1.");
    DeclareVectorInputPort(internal::StrCat("u", i), input_sizes[i]);
    total += input_sizes[i];
  }
  sizes_ = std::move(input_sizes);
  VectorKernel kernel = &Mux::CopyVectors;
  if (total == static_cast<int>(sizes_.size())) {  // scalars: the copies unrolled
    constexpr VectorKernel kScalars[] = {&Mux::CopyScalars<1>, &Mux::CopyScalars<2>,
                                         &Mux::CopyScalars<3>, &Mux::CopyScalars<4>};
    if (total <= 4) kernel = kScalars[total - 1];
  }
  DeclareVectorOutputPort("y", total, kernel, Prerequisites::Of({Source::kAllInputs}));
}

template <int N>
void Mux::CopyScalars(const LeafSystem&, const LeafContext&, const double* const* inputs,
                      double* y) {
  for (int i = 0; i < N; ++i) y[i] = inputs[i][0];
}

void Mux::CopyVectors(const LeafSystem& system, const LeafContext&, const double* const* inputs,
                      double* y) {
  const std::vector<int>& sizes = static_cast<const Mux&>(system).sizes_;
  for (int i = 0; i < static_cast<int>(sizes.size()); ++i) {
    for (int k = 0; k < sizes[i]; ++k) y[k] = inputs[i][k];
    y += sizes[i];
  }
}

}  // namespace poincare
