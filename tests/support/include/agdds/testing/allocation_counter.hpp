#pragma once
// Counts calls of the global operator new, for tests that prove a hot loop allocates nothing.
// Linking agdds_test_allocation_counter replaces operator new/delete in that test binary.

namespace agdds::testing {

/// Counts allocations from construction (or the last reset) while it is alive. One at a time.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations counted so far.
  long count() const;
  void reset();
};

}  // namespace agdds::testing
