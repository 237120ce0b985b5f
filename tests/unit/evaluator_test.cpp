// Lowering and the batch evaluator: batching, shared roots, CSE, deep graphs.
#include <gtest/gtest.h>

#include <cstring>

#include "field/eval_batch.h"
#include "field/evaluate.h"
#include "field/ssa.h"
#include "noise/noise_fields.h"
#include "test_util.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {
namespace {

Field sample_field() {
  const Field x = identity();
  return sin(component(x, 0) * Field(3.0f)) * length(x) + fractal_sum(perlin(), 3, 1.5f, 2.0f, 0.5f);
}

TEST(Evaluator, AnyBatchingGivesTheSameBits) {
  const Field f = sample_field();
  const Tape prog = compile({f});
  const auto pts = test::random_points(1000, -2, 2);
  std::vector<float> xs, ys, zs;
  for (const Vec3& p : pts) {
    xs.push_back(p.x);
    ys.push_back(p.y);
    zs.push_back(p.z);
  }
  BatchEvaluator ev(prog);
  std::vector<float> all(pts.size());
  float* o = all.data();
  ev.eval(xs.data(), ys.data(), zs.data(), pts.size(), &o);
  // Odd-sized pieces, one point at a time, and in parallel all agree exactly.
  for (size_t chunk : {size_t(1), size_t(7), size_t(129), size_t(333)}) {
    std::vector<float> part(pts.size());
    for (size_t s = 0; s < pts.size(); s += chunk) {
      float* po = part.data() + s;
      ev.eval(xs.data() + s, ys.data() + s, zs.data() + s, std::min(chunk, pts.size() - s), &po);
    }
    EXPECT_EQ(std::memcmp(part.data(), all.data(), all.size() * sizeof(float)), 0) << "chunk " << chunk;
  }
  const std::vector<float> par = evaluate_points(prog, pts);
  EXPECT_EQ(std::memcmp(par.data(), all.data(), all.size() * sizeof(float)), 0);
}

// A short batch reads and computes only its own points (no padding: under ASan a read
// past these exactly-sized arrays fails), and the constants filled once when the
// evaluator was made hold for every later batch, whatever the batches before wrote.
TEST(Evaluator, ShortBatchesComputeOnlyTheirPointsAndConstantsHold) {
  const Field x = identity();
  const Field f = (component(x, 0) + Field(1.0f)) * Field(2.0f) + (component(x, 1) + Field(3.0f)) * Field(4.0f) +
                  sample_field() * Field(0.5f) - Field(7.0f);
  const Tape prog = compile({f, grad(f)});
  BatchEvaluator ev(prog);
  const auto pts = test::random_points(300, -2, 2, 5);
  for (size_t n : {size_t(1), size_t(3), size_t(129), size_t(300), size_t(2)}) {
    std::vector<float> xs(n), ys(n), zs(n);
    for (size_t i = 0; i < n; ++i) xs[i] = pts[i].x, ys[i] = pts[i].y, zs[i] = pts[i].z;
    std::vector<std::vector<float>> outs(prog.output_count(), std::vector<float>(n));
    std::vector<float*> o;
    for (auto& v : outs) o.push_back(v.data());
    ev.eval(xs.data(), ys.data(), zs.data(), n, o.data());
    for (size_t i = 0; i < n; ++i) {
      BatchEvaluator alone(prog);
      std::vector<float> one(prog.output_count());
      std::vector<float*> p1;
      for (float& v : one) p1.push_back(&v);
      alone.eval(&xs[i], &ys[i], &zs[i], 1, p1.data());
      for (size_t k = 0; k < one.size(); ++k) ASSERT_EQ(std::memcmp(&outs[k][i], &one[k], sizeof(float)), 0) << n;
    }
  }
}

TEST(Evaluator, OneAndTwoThreadsGiveTheSameBits) {
  const Tape prog = compile({sample_field(), grad(sample_field())});
  const auto pts = test::random_points(20000, -2, 2, 3);
  set_thread_count(1);
  const std::vector<float> one = evaluate_points(prog, pts);
  set_thread_count(2);
  const std::vector<float> two = evaluate_points(prog, pts);
  set_thread_count(0);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0);
}

TEST(Evaluator, RootsCompiledTogetherShareWork) {
  const Field f = sample_field();
  const Field g = f * f + Field(1.0f);
  const size_t alone = compile({f}).code.size() + compile({g}).code.size();
  const size_t together = compile({f, g}).code.size();
  EXPECT_LT(together, alone);
  EXPECT_LE(together, compile({g}).code.size() + 2);  // f is inside g: nothing new
}

TEST(Evaluator, ValueAndGradientShareOneNoiseEvaluation) {
  const Field n = perlin();
  const Tape p = compile({n, grad(n)});
  int noise_instructions = 0;
  for (const Instr& i : p.code) noise_instructions += i.op == TapeOp::Leaf;
  EXPECT_EQ(noise_instructions, 1);
  // The shared instruction gives the same value as a value-only program.
  for (const Vec3& q : test::random_points(50, -4, 4)) {
    const float alone = evaluate(n, q).scalar();
    const auto both = evaluate_points(p, {q});
    EXPECT_EQ(alone, both[0]);
  }
}

TEST(Evaluator, CommonSubexpressionsAreComputedOnce) {
  const Field x = identity();
  const Field a = sin(x * x) + cos(x * x);
  const Tape p = compile({a});
  int trig = 0, muls = 0;
  for (const Instr& i : p.code) {
    trig += i.op == TapeOp::Sin || i.op == TapeOp::Cos;
    muls += i.op == TapeOp::Mul;
  }
  EXPECT_EQ(trig, 2);
  EXPECT_EQ(muls, 3);  // x.x once
}

TEST(Evaluator, ConstantsFoldAwayInDerivatives) {
  // d/dx of 3x is the constant 3: no arithmetic left in the tape.
  const Field f = Field(3.0f) * component(identity(), 0);
  const Tape p = compile({grad(f)});
  for (const Instr& i : p.code) EXPECT_TRUE(i.op == TapeOp::Const) << tape_op_name(i.op);
  EXPECT_EQ(evaluate(grad(f), {1, 2, 3}).vector(), Vec3(3, 0, 0));
}

// x0*x1 and x1*x0 are two graph nodes but one SSA value, so their difference folds to 0
// after both were emitted: the dead-code pass removes the products and their inputs.
TEST(Evaluator, DeadCodeLeftByFoldingIsRemoved) {
  const Field x0 = component(identity(), 0), x1 = component(identity(), 1), x2 = component(identity(), 2);
  const Field f = sin(x0 * x1) - sin(x1 * x0) + x2;
  ASSERT_NE((x0 * x1).node(), (x1 * x0).node());
  const Tape t = compile({f});
  for (const Instr& i : t.code) {
    EXPECT_NE(i.op, TapeOp::Mul);
    EXPECT_NE(i.op, TapeOp::Sin);
  }
  ASSERT_EQ(t.code.size(), 1u);  // Input 2
  EXPECT_EQ(test::Probe(f).s(Vec3(0.3f, 0.7f, 0.25f)), 0.25f);
}

TEST(Evaluator, RegisterAllocationReusesRegisters) {
  Field f = component(identity(), 0);
  for (int i = 0; i < 200; ++i) f = sin(f) + Field(float(i));
  const Tape p = compile({f});
  EXPECT_GT(p.code.size(), 400u);
  EXPECT_LT(p.register_count, 8u);
  // Against a scalar evaluation of the same recurrence.
  float want = 0.25f;
  for (int i = 0; i < 200; ++i) want = std::sin(want) + float(i);
  EXPECT_EQ(evaluate(f, {0.25f, 0, 0}).scalar(), want);
}

TEST(Evaluator, NaNAndHugePositionsAreHarmless) {
  // Noise is documented as 0 at non-finite positions, and stays finite far away.
  const Field n = perlin() + worley();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(evaluate(n, {nan, 0, 0}).scalar(), 0.0f);
  EXPECT_EQ(evaluate(grad(n), {0, nan, 0}).vector(), Vec3(0, 0, 0));
  const Vec3 g = evaluate(grad(sample_field() + n), {1e30f, -1e30f, 3e38f}).vector();
  EXPECT_FALSE(std::isinf(g.x) && std::isinf(g.y) && std::isinf(g.z) && g.x == 0);
  EXPECT_TRUE(std::isfinite(evaluate(perlin(), {1e30f, -1e30f, 3e38f}).scalar()));
}

// A value names its instruction in 26 bits. Lowering's budget counts graph nodes, and
// with tens of gigabytes of memory limit it allowed programs past that: an internal
// assertion (abort) once, now an error naming the cure. The limit is lowered here so the
// test needs no 2^26 instructions; what a failed emit leaves must still be consistent.
TEST(Evaluator, ProgramsPastTheInstructionLimitAreAnErrorNotAnAbort) {
  SsaBuilder b(64);
  const SsaValue x = b.input(0);
  std::vector<SsaValue> made;
  try {
    for (int i = 1; i < 1000; ++i) made.push_back(b.op(TapeOp::Mul, x, b.constant(float(i))));
    FAIL() << "no error after " << b.code().size() << " instructions";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("too large to compile"), std::string::npos) << e.what();
  }
  EXPECT_EQ(b.code().size(), 64u);
  // Values already made are found again, not emitted anew.
  EXPECT_EQ(b.op(TapeOp::Mul, x, b.constant(1.0f)), made[0]);
  EXPECT_EQ(b.code().size(), 64u);
}

}  // namespace
}  // namespace felt
