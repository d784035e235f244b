#include "poincare/analysis/poincare_section.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "poincare/analysis/system_paths.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {
namespace {

// The simulator's guard slot names, "leaf_path_name/guard", in slot order.
std::vector<std::string> GuardSlotNames(const System& system) {
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  std::vector<std::string> names;
  for (const LeafSystem* leaf : leaves)
    for (int g = 0; g < leaf->num_guards(); ++g)
      names.push_back(JoinSystemPath(leaf->GetPathName(), leaf->get_guard(g).get_name()));
  return names;
}

}  // namespace

PoincareSection PoincareSection::AtGuard(std::string guard, bool apply_reset) {
  PoincareSection s;
  s.kind_ = Kind::kGuard;
  s.name_ = std::move(guard);
  s.apply_reset_ = apply_reset;
  return s;
}

PoincareSection PoincareSection::AtFunction(std::string name, CrossingDirection direction,
                                            std::function<double(const Context&)> function) {
  PoincareSection s;
  s.kind_ = Kind::kFunction;
  s.name_ = std::move(name);
  s.direction_ = direction;
  s.function_ = std::move(function);
  return s;
}

PoincareSection PoincareSection::AtDiscreteUpdate(std::string leaf_path) {
  PoincareSection s;
  s.kind_ = Kind::kDiscreteUpdate;
  s.name_ = std::move(leaf_path);
  return s;
}

PoincareSection& PoincareSection::AddCoordinate(SectionCoordinateSpec spec) {
  coordinates_.push_back(std::move(spec));
  return *this;
}

PoincareSection& PoincareSection::SetEmbedding(SectionEmbedding embedding) {
  embedding_ = std::move(embedding);
  return *this;
}

PoincareSection& PoincareSection::IgnoreInStateCheck(std::string name) {
  ignored_.push_back(std::move(name));
  return *this;
}

PoincareSection& PoincareSection::AddContinuousCoordinate(std::string name, double wrap_period) {
  POINCARE_THROW_UNLESS(!name.empty(), "PoincareSection::AddContinuousCoordinate(): the name is "
                        "empty; give a continuous-state element's name (\"hopper1/x\") or its "
                        "index.");
  SectionCoordinateSpec spec;
  spec.kind = SectionCoordinateSpec::Kind::kContinuousState;
  spec.name = std::move(name);
  spec.wrap_period = wrap_period;
  return AddCoordinate(std::move(spec));
}

PoincareSection& PoincareSection::AddContinuousCoordinate(int root_index, double wrap_period) {
  SectionCoordinateSpec spec;
  spec.kind = SectionCoordinateSpec::Kind::kContinuousState;
  spec.root_index = root_index;
  spec.wrap_period = wrap_period;
  return AddCoordinate(std::move(spec));
}

PoincareSection& PoincareSection::AddDiscreteCoordinate(std::string leaf_path, int group,
                                                        int element, DiscreteCoordinateKind kind,
                                                        double wrap_period) {
  SectionCoordinateSpec spec;
  spec.kind = SectionCoordinateSpec::Kind::kDiscreteState;
  spec.name = std::move(leaf_path);
  spec.group = group;
  spec.element = element;
  spec.discrete_kind = kind;
  spec.wrap_period = wrap_period;
  return AddCoordinate(std::move(spec));
}

std::string PoincareSection::GetDescription() const {
  switch (kind_) {
    case Kind::kGuard:
      return "guard '" + name_ + "'";
    case Kind::kFunction:
      return internal::StrCat("section function '", name_, "' (", to_string(direction_), ")");
    case Kind::kDiscreteUpdate:
      return name_.empty() ? std::string("the discrete update")
                           : "the discrete update of '" + name_ + "'";
  }
  return "";
}

SectionChart::SectionChart(const System& system, PoincareSection section)
    : system_(&system), section_(std::move(section)) {
  const char* fn = "SectionChart::SectionChart()";
  switch (section_.kind()) {
    case PoincareSection::Kind::kGuard: {
      const std::vector<std::string> names = GuardSlotNames(system);
      const std::string root_path = system.GetPathName();
      ResolveSystemName(names, {fn, root_path, "guard"}, section_.name());
      break;
    }
    case PoincareSection::Kind::kFunction:
      POINCARE_THROW_UNLESS(static_cast<bool>(section_.function()), fn,
                            ": the section function '", section_.name(), "' is empty.");
      POINCARE_THROW_UNLESS(
          !LookUpSystemName(GuardSlotNames(system), system.GetPathName(), section_.name())
               .matches_any(),
          fn, ": the section function's name '", section_.name(),
          "' is also the name of a guard; give it another name.");
      break;
    case PoincareSection::Kind::kDiscreteUpdate: {
      std::vector<std::string> with_updates;
      int found = -1;
      for (const LeafLocator& leaf : GetLeaves(system)) {
        if (leaf.leaf->periodic_discrete_updates().empty()) continue;
        with_updates.push_back(leaf.path);
        if (!section_.name().empty() &&
            (leaf.path == section_.name() || leaf.leaf->GetPathName() == section_.name()))
          found = leaf.leaf_index;
      }
      if (section_.name().empty()) {
        POINCARE_THROW_UNLESS(with_updates.size() == 1, fn, ": a discrete-update section without "
                              "a leaf path needs exactly one leaf with periodic updates; '",
                              system.GetPathName(), "' has ", with_updates.size(), " (",
                              QuoteNames(with_updates), "). Name one.");
        found = FindLeaf(system, with_updates[0]).leaf_index;
      }
      POINCARE_THROW_UNLESS(found >= 0, fn, ": no leaf with periodic discrete updates at '",
                            section_.name(), "'; the leaves with periodic updates are ",
                            QuoteNames(with_updates), ".");
      update_leaf_index_ = found;
      break;
    }
  }
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  if (update_leaf_index_ >= 0) {
    const PeriodicDiscreteUpdate& u = leaves[update_leaf_index_]->periodic_discrete_updates()[0];
    update_period_sec_ = u.period_sec;
    update_offset_sec_ = u.offset_sec;
  }

  std::vector<SectionCoordinateSpec> specs = section_.coordinate_specs();
  if (specs.empty()) {
    if (update_leaf_index_ >= 0) {
      const LeafSystem& leaf = *leaves[update_leaf_index_];
      const std::string path = GetRelativeName(leaf.GetPathName(), system.GetPathName());
      for (int g = 0; g < leaf.num_discrete_state_groups(); ++g)
        for (int e = 0; e < leaf.default_discrete_state()[g].size(); ++e) {
          SectionCoordinateSpec spec;
          spec.kind = SectionCoordinateSpec::Kind::kDiscreteState;
          spec.name = path;
          spec.group = g;
          spec.element = e;
          specs.push_back(spec);
        }
    } else {
      for (int i = 0; i < system.num_continuous_states(); ++i) {
        SectionCoordinateSpec spec;
        spec.root_index = i;
        specs.push_back(spec);
      }
    }
  }
  const std::vector<std::string> xc_names = GetContinuousStateNames(system);
  for (const SectionCoordinateSpec& spec : specs) {
    Coordinate c;
    c.kind = spec.kind;
    c.wrap_period = spec.wrap_period;
    POINCARE_THROW_UNLESS(spec.wrap_period >= 0.0 && std::isfinite(spec.wrap_period), fn,
                          ": the wrap period of a coordinate must be >= 0 and finite; it is ",
                          spec.wrap_period, ".");
    if (spec.kind == SectionCoordinateSpec::Kind::kContinuousState) {
      if (!spec.name.empty()) {
        const ContinuousStateLocator loc = FindContinuousState(system, spec.name);
        c.root_index = loc.root_index;
        c.name = loc.name;
      } else {
        POINCARE_THROW_UNLESS(spec.root_index >= 0 &&
                                  spec.root_index < system.num_continuous_states(),
                              fn, ": continuous-state index ", spec.root_index,
                              " is out of range; '", system.GetPathName(), "' has ",
                              system.num_continuous_states(), " continuous states (",
                              QuoteNames(xc_names), ").");
        c.root_index = spec.root_index;
        c.name = xc_names[spec.root_index];
      }
    } else {
      const LeafLocator leaf = FindLeaf(system, spec.name);
      const int groups = leaf.leaf->num_discrete_state_groups();
      POINCARE_THROW_UNLESS(spec.group >= 0 && spec.group < groups, fn, ": leaf '", leaf.path,
                            "' has ", groups, " discrete-state groups, so group ", spec.group,
                            " does not exist.");
      const int size = static_cast<int>(leaf.leaf->default_discrete_state()[spec.group].size());
      POINCARE_THROW_UNLESS(spec.element >= 0 && spec.element < size, fn, ": discrete group ",
                            spec.group, " of leaf '", leaf.path, "' has ", size,
                            " elements, so element ", spec.element, " does not exist.");
      c.leaf_index = leaf.leaf_index;
      c.group = spec.group;
      c.element = spec.element;
      c.discrete_kind = spec.discrete_kind;
      c.name = JoinSystemPath(
          leaf.path, internal::StrCat("d", spec.group, "[", spec.element, "]",
                                      spec.discrete_kind == DiscreteCoordinateKind::kTimeRelative
                                          ? "-t"
                                          : ""));
    }
    // The same element twice makes a Jacobian with two equal rows: a spurious multiplier.
    for (const Coordinate& other : coordinates_) {
      const bool same =
          other.kind == c.kind &&
          (c.kind == SectionCoordinateSpec::Kind::kContinuousState
               ? other.root_index == c.root_index
               : other.leaf_index == c.leaf_index && other.group == c.group &&
                     other.element == c.element);
      POINCARE_THROW_UNLESS(!same, fn, ": the state element of coordinate '", c.name,
                            "' is already coordinate '", other.name,
                            "'; give each element once.");
    }
    coordinates_.push_back(std::move(c));
  }
}

std::vector<std::string> SectionChart::GetCoordinateNames() const {
  std::vector<std::string> names;
  for (const Coordinate& c : coordinates_) names.push_back(c.name);
  return names;
}

Eigen::VectorXd SectionChart::CalcCoordinates(const Context& context) const {
  system_->ValidateContext(context, "SectionChart::CalcCoordinates()");
  Eigen::VectorXd out(size());
  Eigen::VectorXd xc;
  bool have_xc = false;
  for (int i = 0; i < size(); ++i) {
    const Coordinate& c = coordinates_[i];
    if (c.kind == SectionCoordinateSpec::Kind::kContinuousState) {
      if (!have_xc) {
        xc = context.CopyContinuousStateVector();
        have_xc = true;
      }
      out[i] = xc[c.root_index];
    } else {
      const double v = context.get_leaf_context(c.leaf_index).get_discrete_state(c.group)[c.element];
      out[i] = c.discrete_kind == DiscreteCoordinateKind::kTimeRelative ? v - context.get_time() : v;
    }
  }
  return out;
}

void SectionChart::SetCoordinates(const Eigen::Ref<const Eigen::VectorXd>& point,
                                  Context* context) const {
  POINCARE_THROW_UNLESS(context != nullptr, "SectionChart::SetCoordinates(): context is null.");
  system_->ValidateContext(*context, "SectionChart::SetCoordinates()");
  POINCARE_THROW_UNLESS(point.size() == size(), "SectionChart::SetCoordinates(): the point has ",
                        point.size(), " elements but the section '", section_.name(), "' has ",
                        size(), " coordinates (", QuoteNames(GetCoordinateNames()), ").");
  bool any_xc = false;
  for (const Coordinate& c : coordinates_)
    if (c.kind == SectionCoordinateSpec::Kind::kContinuousState) any_xc = true;
  if (any_xc) {
    Eigen::VectorXd xc = context->CopyContinuousStateVector();
    for (int i = 0; i < size(); ++i)
      if (coordinates_[i].kind == SectionCoordinateSpec::Kind::kContinuousState)
        xc[coordinates_[i].root_index] = Wrapped(i, point[i]);
    context->SetContinuousStateVector(xc);
  }
  for (int i = 0; i < size(); ++i) {
    const Coordinate& c = coordinates_[i];
    if (c.kind != SectionCoordinateSpec::Kind::kDiscreteState) continue;
    LeafContext& leaf = context->GetMutableLeafContext(c.leaf_index);
    Eigen::VectorXd group = leaf.get_discrete_state(c.group);
    group[c.element] = c.discrete_kind == DiscreteCoordinateKind::kTimeRelative
                           ? Wrapped(i, point[i]) + context->get_time()
                           : Wrapped(i, point[i]);
    leaf.SetDiscreteState(c.group, group);
  }
  if (!section_.has_embedding()) return;
  Eigen::VectorXd wrapped(size());
  for (int i = 0; i < size(); ++i) wrapped[i] = Wrapped(i, point[i]);
  try {
    section_.embedding()(wrapped, context);
  } catch (const std::exception& e) {
    // The embedding defines where the chart reaches: a point it rejects is outside the
    // section's domain (a run-time outcome, as ReturnMap::Calc() reports it), not a mistake.
    internal::ThrowRuntimeError(internal::StrCat("the embedding of ", section_.GetDescription(),
                                                 " threw: ", e.what()));
  }
  const Eigen::VectorXd written = CalcCoordinates(*context);
  for (int i = 0; i < size(); ++i) {
    // Time-relative coordinates come back through (t + point) - t: rounding of eps * t.
    const double scale = std::max({1.0, std::abs(wrapped[i]), std::abs(context->get_time())});
    POINCARE_THROW_UNLESS(std::abs(written[i] - wrapped[i]) <= 1e-13 * scale, "the embedding of ",
                          section_.GetDescription(), " changed the coordinate '",
                          coordinates_[i].name, "' from ", FormatNumber(wrapped[i]), " to ",
                          FormatNumber(written[i]),
                          "; an embedding writes only the elements that are not coordinates.");
  }
}

std::unique_ptr<Context> SectionChart::MakeContext(
    const Context& template_context, const Eigen::Ref<const Eigen::VectorXd>& point) const {
  system_->ValidateContext(template_context, "SectionChart::MakeContext()");
  std::unique_ptr<Context> context = template_context.Clone();
  SetCoordinates(point, context.get());
  return context;
}

double SectionChart::Wrapped(int i, double value) const {
  const double p = coordinates_[i].wrap_period;
  return p > 0.0 ? value - p * std::floor(value / p) : value;
}

Eigen::VectorXd SectionChart::Difference(const Eigen::Ref<const Eigen::VectorXd>& a,
                                         const Eigen::Ref<const Eigen::VectorXd>& b) const {
  POINCARE_DEMAND(a.size() == size() && b.size() == size());
  Eigen::VectorXd d = a - b;
  for (int i = 0; i < size(); ++i) {
    const double p = coordinates_[i].wrap_period;
    if (p > 0.0) d[i] -= p * std::floor(d[i] / p + 0.5);
  }
  return d;
}

}  // namespace poincare
