// Pruned tapes (field/prune.h): every decision rule against the op's own definition at
// every value its bounds allow (signed zeros and NaN included), the tapes a CSG union
// gets near one of its shapes, and caches and renders that pruning leaves bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "field/eval_batch.h"
#include "field/evaluate.h"
#include "field/prune.h"
#include "field/region_bounds.h"
#include "field/scalar_ops.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "render/renderer.h"

namespace felt {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Values a bound allows: its ends, zeros of both signs and points between, NaN if flagged.
std::vector<float> values_in(const Bound& b) {
  std::vector<float> v;
  for (const float c : {b.v.lo, b.v.hi, 0.0f, -0.0f, 0.5f * (b.v.lo + b.v.hi), std::nextafter(b.v.lo, INFINITY),
                        std::nextafter(b.v.hi, -INFINITY)})
    if (b.v.lo <= c && c <= b.v.hi) v.push_back(c);
  if (b.nan) v.push_back(kNaN), v.push_back(-kNaN);
  return v;
}

float apply(TapeOp op, float a, float b, float c) {
  namespace s = scalar_ops;
  switch (op) {
    case TapeOp::Min: return s::min(a, b);
    case TapeOp::Max: return s::max(a, b);
    case TapeOp::Select: return s::select(a, b, c);
    case TapeOp::Abs: return s::abs(a);
    case TapeOp::Sign: return s::sign(a);
    case TapeOp::Mask: return s::mask(a);
    default: ADD_FAILURE(); return 0;
  }
}

float reduced(Choice choice, float a, float b, float c) {
  switch (choice) {
    case Choice::First: return a;
    case Choice::Second: return b;
    case Choice::Third: return c;
    case Choice::Negated: return -a;
    case Choice::Zero: return 0.0f;
    case Choice::One: return 1.0f;
    case Choice::MinusOne: return -1.0f;
    case Choice::Keep: break;
  }
  ADD_FAILURE();
  return 0;
}

TEST(Prune, EveryDecisionGivesTheOpsOwnBitsWhereverItsBoundsHold) {
  // Bounds around the edges the rules turn on: zero (both signs), touching intervals,
  // constants, NaN flags.
  std::vector<Bound> bounds;
  for (const Interval v : {Interval(0, 0), Interval(0, 1), Interval(-1, 0), Interval(1, 2), Interval(-2, -1),
                           Interval(2, 3), Interval(-1, 1), Interval(1, 1), Interval(-3, -2)})
    for (const bool nan : {false, true}) bounds.push_back({v, nan});
  int decided = 0;
  for (const TapeOp op : {TapeOp::Min, TapeOp::Max, TapeOp::Select, TapeOp::Abs, TapeOp::Sign, TapeOp::Mask})
    for (const Bound& a : bounds)
      for (const Bound& b : bounds)
        for (const Bound& c : {bounds[0], bounds[7]}) {
          const Choice choice = decide(op, a, b);
          if (choice == Choice::Keep) continue;
          ++decided;
          for (const float x : values_in(a))
            for (const float y : values_in(b))
              for (const float z : values_in(c))
                ASSERT_TRUE(same_bits(apply(op, x, y, z), reduced(choice, x, y, z)))
                    << tape_op_name(op) << " decided " << int(choice) << " at " << x << ", " << y << ", " << z;
        }
  EXPECT_GT(decided, 500);
  // And the rules that must not fire: |x| over [0, 1] may be |-0| = +0, not x.
  EXPECT_EQ(decide(TapeOp::Abs, {Interval(0, 1), false}, {}), Choice::Keep);
  // min's second operand needs both free of NaN: a NaN b makes b < a false.
  EXPECT_EQ(decide(TapeOp::Min, {Interval(2, 3), false}, {Interval(0, 1), true}), Choice::Keep);
  EXPECT_EQ(decide(TapeOp::Min, {Interval(2, 3), false}, {Interval(0, 1), false}), Choice::Second);
}

// A union of spheres along the x axis, as a script's loop builds it.
Field spheres(int n) {
  const Field x = identity();
  Field u;
  for (int i = 0; i < n; ++i) {
    const Field s = length(x - Field(Vec3(float(i) * 0.5f - 10, 0, 0))) - Field(0.2f);
    u = i == 0 ? s : min(u, s);
  }
  return u;
}

TEST(Prune, AUnionNearOneShapeKeepsOnlyThatShape) {
  const Field u = spheres(40);
  const Tape full = compile({u});
  // A box around the 7th sphere only.
  const Vec3 c(-6.5f, 0, 0);
  std::vector<Bound> out(1);
  std::vector<Choice> choices(full.code.size());
  make_box_evaluator(full)->eval({c.x - 0.1f, c.x + 0.1f}, {-0.1f, 0.1f}, {-0.1f, 0.1f}, out.data(), choices.data());
  const Tape pruned = prune(full, choices);
  EXPECT_LT(pruned.code.size() * 20, full.code.size()) << pruned.dump();
  // Same bits at points in the box, and pruning the pruned tape again over a smaller box.
  const auto a = make_point_evaluator(full), b = make_point_evaluator(pruned);
  for (uint32_t i = 0; i < 1000; ++i) {
    const float x = c.x - 0.1f + 0.2f * unit_float(hash32(3, i, 0)), y = -0.1f + 0.2f * unit_float(hash32(3, i, 1)),
                z = -0.1f + 0.2f * unit_float(hash32(3, i, 2));
    float va, vb;
    float* pa = &va;
    float* pb = &vb;
    a->eval(&x, &y, &z, 1, &pa);
    b->eval(&x, &y, &z, 1, &pb);
    ASSERT_TRUE(same_bits(va, vb)) << x << " " << y << " " << z;
  }
  PrunedTapes tapes;
  EXPECT_EQ(tapes.specialise(&full, std::vector<Choice>(full.code.size(), Choice::Keep)), &full);
  const Tape* kept = tapes.specialise(&full, choices);
  EXPECT_EQ(kept->code.size(), pruned.code.size());
  EXPECT_EQ(tapes.size(), 1u);
}

TEST(Prune, CachesAndRendersAreTheSameBitsWithAndWithout) {
  const Field density = Field(20.0f) * clamp(Field(-30.0f) * spheres(60), Field(0.0f), Field(1.0f));
  const Domain d({-10.5f, -0.5f, -0.5f}, {30, 1, 1}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  for (const Storage storage : {Storage::Dense, Storage::Sparse}) {
    GridOptions o;
    o.storage = storage;
    set_pruning_enabled(false);
    const GridRef full = sample_to_grid(density, d, 0.0f, Outside::Background, o);
    set_pruning_enabled(true);
    const GridRef pruned = sample_to_grid(density, d, 0.0f, Outside::Background, o);
    for (int64_t k = 0; k < d.cells()[2]; ++k)
      for (int64_t j = 0; j < d.cells()[1]; ++j)
        for (int64_t i = 0; i < d.cells()[0]; ++i)
          ASSERT_TRUE(same_bits(full->at(i, j, k), pruned->at(i, j, k))) << i << " " << j << " " << k;
  }
  RenderInputs in;
  in.density = density;
  in.emission = Field(Vec3(0.3f, 0.2f, 0.1f));
  RenderSettings s;
  s.bounds = Domain({-10.5f, -0.5f, -0.5f}, {10, 1, 1}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  s.step = 0.02f;
  s.shadows = Shadows::Grid;
  s.shadow_resolution = 24;
  Light sun;
  sun.direction = normalize(Vec3(-0.3f, -1, -0.5f));
  const Camera cam = Camera::perspective({-5.5f, 0.5f, 4}, {-5.5f, 0, 0}, {0, 1, 0}, 60, 160, 60);
  RenderStats with, without;
  const Image a = render(cam, in, {sun}, s, &with);
  set_pruning_enabled(false);
  const Image b = render(cam, in, {sun}, s, &without);
  set_pruning_enabled(true);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_GT(with.pruned_samples, with.samples / 2);
  EXPECT_EQ(without.pruned_samples, 0u);
}

}  // namespace
}  // namespace felt
