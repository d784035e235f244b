// Type-safe indices (type_safe_index.h): an index of one kind is not one of another kind,
// neither by conversion nor in a comparison nor as an argument of the framework's API; an int
// still converts both ways; and the declarations hand out the indices of their kind.
#include "poincare/framework/type_safe_index.h"

#include <concepts>
#include <type_traits>

#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/diagram.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/prerequisites.h"
#include "poincare/framework/system.h"

namespace poincare {
namespace {

// --- Conversions between kinds do not compile. ---
static_assert(!std::is_convertible_v<OutputPortIndex, InputPortIndex>);
static_assert(!std::is_convertible_v<InputPortIndex, OutputPortIndex>);
static_assert(!std::is_constructible_v<InputPortIndex, OutputPortIndex>);
static_assert(!std::is_convertible_v<CacheEntryIndex, DiscreteStateIndex>);
static_assert(!std::is_convertible_v<NumericParameterIndex, AbstractStateIndex>);
static_assert(!std::is_convertible_v<GuardIndex, SubsystemIndex>);
static_assert(!std::is_assignable_v<InputPortIndex&, OutputPortIndex>);

// --- An int converts both ways; an index is an int's size and as cheap to copy. ---
static_assert(std::is_convertible_v<int, InputPortIndex>);
static_assert(std::is_convertible_v<InputPortIndex, int>);
static_assert(sizeof(InputPortIndex) == sizeof(int));
static_assert(std::is_trivially_copyable_v<CacheEntryIndex>);
static_assert(!InputPortIndex().is_valid() && InputPortIndex(0).is_valid());

// --- Indices of different kinds do not compare; of one kind, and with an int, they do. ---
template <typename A, typename B>
concept EqualityComparable = requires(A a, B b) { a == b; };
template <typename A, typename B>
concept Ordered = requires(A a, B b) { a < b; };
template <typename A, typename B>
concept OrderedReversed = requires(A a, B b) { a > b; };
static_assert(!EqualityComparable<InputPortIndex, OutputPortIndex>);
static_assert(!Ordered<InputPortIndex, OutputPortIndex>);
static_assert(!OrderedReversed<CacheEntryIndex, GuardIndex>);
static_assert(EqualityComparable<InputPortIndex, InputPortIndex>);
static_assert(Ordered<InputPortIndex, InputPortIndex>);
static_assert(EqualityComparable<InputPortIndex, int>);

// --- The framework's API takes the index of its kind and refuses another. ---
template <typename Index>
concept GetsInputPort = requires(const System& s, Index i) { s.get_input_port(i); };
static_assert(GetsInputPort<InputPortIndex> && GetsInputPort<int>);
static_assert(!GetsInputPort<OutputPortIndex>);

template <typename Index>
concept GetsOutputPort = requires(const System& s, Index i) { s.get_output_port(i); };
static_assert(GetsOutputPort<OutputPortIndex> && !GetsOutputPort<InputPortIndex>);

template <typename Index>
concept FixesInput = requires(Context& c, Index i, const Eigen::VectorXd& v) {
  c.FixInputPortValue(i, v);
};
static_assert(FixesInput<InputPortIndex> && !FixesInput<OutputPortIndex>);

template <typename Index>
concept FeedsThrough = requires(const System& s, Index i, OutputPortIndex o) {
  s.HasDirectFeedthrough(i, o);
};
static_assert(FeedsThrough<InputPortIndex> && !FeedsThrough<OutputPortIndex>);

template <typename Index>
concept ReadsDiscreteGroup = requires(const LeafContext& c, Index i) { c.get_discrete_state(i); };
static_assert(ReadsDiscreteGroup<DiscreteStateIndex> && !ReadsDiscreteGroup<AbstractStateIndex>);

template <typename Index>
concept ReadsParameter = requires(const LeafContext& c, Index i) { c.get_numeric_parameter(i); };
static_assert(ReadsParameter<NumericParameterIndex> && !ReadsParameter<DiscreteStateIndex>);

template <typename Index>
concept CountsComputations = requires(const LeafContext& c, Index i) {
  c.cache_entry_computation_count(i);
};
static_assert(CountsComputations<CacheEntryIndex> && !CountsComputations<OutputPortIndex>);

template <typename Index>
concept NamesAPrerequisiteInput = requires(Prerequisites p, Index i) { p.AndInput(i); };
static_assert(NamesAPrerequisiteInput<InputPortIndex> &&
              !NamesAPrerequisiteInput<CacheEntryIndex>);

template <typename Index>
concept NamesAPrerequisiteEntry = requires(Prerequisites p, Index i) { p.AndCacheEntry(i); };
static_assert(NamesAPrerequisiteEntry<CacheEntryIndex> &&
              NamesAPrerequisiteEntry<CacheIndex<double>> &&
              !NamesAPrerequisiteEntry<InputPortIndex>);

template <typename Index>
concept GetsSubsystem = requires(const Diagram& d, Index i) { d.get_subsystem(i); };
static_assert(GetsSubsystem<SubsystemIndex> && !GetsSubsystem<GuardIndex>);

// --- Typed cache and scratch handles: one type's handle is not another's. ---
static_assert(!std::is_convertible_v<CacheIndex<double>, CacheIndex<int>>);
static_assert(!std::is_convertible_v<ScratchIndex<double>, CacheIndex<double>>);
static_assert(std::is_convertible_v<CacheIndex<double>, CacheEntryIndex>);
static_assert(!std::is_convertible_v<int, CacheIndex<double>>);

// A leaf with one of everything, to read the indices its declarations return.
class Everything final : public LeafSystem {
 public:
  Everything() {
    first_input = DeclareVectorInputPort("u0", 1).get_index();
    second_input = DeclareVectorInputPort("u1", 1).get_index();
    output = DeclareVectorOutputPort(
                 "y", 1, [](const LeafContext&, Eigen::VectorXd* y) { y->setZero(); },
                 Prerequisites::None())
                 .get_index();
    group = DeclareDiscreteState(Eigen::VectorXd::Zero(2));
    abstract = DeclareAbstractState(3);
    parameter = DeclareNumericParameter("k", Eigen::VectorXd::Ones(1));
    entry = DeclareCacheEntry<double>(
        "twice_k", 0.0,
        [this](const LeafContext& c, double* v) {
          *v = 2.0 * c.get_numeric_parameter(parameter)[0];
        },
        Prerequisites::Of({Source::kParameters}));
  }
  InputPortIndex first_input, second_input;
  OutputPortIndex output;
  DiscreteStateIndex group;
  AbstractStateIndex abstract;
  NumericParameterIndex parameter;
  CacheIndex<double> entry;
};

TEST(TypeSafeIndexTest, DeclarationsReturnTheIndicesOfTheirKind) {
  const Everything system;
  static_assert(std::same_as<decltype(system.get_input_port(0).get_index()), InputPortIndex>);
  static_assert(std::same_as<decltype(system.get_output_port(0).get_index()), OutputPortIndex>);
  EXPECT_EQ(system.first_input, 0);
  EXPECT_EQ(system.second_input, 1);
  EXPECT_EQ(system.output, 0);
  EXPECT_EQ(system.group, 0);
  EXPECT_EQ(system.abstract, 0);
  EXPECT_EQ(system.parameter, system.GetNumericParameterIndex("k"));
  EXPECT_EQ(system.entry.get(), system.GetCacheEntryIndex("twice_k"));
}

TEST(TypeSafeIndexTest, IndicesReadTheValuesTheyName) {
  const Everything system;
  auto context = system.CreateDefaultContext();
  auto& leaf = static_cast<LeafContext&>(*context);
  leaf.SetNumericParameter(system.parameter, Eigen::VectorXd::Constant(1, 4.0));
  // twice_k = 2 * 4, computed once.
  EXPECT_EQ(leaf.EvalCacheAbstract(system.entry).get_value<double>(), 8.0);
  EXPECT_EQ(leaf.cache_entry_computation_count(system.entry), 1);
  EXPECT_EQ(leaf.get_discrete_state(system.group).size(), 2);
  EXPECT_EQ(leaf.get_abstract_state<int>(system.abstract), 3);
}

TEST(TypeSafeIndexTest, IndicesCountLikeInts) {
  int visited = 0;
  for (InputPortIndex i = 0; i < 3; ++i) visited += i;
  EXPECT_EQ(visited, 0 + 1 + 2);
  InputPortIndex j = 5;
  EXPECT_EQ(j++, 5);
  EXPECT_EQ(j, 6);
}

}  // namespace
}  // namespace poincare
