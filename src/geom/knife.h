// Knife cutting (ch. 5): the pieces that knives (level sets whose zero set is the blade)
// carve a level set into, and the connected parts of a shape.
#pragma once

#include <cstdint>
#include <vector>

#include "field/field.h"
#include "geom/mesh.h"
#include "math/domain.h"

namespace felt {

// Whether `levelset` is >= 0 at some cell centre of `region`: boxes of cells its
// interval bounds prove negative are skipped, and only boxes of at most 64 cells that
// they cannot are evaluated at their centres. Exact at the region's resolution: a
// piece thinner than a cell between centres is empty.
bool has_inside(const Field& levelset, const Domain& region);

enum class CutForm {
  Min,      // min(l0, s_1 k_1, ..., s_N k_N): a distance wherever the pieces' are
  Product,  // the notes' eq. 5.3, applied knife by knife: (outside + inside s k) l
};

struct CutStats {
  int64_t patterns = 0;  // 2^N sign patterns
  int64_t pieces = 0;    // non-empty ones returned
  int64_t tested = 0;    // emptiness tests run (a pruned prefix saves its completions')
};

// The level sets of the non-empty pieces of `l0` cut by `knives`, one per sign pattern.
// Patterns are tried as a tree, knife by knife (the knives that cut l0 most unevenly
// first, which prunes most), + side before -: a partial piece with no inside prunes all
// its completions, and no empty piece is ever returned. The pieces come in the order of
// that tree.
// prune = false returns all 2^N patterns' level sets, empty ones included (to measure
// what pruning saves).
std::vector<Field> knife_cut(const Field& l0, const std::vector<Field>& knives, const Domain& region, CutForm form,
                             CutStats* stats = nullptr, bool prune = true);

// The connected parts of a mesh (triangles sharing vertices), largest first; per-vertex
// attributes go with their vertices.
std::vector<Mesh> mesh_components(const Mesh& mesh);

}  // namespace felt
