// The replaceable global allocation functions, counting against a thread's budget.
// Every form of operator new and delete is replaced, all on malloc/free, so pairs stay
// matched whoever allocated (and AddressSanitizer sees malloc and free throughout).
#include "util/allocation_budget.h"

#include <cstdlib>
#include <new>

namespace felt {

namespace {

struct Budget {
  bool active = false;
  bool exceeded = false;
  size_t left = 0;
};
thread_local Budget t_budget;

void* allocate(size_t n, size_t align) {
  if (t_budget.active) {
    if (n > t_budget.left) {
      t_budget.exceeded = true;
      return nullptr;
    }
    t_budget.left -= n;
  }
  if (n == 0) n = 1;
  if (align <= alignof(std::max_align_t)) return std::malloc(n);
  return std::aligned_alloc(align, (n + align - 1) / align * align);
}

void* allocate_or_throw(size_t n, size_t align) {
  for (;;) {
    if (void* p = allocate(n, align)) return p;
    if (t_budget.exceeded) throw std::bad_alloc();
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

AllocationBudget::AllocationBudget(size_t bytes) { t_budget = {true, false, bytes}; }
AllocationBudget::~AllocationBudget() { t_budget = {}; }
bool AllocationBudget::exceeded() const { return t_budget.exceeded; }

}  // namespace felt

using felt::allocate;
using felt::allocate_or_throw;

void* operator new(size_t n) { return allocate_or_throw(n, 0); }
void* operator new[](size_t n) { return allocate_or_throw(n, 0); }
void* operator new(size_t n, std::align_val_t a) { return allocate_or_throw(n, size_t(a)); }
void* operator new[](size_t n, std::align_val_t a) { return allocate_or_throw(n, size_t(a)); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0); }
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return allocate(n, size_t(a)); }
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return allocate(n, size_t(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
