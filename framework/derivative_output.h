#pragma once
/// @file
/// DerivativeOutput: where a leaf system writes its time derivatives. It views the
/// leaf's segment of the caller's derivative vector (for a leaf inside a diagram, the
/// root's derivative), so nothing is copied afterwards, and it has a fixed size: assigning
/// a vector of another size throws std::logic_error naming the system, its state size and
/// the size written (a leaf cannot resize the vector it does not own).
///
/// It reads like an Eigen::VectorXd* for the usual writes: `*xdot = expr`, `(*xdot)[i]`,
/// `(*xdot)(i)`, `*xdot << a, b`, `xdot->segment/head/tail(...) = expr`,
/// `xdot->noalias() = A * x`, `xdot->setZero()`, `xdot->size()`.

#include <Eigen/Core>

namespace poincare {

class System;

class DerivativeOutput {
 public:
  using Map = Eigen::Map<Eigen::VectorXd>;

  /// Views `size` doubles at `data`, the derivatives of `system` (named in errors).
  DerivativeOutput(double* data, Eigen::Index size, const System& system)
      : map_(data, size), system_(&system) {}
  /// Views all of `vector` (which keeps its size).
  DerivativeOutput(Eigen::VectorXd* vector, const System& system)
      : DerivativeOutput(vector->data(), vector->size(), system) {}
  DerivativeOutput(const DerivativeOutput&) = delete;
  DerivativeOutput& operator=(const DerivativeOutput&) = delete;

  Eigen::Index size() const { return map_.size(); }
  double* data() { return map_.data(); }
  const double* data() const { return map_.data(); }
  /// The system whose derivatives these are.
  const System& system() const { return *system_; }
  /// The elements, for reading (or as an Eigen expression); to write, use the members.
  const Map& vector() const { return map_; }

  double& operator[](Eigen::Index i) { return map_[i]; }
  double& operator()(Eigen::Index i) { return map_(i); }
  double operator[](Eigen::Index i) const { return map_[i]; }
  double operator()(Eigen::Index i) const { return map_(i); }

  /// Writes every element. @throws std::logic_error if `value` has another size.
  template <typename Derived>
  DerivativeOutput& operator=(const Eigen::DenseBase<Derived>& value) {
    if (value.size() != size()) ThrowWrongSize(value.size());
    map_ = value;
    return *this;
  }
  template <typename Derived>
  DerivativeOutput& operator+=(const Eigen::DenseBase<Derived>& value) {
    if (value.size() != size()) ThrowWrongSize(value.size());
    map_ += value;
    return *this;
  }
  template <typename Derived>
  DerivativeOutput& operator-=(const Eigen::DenseBase<Derived>& value) {
    if (value.size() != size()) ThrowWrongSize(value.size());
    map_ -= value;
    return *this;
  }
  /// `*xdot << a, b, ...;` (Eigen's comma initializer: exactly size() values).
  Eigen::CommaInitializer<Map> operator<<(double first) { return map_ << first; }

  /// Assignment without a temporary, for products that do not alias the output.
  class NoAlias {
   public:
    template <typename Derived>
    NoAlias& operator=(const Eigen::MatrixBase<Derived>& value) {
      if (value.size() != out_->size()) out_->ThrowWrongSize(value.size());
      out_->map_.noalias() = value;
      return *this;
    }
    template <typename Derived>
    NoAlias& operator+=(const Eigen::MatrixBase<Derived>& value) {
      if (value.size() != out_->size()) out_->ThrowWrongSize(value.size());
      out_->map_.noalias() += value;
      return *this;
    }

   private:
    friend class DerivativeOutput;
    explicit NoAlias(DerivativeOutput* out) : out_(out) {}
    DerivativeOutput* out_;
  };
  NoAlias noalias() { return NoAlias(this); }

  /// Sub-vectors, for writing part of the derivatives.
  /// @throws std::logic_error if the range is not inside the derivatives.
  Eigen::VectorBlock<Map> segment(Eigen::Index start, Eigen::Index n) {
    CheckRange(start, n);
    return map_.segment(start, n);
  }
  Eigen::VectorBlock<Map> head(Eigen::Index n) { return segment(0, n); }
  Eigen::VectorBlock<Map> tail(Eigen::Index n) { return segment(size() - n, n); }
  template <int N>
  Eigen::VectorBlock<Map, N> segment(Eigen::Index start) {
    CheckRange(start, N);
    return map_.template segment<N>(start);
  }
  template <int N>
  Eigen::VectorBlock<Map, N> head() {
    return segment<N>(0);
  }
  template <int N>
  Eigen::VectorBlock<Map, N> tail() {
    return segment<N>(size() - N);
  }

  void setZero() { map_.setZero(); }
  void setConstant(double value) { map_.setConstant(value); }

 private:
  void CheckRange(Eigen::Index start, Eigen::Index n) const {
    if (start < 0 || n < 0 || start + n > size()) ThrowOutOfRange(start, n);
  }
  [[noreturn]] void ThrowWrongSize(Eigen::Index written) const;
  [[noreturn]] void ThrowOutOfRange(Eigen::Index start, Eigen::Index n) const;

  Map map_;
  const System* system_;
};

}  // namespace poincare
