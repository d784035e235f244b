#pragma once
/// @file
/// ContextWorkspace<T>: a mutable workspace (a multibody workspace, an inner context) made
/// on first use, for a LeafSystem scratch entry (LeafSystem::DeclareScratchEntry()). Each
/// context starts from a copy of the model value, and a copy is empty, so every context has
/// its own workspace and no two contexts share one: a context is used by one thread at a
/// time, so no lock is needed.

#include <functional>
#include <memory>
#include <utility>

namespace poincare {

template <typename T>
class ContextWorkspace {
 public:
  using Factory = std::function<std::unique_ptr<T>()>;
  /// @param make builds a fresh workspace (called once per context, on first use).
  explicit ContextWorkspace(Factory make) : make_(std::move(make)) {}
  // A copy has the factory but not the workspace: workspaces are never shared.
  ContextWorkspace(const ContextWorkspace& other) : make_(other.make_) {}
  ContextWorkspace& operator=(const ContextWorkspace& other) {
    if (this != &other) {
      make_ = other.make_;
      value_.reset();
    }
    return *this;
  }
  ~ContextWorkspace() = default;

  /// The workspace, made now if this is its first use.
  T& get() {
    if (value_ == nullptr) value_ = make_();
    return *value_;
  }

 private:
  Factory make_;
  std::unique_ptr<T> value_;
};

}  // namespace poincare
