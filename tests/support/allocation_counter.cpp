#include "allocation_counter.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

// glibc's real allocator entry points: our malloc forwards to them.
extern "C" void* __libc_malloc(size_t size);
extern "C" void* __libc_calloc(size_t n, size_t size);
extern "C" void* __libc_realloc(void* p, size_t size);
extern "C" void __libc_free(void* p);

namespace {
// Trivial thread-locals in the executable: initial-exec TLS, so touching them from inside
// malloc cannot itself allocate.
thread_local bool t_counting = false;
thread_local long t_count = 0;

inline void note_allocation() {
  if (t_counting) ++t_count;
}

void* checked_new(size_t size) {
  note_allocation();
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void* checked_new_aligned(size_t size, std::align_val_t align) {
  note_allocation();
  void* p = nullptr;
  const size_t a = static_cast<size_t>(align) < sizeof(void*) ? sizeof(void*) : static_cast<size_t>(align);
  if (posix_memalign(&p, a, size == 0 ? 1 : size) != 0) throw std::bad_alloc();
  return p;
}
}  // namespace

extern "C" void* malloc(size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
extern "C" void* calloc(size_t n, size_t size) {
  note_allocation();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, size_t size) {
  note_allocation();
  return __libc_realloc(p, size);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(size_t size) { return checked_new(size); }
void* operator new[](size_t size) { return checked_new(size); }
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](size_t size, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new(size_t size, std::align_val_t a) { return checked_new_aligned(size, a); }
void* operator new[](size_t size, std::align_val_t a) { return checked_new_aligned(size, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace helix::testing {

AllocationGuard::AllocationGuard() : start_(t_count), was_counting_(t_counting) { t_counting = true; }
AllocationGuard::~AllocationGuard() { t_counting = was_counting_; }
long AllocationGuard::count() const { return t_count - start_; }

namespace {
thread_local long t_begin = 0;
}
void begin_counting_this_thread() {
  t_begin = t_count;
  t_counting = true;
}
long end_counting_this_thread() {
  t_counting = false;
  return t_count - t_begin;
}

}  // namespace helix::testing
