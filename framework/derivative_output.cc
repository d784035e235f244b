#include "poincare/framework/derivative_output.h"

#include "poincare/framework/error.h"
#include "poincare/framework/system.h"

namespace poincare {

void DerivativeOutput::ThrowWrongSize(Eigen::Index written) const {
  internal::ThrowLogicError(internal::StrCat(
      "DerivativeOutput: system '", system_->GetPathName(), "' assigned a vector of size ",
      written, " to its time derivatives; it has ", size(),
      " continuous states. Write exactly that many elements (the derivative vector cannot "
      "be resized)."));
}

void DerivativeOutput::ThrowOutOfRange(Eigen::Index start, Eigen::Index n) const {
  internal::ThrowLogicError(internal::StrCat(
      "DerivativeOutput: system '", system_->GetPathName(), "' wrote elements [", start, ", ",
      start + n, ") of its time derivatives; it has ", size(), " continuous states."));
}

}  // namespace poincare
