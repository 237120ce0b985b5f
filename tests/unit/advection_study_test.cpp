// The advection study (examples/enright.felt): Enright's deformation test and Zalesak's
// rotating notched sphere, run through the library's schemes and measured by the script
// itself (volume kept, symmetric difference, density L2), and the reversibility of a
// gridless chain. At FELT_TEST_SIZE=full these are the studies of docs/fluids.md, at its
// sizes and asserting its figures (label `study`, scripts/studies.sh); at small, their
// reduced forms in CI assert the same properties with the bounds measured at that size
// (docs/testing.md says why each still means something there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "lang/driver.h"
#include "test_paths.h"
#include "test_util.h"

namespace felt {
namespace {

const bool kFull = test::full_size();

struct Measures {
  double volume = NAN, symdiff = NAN, l2 = NAN;
};

std::string source(const std::string& rel) {
  std::ifstream f(std::string(FELT_SOURCE_DIR) + "/" + rel);
  std::stringstream text;
  text << f.rdbuf();
  return text.str();
}

// Runs the study with --set overrides; returns its three measures.
Measures study(const std::map<std::string, std::string>& set) {
  lang::ScriptOptions o;
  o.overrides = set;
  std::ostringstream out, err;
  EXPECT_EQ(lang::run_script_text("examples/enright.felt", source("examples/enright.felt"), o, out, err), 0)
      << err.str();
  Measures m;
  std::stringstream s(out.str());
  for (std::string name; s >> name;) {
    if (name == "volume") s >> m.volume;
    else if (name == "symdiff") s >> m.symdiff;
    else if (name == "l2") s >> m.l2;
  }
  return m;
}

// The deformation stretches the sphere into a sheet and brings it back. SELMA's map,
// cached each step without error compensation, loses the sphere at any size (more
// volume changed than the sphere has: symmetric difference over 1); SELMA-2 keeps its
// volume and its place, the closer the finer the cells. Measured (volume / symmetric
// difference / L2): at 100^3 and 600 steps selma2 0.974 / 0.144 / 0.331, selma 1.138 /
// 1.690 / 1.294 (docs/fluids.md); at 32^3 and 192 steps, where the sphere is 10 cells
// across and the sheet under-resolved, selma2 1.083 / 0.471 / 0.593, selma 1.431 /
// 2.431 / 1.555.
TEST(AdvectionStudy, Selma2KeepsEnrightsSphereWhereSelmaLosesIt) {
  struct Bounds {
    const char* cells;
    double volume_error, symdiff, l2;
  };
  const Bounds b = kFull ? Bounds{"100", 0.03, 0.15, 0.35} : Bounds{"32", 0.10, 0.50, 0.62};
  const Measures s2 = study({{"method", "selma2"}, {"cells", b.cells}});
  const Measures s1 = study({{"method", "selma"}, {"cells", b.cells}});
  std::printf("Enright %s^3: selma2 %.4f / %.4f / %.4f, selma %.4f / %.4f / %.4f\n", b.cells, s2.volume, s2.symdiff,
              s2.l2, s1.volume, s1.symdiff, s1.l2);
  EXPECT_NEAR(s2.volume, 1.0, b.volume_error);
  EXPECT_LE(s2.symdiff, b.symdiff);
  EXPECT_LE(s2.l2, b.l2);
  EXPECT_GT(s1.symdiff, 1.0);
  // The error-compensated map misplaces several times less, and keeps the volume far
  // better, at any size.
  EXPECT_LT(s2.symdiff * 2, s1.symdiff);
  EXPECT_LT(s2.l2, s1.l2);
  EXPECT_LT(std::fabs(s2.volume - 1) * 3, std::fabs(s1.volume - 1));
}

// The map of a rotation is affine, cached exactly by an extrapolating map cache: only the
// time step's error is left, under a hundredth of a cell, at 64^3 (192 steps) as at 40^3
// (120 steps, the slot two cells wide). Semi-Lagrangian advection of the level set
// itself rounds the notch away (symmetric difference 0.72 at 100^3; at 40^3 the whole
// sphere is gone, 1.0). The map's displacement read as 0 beyond the region instead
// (selma-background) is wrong by the rotation so far there, and the error creeps in:
// the sphere comes back 23% too big at 64^3 / 192 steps, 95% at 40^3 / 120, 25% at
// 48^3 / 288 (docs/fluids.md).
TEST(AdvectionStudy, ZalesaksSphereTurnsOnceExactlyWithExtrapolatedMaps) {
  const std::string cells = kFull ? "64" : "40", steps = kFull ? "192" : "120";
  for (const char* method : {"selma", "selma2"}) {
    const Measures m = study({{"flow", "rotation"}, {"method", method}, {"cells", cells}, {"steps", steps}});
    std::printf("Zalesak %s^3: %s %.4f / %.4f / %.4f\n", cells.c_str(), method, m.volume, m.symdiff, m.l2);
    EXPECT_NEAR(m.volume, 1.0, 3e-3) << method;
    EXPECT_LE(m.symdiff, 3e-3) << method;
    EXPECT_LE(m.l2, 0.03) << method;
  }
  const Measures sl = study({{"flow", "rotation"}, {"method", "sl"}, {"cells", cells}, {"steps", steps}});
  std::printf("Zalesak %s^3: sl %.4f / %.4f / %.4f\n", cells.c_str(), sl.volume, sl.symdiff, sl.l2);
  EXPECT_GT(sl.symdiff, 0.2);
  const Measures bg = study({{"flow", "rotation"}, {"method", "selma-background"}, {"cells", cells}, {"steps", steps}});
  std::printf("Zalesak %s^3: selma-background %.4f / %.4f / %.4f\n", cells.c_str(), bg.volume, bg.symdiff, bg.l2);
  EXPECT_GT(bg.volume, 1.2);
  EXPECT_GT(bg.symdiff, 0.2);
}

// Time reversal: the deformation flow runs backwards in its second half, so the exact
// map at T is the identity; a gridless chain of midpoint steps returns to x with an
// error of at least second order in the step (the chain composes the flow exactly; only
// the time stepping errs). Measured: halving the step divides the error by 8.4 (the
// flow's symmetry in time cancels the leading term).
TEST(AdvectionStudy, GridlessChainsReturnWithSecondOrderError) {
  const std::string script = R"(
param int n = 24;
float pi = 3.14159265;
scalarfield x = identity()[0];
scalarfield y = identity()[1];
scalarfield z = identity()[2];
vectorfield shape = (2 * sin(pi*x)^2 * sin(2*pi*y) * sin(2*pi*z),
                     -sin(2*pi*x) * sin(pi*y)^2 * sin(2*pi*z),
                     -sin(2*pi*x) * sin(2*pi*y) * sin(pi*z)^2);
float dt = 3.0 / n;
vectorfield X = identity();
for (int step = 0; step < n; step++)
    X = compose(X, footpoint(cos(pi * (step + 0.5) * dt / 3) * shape, dt));
domain probe((0.2, 0.2, 0.2), (0.3, 0.3, 0.3), (0, 0, 0), 0.05);
print("error", maximum(length(X - identity()), probe));
)";
  auto error = [&](int n) {
    lang::ScriptOptions o;
    o.overrides["n"] = std::to_string(n);
    std::ostringstream out, err;
    EXPECT_EQ(lang::run_script_text("reverse.felt", script, o, out, err), 0) << err.str();
    std::stringstream s(out.str());
    std::string name;
    double e = NAN;
    s >> name >> e;
    return e;
  };
  const double e1 = error(60), e2 = error(120);
  EXPECT_LT(e2, 2e-3);
  EXPECT_GT(e1 / e2, 3.5);
}

// Eq. 7.4 through a simulation's saved frames: a gridless chain over 60 velocity files
// holds each frame's grid once (memory grows by the grids' size, nothing more) and
// gives the same bits as the chain over the grids that were written.
class VelocitySequence : public test::ScratchTest {};

TEST_F(VelocitySequence, GridlessChainsOverVdbFramesHoldOnlyTheGrids) {
  const std::string script = R"(
param string dir = ".";
domain region((-1, -1, -1), (2, 2, 2), (0, 0, 0), 2.0 / 48);
int frames = 60;
float dt = 0.02;
vector p = (0.1, 0.2, 0.3);
for (int f = 1; f <= frames; f++) {
    vectorcache v(region);
    cachewrite( v, 2 * noisyvelocity(perlin(seed = f)) );
    writecache( v, dir + "/vel.%04d.vdb", frame = f );
}
float before = residentmemory();
scalarfield density = sphere((0, 0, 0), 0.5);
for (int f = 1; f <= frames; f++)
    density = advect( density, cacheread(readvectorcache(dir + "/vel.%04d.vdb", "vel", frame = f)), dt );
float moved = evaluate(density, p);
print("grown", residentmemory() - before);
scalarfield direct = sphere((0, 0, 0), 0.5);
for (int f = 1; f <= frames; f++) {
    vectorcache v(region);
    cachewrite( v, 2 * noisyvelocity(perlin(seed = f)) );
    direct = advect( direct, cacheread(v), dt );
}
print("same", moved == evaluate(direct, p), moved != evaluate(sphere((0, 0, 0), 0.5), p));
)";
  lang::ScriptOptions o;
  o.overrides["dir"] = dir_.string();
  std::ostringstream out, err;
  ASSERT_EQ(lang::run_script_text("sequence.felt", script, o, out, err), 0) << err.str();
  std::stringstream s(out.str());
  std::string word, same, moved;
  double grown = NAN;
  s >> word >> grown >> word >> same >> moved;
  EXPECT_EQ(same, "true");
  EXPECT_EQ(moved, "true");
  const double grids = 60.0 * 48 * 48 * 48 * 3 * 4 / (1024.0 * 1024.0);  // MiB
  // Measured: 76.0 MiB for 75.9 MiB of grids. Sanitizers keep freed memory in
  // quarantine, so resident memory says nothing there (a property of the build, not of
  // the test's size).
  if (!test::kSanitizerBuild) {
    EXPECT_GT(grown, 0.9 * grids) << out.str();
    EXPECT_LT(grown, 1.1 * grids + 8) << out.str();
  }
}

}  // namespace
}  // namespace felt
