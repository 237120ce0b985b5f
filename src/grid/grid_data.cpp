// Dense grid allocation with the memory-limit check.
#include "grid/grid_data.h"

#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

GridData::GridData(const Domain& domain, int components, float background)
    : domain_(domain), components_(components), background_(background),
      to_index_(domain.world_to_index()) {
  FELT_ASSERT(components == 1 || components == 3 || components == 9);
  const double count = double(domain.cell_count()) * components;
  const char* kind = components == 1 ? "scalarcache" : (components == 3 ? "vectorcache" : "matrixcache");
  check_allocation(count * sizeof(float), std::string("a ") + kind + " over " + domain.describe());
  values_.assign(size_t(count), background);
}

}  // namespace felt
