#include "allocation_counter.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
// Trivial thread-locals in the executable: initial-exec TLS, so touching them from inside
// malloc cannot itself allocate.
thread_local bool t_counting = false;
thread_local long t_count = 0;

inline void note_allocation() {
  if (t_counting) ++t_count;
}

}  // namespace

// A sanitizer's allocator must serve every allocation, since its redzones and shadow memory
// are how it finds heap errors, and its runtime frees what its interceptors allocated: under
// AddressSanitizer or ThreadSanitizer nothing is replaced and the sanitizer's allocation hook
// counts instead. Elsewhere malloc and operator new are replaced and forward to glibc.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HELIX_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define HELIX_SANITIZER_ALLOCATOR 1
#endif
#endif

#ifdef HELIX_SANITIZER_ALLOCATOR
// sanitizer/allocator_interface.h, which GCC does not install; libasan and libtsan export it.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_sanitizer_malloc(const volatile void*, size_t) { note_allocation(); }
void on_sanitizer_free(const volatile void*) {}
// Installed before main, before any test counts.
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_sanitizer_malloc, on_sanitizer_free);
}  // namespace
#else
// glibc's real allocator entry points: our malloc forwards to them.
extern "C" void* __libc_malloc(size_t size);
extern "C" void* __libc_calloc(size_t n, size_t size);
extern "C" void* __libc_realloc(void* p, size_t size);
extern "C" void __libc_free(void* p);

namespace {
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

#endif  // HELIX_SANITIZER_ALLOCATOR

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
