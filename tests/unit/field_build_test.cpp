// field/: graph construction, hash-consing, type rules and simplification.
#include <gtest/gtest.h>

#include "field/field.h"
#include "field/print.h"
#include "field/tape.h"
#include "noise/noise_fields.h"
#include "test_util.h"
#include "util/error.h"

namespace felt {
namespace {

TEST(FieldBuild, EqualExpressionsAreOneNode) {
  const Field x = identity();
  const Field a = sqrt(x * x) + Field(1.0f);
  const Field b = sqrt(x * x) + Field(1.0f);
  EXPECT_EQ(a.node(), b.node());
  EXPECT_NE((sqrt(x * x) + Field(2.0f)).node(), a.node());
  // Building it again creates no new nodes.
  const size_t before = Node::live_count();
  const Field c = sqrt(x * x) + Field(1.0f);
  EXPECT_EQ(Node::live_count(), before);
  EXPECT_EQ(c.node(), a.node());
}

TEST(FieldBuild, NodesAreFreedWhenUnreferenced) {
  const size_t before = Node::live_count();
  {
    Field f = identity();
    for (int i = 0; i < 100; ++i) f = f + Field(float(i) + 0.5f) * f;
  }
  EXPECT_EQ(Node::live_count(), before);
}

TEST(FieldBuild, TypesFollowTheNotes) {
  const Field x = identity();
  EXPECT_EQ((x * x).type(), FieldType::Scalar);  // inner product
  EXPECT_EQ((Field(2.0f) * x).type(), FieldType::Vector);
  const Field m = grad(x);
  EXPECT_EQ(m.type(), FieldType::Matrix);
  EXPECT_EQ((m * x).type(), FieldType::Vector);
  EXPECT_EQ((x * m).type(), FieldType::Vector);
  EXPECT_EQ((x * m * x).type(), FieldType::Scalar);  // B*M*B of nacelle
  EXPECT_EQ((m * m).type(), FieldType::Matrix);
  EXPECT_EQ(det(m).type(), FieldType::Scalar);
  EXPECT_EQ(compose(m, x).type(), FieldType::Matrix);
}

TEST(FieldBuild, TypeErrorsNameBothTypes) {
  const Field x = identity();
  try {
    (void)(x + Field(1.0f));
    FAIL() << "no error";
  } catch (const Error& e) { EXPECT_STREQ(e.what(), "cannot add vectorfield and scalarfield"); }
  EXPECT_THROW((void)(Field(1.0f) / x), Error);
  EXPECT_THROW((void)sqrt(x), Error);
  EXPECT_THROW((void)grad(grad(x)), Error);  // grad of a matrixfield
  EXPECT_THROW((void)compose(x, Field(1.0f)), Error);
  EXPECT_THROW((void)component(x, 3), Error);
  EXPECT_THROW((void)(Field() + x), Error);
}

TEST(FieldBuild, SimplificationsKeepGraphsSmall) {
  const Field x = identity();
  const Field s = length(x);
  EXPECT_EQ((s + Field(0.0f)).node(), s.node());
  EXPECT_EQ((Field(1.0f) * s).node(), s.node());
  EXPECT_TRUE((Field(0.0f) * s).node()->is_constant_value(0));
  EXPECT_EQ((-(-s)).node(), s.node());
  EXPECT_TRUE((s - s).node()->is_constant_value(0));
  EXPECT_EQ(compose(s, x).node(), s.node());  // compose with identity
  EXPECT_EQ(compose(x, s * x).node(), (s * x).node());
  EXPECT_TRUE(compose(Field(3.0f), x * Field(2.0f)).node()->is_constant_value(3));
  EXPECT_EQ(make_vector(component(x, 0), component(x, 1), component(x, 2)).node(), x.node());
  EXPECT_TRUE((Field(2.0f) + Field(3.0f)).node()->is_constant_value(5));
  // Derivatives of position-independent fields vanish at build time.
  EXPECT_TRUE(grad(Field(4.0f)).node()->is_constant_value(0));
}

TEST(FieldBuild, BuildersAreConstantTime) {
  // A long chain builds one node per step: no copying of subgraphs.
  const Field u = noisy_velocity(perlin(), {0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f});
  const size_t before = Node::live_count();
  Field rho = length(identity());
  for (int i = 0; i < 1000; ++i) rho = advect(rho, u, Field(0.01f));
  const size_t grown = Node::live_count() - before;
  EXPECT_LE(grown, 1000u * 6);  // identity - dt*u and compose: a handful of nodes per step
  EXPECT_GE(rho.node()->depth(), 1000u);
}

TEST(FieldBuild, DumpsGraphAndTape) {
  const Field f = sqrt(identity() * identity());
  const std::string g = dump_graph({f});
  EXPECT_NE(g.find("Sqrt"), std::string::npos);
  EXPECT_NE(g.find("Identity"), std::string::npos);
  const std::string t = compile({f}).dump();
  EXPECT_NE(t.find("Sqrt"), std::string::npos);
  EXPECT_NE(t.find("outputs:"), std::string::npos);
}

TEST(FieldBuild, VeryDeepGraphsCompileWithoutOverflowingTheStack) {
  Field f = component(identity(), 0);
  const Field u = Field(Vec3(0.001f, 0, 0));
  for (int i = 0; i < 100000; ++i) f = advect(f, u, Field(1.0f));
  // x advected by a constant velocity: x - 100000 * 0.001 = x - 100.
  EXPECT_NEAR(evaluate(f, {1, 0, 0}).scalar(), -99.0f, 0.05f);
}

}  // namespace
}  // namespace felt
