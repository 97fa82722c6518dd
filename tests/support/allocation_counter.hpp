// Counts heap allocations (operator new in all its forms, malloc, calloc, realloc) made by the
// current thread while a guard is alive. The test binary that links this library has its global
// allocation functions replaced; counting is per thread, so other threads (GoogleTest, DDS)
// do not disturb a measurement.
#pragma once

namespace helix::testing {

class AllocationGuard {
 public:
  AllocationGuard();
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  // Allocations by this thread since the guard was made.
  long count() const;

 private:
  long start_;
  bool was_counting_;
};

// Lower-level switches for code that must count on a thread it does not own (the loop thread
// of the runtime): call begin on that thread, end on the same thread.
void begin_counting_this_thread();
long end_counting_this_thread();  // returns allocations since begin

}  // namespace helix::testing
