// A bound on what one thread allocates while a library parses untrusted bytes.
#pragma once

#include <cstddef>

namespace felt {

// While an AllocationBudget lives, `operator new` on its thread throws std::bad_alloc
// once the bytes allocated since it began would exceed `bytes`. OpenVDB believes the
// counts and lengths it reads, so a corrupt file can ask for any amount; under a budget
// sized from the file, that ends in one bad_alloc instead of exhausting the machine.
// Budgets do not nest (an inner one replaces the outer until it ends).
class AllocationBudget {
 public:
  explicit AllocationBudget(size_t bytes);
  ~AllocationBudget();
  AllocationBudget(const AllocationBudget&) = delete;
  AllocationBudget& operator=(const AllocationBudget&) = delete;
  // Whether an allocation was refused during this budget.
  bool exceeded() const;
};

}  // namespace felt
