// Where a level set has an inside: the domain ls2shape samples when none is given.
#pragma once

#include "field/field.h"
#include "math/domain.h"

namespace felt {

// An axis-aligned domain holding every point where `levelset` (positive inside) can be
// >= 0, found from its interval bounds: boxes that are certainly outside are dropped,
// the rest split, until the boxes are a 64th of what they span; that span, padded by
// two cells, is the domain. Its cells are those of the finest cache the level set reads
// (on that cache's own lattice when it is axis-aligned, so meshing reads the cache's
// values), or a 128th of the longest side where it reads none. Looked for within 10^4
// of the origin; throws felt::Error where the inside reaches that far (a plane, an
// inverted sphere, a cache with background >= 0) or where there is none.
Domain levelset_domain(const Field& levelset);

}  // namespace felt
