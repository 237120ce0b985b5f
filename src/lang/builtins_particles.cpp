// Builtins of particles: sets and their files, attributes, advection, particle fields
// and wisps.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "field/evaluate.h"
#include "grid/cache.h"
#include "lang/builtin_kinds.h"
#include "lang/builtins.h"
#include "math/hash_rng.h"
#include "particles/particle_field.h"
#include "particles/particle_io.h"
#include "particles/wisps.h"
#include "util/error.h"
#include "util/memory_limit.h"

namespace felt::lang {

namespace {

using namespace kinds;

Value particles(ParticleSet p) { return Value(ParticlesRef(std::make_shared<ParticleSet>(std::move(p)))); }

std::vector<float> floats(const Value& array) {
  if (const auto* plain = array.as_array()->floats()) return *plain;
  std::vector<float> out;  // an array a host made before its element type was known
  for (const Value& v : *array.as_array()) out.push_back(v.as_float());
  return out;
}

std::vector<Vec3> vectors(const Value& array) {
  if (const auto* plain = array.as_array()->vectors()) return *plain;
  std::vector<Vec3> out;
  for (const Value& v : *array.as_array()) out.push_back(v.as_vector());
  return out;
}

template <class T>
Value array_of(std::vector<T> values) {
  return Value(std::make_shared<Array>(std::move(values)));
}

// A field's values at the particles: component-major, as evaluate_points gives them.
std::vector<float> at_particles(const Field& f, const ParticleSet& p) {
  return evaluate_points(compile({f}), p.positions);
}

std::vector<Vec3> vectors_at_particles(const Field& f, const ParticleSet& p) {
  const std::vector<float> v = at_particles(f, p);
  const size_t n = p.count();
  std::vector<Vec3> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = Vec3(v[i], v[n + i], v[2 * n + i]);
  return out;
}

// A radius given is used as given: 0, negative or NaN is an error, not a silent fall
// back to the attribute (0 is what the particle functions read as "use the attribute").
float radius_arg(const CallArgs& a, const char* who) {
  if (!a.given("radius")) return 0.0f;
  const float r = a.number("radius");
  if (!(r > 0 && std::isfinite(r))) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", double(r));
    throw Error(std::string(who) + ": radius must be a finite number > 0, got " + text +
                " (leave it out to use the particles' radius attribute)");
  }
  return r;
}

// The field of one attribute, checked to be of the kind the builtin makes.
Field attribute_field(const CallArgs& a, bool vector, const char* who) {
  const ParticleSet& p = a.particles("particles");
  const std::string& name = a.string("attribute");
  if (vector && !p.vectors.count(name)) {
    if (!p.scalars.count(name)) p.vector(name);  // throws, naming what the particles have
    throw Error("attribute '" + name + "' is a scalar: use particlefield");
  }
  if (!vector && p.vectors.count(name)) throw Error("attribute '" + name + "' is a vector: use particlevectorfield");
  return particle_field(p, name, radius_arg(a, who));
}

WispParams wisp_params(const CallArgs& a) {
  WispParams w;
  w.children = a.integer("numchildren");
  w.octaves = a.number("octaves"), w.freq = a.number("freq"), w.fjump = a.number("fjump"), w.rough = a.number("rough");
  w.clump = a.number("clump"), w.amplitude = a.number("amplitude");
  w.levy = a.number("levy"), w.levyalpha = a.number("levyalpha"), w.corr = a.number("corr");
  w.seed = uint32_t(a.integer("seed"));
  w.validate();
  return w;
}

std::vector<Param> wisp_params_list(std::vector<Param> first, Value children) {
  for (Param q : {optional_param("numchildren", I, children), optional_param("octaves", F, 3.0),
                  optional_param("rough", F, 0.5), optional_param("freq", F, 1.0), optional_param("fjump", F, 2.0),
                  optional_param("clump", F, 1.0), optional_param("amplitude", F, 0.5), optional_param("levy", F, 0.0),
                  optional_param("levyalpha", F, 1.5), optional_param("corr", F, 0.0),
                  optional_param("seed", I, int64_t(0)), unset_param("radius", F, "each guide's radius attribute")})
    first.push_back(q);
  return first;
}

const char* kWispDetails =
    "Each guide spawns numchildren children (Tessendorf's FSPN wisps; docs/particles.md). Child i of a guide:\n"
    "  d     a direction on the unit sphere; consecutive children step from the previous one with a cosine\n"
    "        uniform on [2 corr - 1, 1] (mean corr; corr = 0: independent), in walks of 4096 children\n"
    "  r     |1 + FS1(d)|^clump + levy (U^(-1/levyalpha) - 1), U uniform: FS1 a fractal sum of Perlin noise\n"
    "        (octaves, freq, fjump, rough), the second term a heavy-tailed (Pareto, index levyalpha) jump\n"
    "  x     centre + radius r d, then displaced by amplitude radius FS2(x / radius), a vector fractal sum\n"
    "The guide's attributes: radius (its sphere; radius = R for all), density (its children's mean density\n"
    "over the sphere, default 1), id (its random numbers and noise, default its index). Children are never\n"
    "stored: they come from counter-based random numbers, in parallel, and are splatted trilinearly in 64-bit\n"
    "fixed point, so the grid has the same bits on any number of threads.";

}  // namespace

void register_particle_builtins(Registry& r) {
  {
    Builtin& b =
        r.add("particles", "a particle set: particles(positions), or the vertices of a shape with their attributes");
    add_overload(b, {param("positions", Type(V, true))}, P, [](const CallArgs& a) {
      ParticleSet p;
      p.positions = vectors(a.get("positions"));
      p.validate();
      return particles(std::move(p));
    });
    add_overload(b, {param("shape", SH)}, P, [](const CallArgs& a) {
      ParticleSet p;
      p.positions = a.shape("shape").vertices;
      for (const auto& [name, values] : a.shape("shape").attributes) p.scalars[name] = values;
      return particles(std::move(p));
    });
  }
  add_overload(
      r.add("scatterparticles", "count particles uniformly at random in a domain (the same seed, the same points)"),
      {param("domain", D), param("count", I), optional_param("seed", I, int64_t(0))}, P, [](const CallArgs& a) {
        const int64_t n = a.integer("count");
        if (n < 0 || n > (int64_t(1) << 32)) throw Error("scatterparticles: count must be between 0 and 2^32");
        check_allocation(double(n) * 12, std::to_string(n) + " particles");
        const Domain& d = a.domain("domain");
        const uint32_t seed = uint32_t(a.integer("seed"));
        ParticleSet p;
        p.positions.resize(size_t(n));
        for (int64_t i = 0; i < n; ++i) {
          const uint32_t h = hash32(seed, uint32_t(i), uint32_t(uint64_t(i) >> 32));
          p.positions[size_t(i)] =
              d.to_world(Vec3(unit_float(hash32(h, 1)) * d.lengths().x, unit_float(hash32(h, 2)) * d.lengths().y,
                              unit_float(hash32(h, 3)) * d.lengths().z));
        }
        return particles(std::move(p));
      });
  {
    Builtin& b = r.add("readparticles",
                       "load particles from a .ply file or an OpenVDB point grid (.vdb, the first or the named grid)");
    add_overload(b, {param("path", S), optional_param("grid", S, std::string())}, P,
                 [](const CallArgs& a) { return particles(read_particles(a.string("path"), a.string("grid"))); });
  }
  {
    Builtin& b = r.add("writeparticles",
                       "save particles as .ply vertices or an OpenVDB point grid (.vdb, Houdini's attribute names)");
    b.details =
        ".ply: x y z, scalar attributes as float properties, a vector attribute a as a_x a_y a_z.\n"
        ".vdb: a PointDataGrid named `grid`; radius, velocity and color are written as Houdini's pscale, v and Cd\n"
        "(and read back as FELT's names); felt_order keeps the particles' order through the grid's voxels.";
    add_overload(b, {param("particles", P), param("path", S), optional_param("grid", S, std::string("points"))}, VOID,
                 [](const CallArgs& a) {
                   write_particles(a.output_path(a.string("path")), a.particles("particles"), a.string("grid"));
                   return Value();
                 });
  }
  add_overload(r.add("count", "number of particles"), {param("particles", P)}, I,
               [](const CallArgs& a) { return Value(int64_t(a.particles("particles").count())); });
  add_overload(r.add("positions", "the particles' positions"), {param("particles", P)}, Type(V, true),
               [](const CallArgs& a) { return array_of(a.particles("particles").positions); });
  add_overload(r.add("scalarattribute", "the values of a scalar attribute of particles"),
               {param("particles", P), param("name", S)}, Type(F, true),
               [](const CallArgs& a) { return array_of(a.particles("particles").scalar(a.string("name"))); });
  add_overload(r.add("vectorattribute", "the values of a vector attribute of particles"),
               {param("particles", P), param("name", S)}, Type(V, true),
               [](const CallArgs& a) { return array_of(a.particles("particles").vector(a.string("name"))); });
  add_overload(r.add("hasattribute", "whether particles carry an attribute"), {param("particles", P), param("name", S)},
               Kind::Bool, [](const CallArgs& a) { return Value(a.particles("particles").has(a.string("name"))); });
  {
    Builtin& b = r.add(
        "setattribute",
        "a copy of a shape or of particles carrying a named attribute: one value each, or a field's values at them");
    auto set = [&](Type values, bool vector, bool field) {
      add_overload(b, {param("particles", P), param("attribute", S), param("values", values)}, P,
                   [vector, field](const CallArgs& a) {
                     ParticleSet p = a.particles("particles");
                     const std::string& name = a.string("attribute");
                     if (vector)
                       p.set_vector(name,
                                    field ? vectors_at_particles(a.field("values"), p) : vectors(a.get("values")));
                     else p.set_scalar(name, field ? at_particles(a.field("values"), p) : floats(a.get("values")));
                     return particles(std::move(p));
                   });
    };
    set(Type(F, true), false, false);
    set(Type(V, true), true, false);
    set(SF, false, true);
    set(VF, true, true);
  }
  {
    Builtin& b = r.add("filter",
                       "the particles where a field is positive at their position, or whose entry of keep is positive");
    add_overload(b, {param("particles", P), param("keep", SF)}, P, [](const CallArgs& a) {
      const ParticleSet& p = a.particles("particles");
      const std::vector<float> v = at_particles(a.field("keep"), p);
      std::vector<bool> keep(p.count());
      for (size_t i = 0; i < keep.size(); ++i) keep[i] = v[i] > 0;
      return particles(p.subset(keep));
    });
    add_overload(b, {param("particles", P), param("keep", Type(F, true))}, P, [](const CallArgs& a) {
      const ParticleSet& p = a.particles("particles");
      const std::vector<float> v = floats(a.get("keep"));
      if (v.size() != p.count())
        throw Error("filter: keep has " + std::to_string(v.size()) + " entries for " + std::to_string(p.count()) +
                    " particles");
      std::vector<bool> keep(p.count());
      for (size_t i = 0; i < keep.size(); ++i) keep[i] = v[i] > 0;
      return particles(p.subset(keep));
    });
  }
  {
    Builtin& b = r.add(
        "advect", "advect(A, u, dt) = compose(A, identity() - dt * u), eq. 6.4; advect(particles, u, dt) moves them");
    add_overload(
        b, {param("particles", P), param("u", VF), param("dt", F), optional_param("scheme", S, std::string("euler"))},
        P, [](const CallArgs& a) {
          ParticleSet p = a.particles("particles");
          const Field& u = a.field("u");
          const Field dt(a.number("dt"));
          const std::string& scheme = a.string("scheme");
          // Each scheme's step as one field, evaluated at the particles: x + dt u(x), the
          // midpoint rule, or classical Runge-Kutta.
          const Field x = identity();
          Field step;
          if (scheme == "euler") {
            step = x + dt * u;
          } else if (scheme == "rk2") {
            step = x + dt * compose(u, x + Field(0.5f * a.number("dt")) * u);
          } else if (scheme == "rk4") {
            const Field h(0.5f * a.number("dt"));
            const Field k1 = u, k2 = compose(u, x + h * k1), k3 = compose(u, x + h * k2), k4 = compose(u, x + dt * k3);
            step = x + Field(a.number("dt") / 6) * (k1 + Field(2.0f) * k2 + Field(2.0f) * k3 + k4);
          } else {
            throw Error("advect: scheme must be \"euler\", \"rk2\" or \"rk4\", got \"" + scheme + "\"");
          }
          p.positions = vectors_at_particles(step, p);
          p.validate();
          return particles(std::move(p));
        });
  }
  {
    Builtin& b =
        r.add("particlefield",
              "the sum of smooth compact kernels, one per particle, weighted by a scalar attribute: a scalarfield");
    b.details =
        "particlefield(particles, attribute = \"density\", radius): sum_p a_p K(|x - x_p| / r_p), K(s) = (1 - s^2)^3 "
        "for\n"
        "s < 1 (1 at a particle, so overlapping particles add), r_p each particle's radius attribute or `radius`.\n"
        "Gridless: a spatial index answers each point; exact gradient and Hessian; interval bounds skip empty\n"
        "space. Particles without a density attribute count 1 each. Its integral is particlemass(...).\n"
        "Rasterised: rasterize(particles, domain, ...), or cachewrite of this field.";
    add_overload(b,
                 {param("particles", P), optional_param("attribute", S, std::string("density")),
                  unset_param("radius", F, "each particle's radius attribute")},
                 SF, [](const CallArgs& a) { return Value(attribute_field(a, false, "particlefield")); });
  }
  add_overload(r.add("particlevectorfield",
                     "the kernel sum of a vector attribute of particles (as particlefield): a vectorfield"),
               {param("particles", P), optional_param("attribute", S, std::string("velocity")),
                unset_param("radius", F, "each particle's radius attribute")},
               VF, [](const CallArgs& a) { return Value(attribute_field(a, true, "particlevectorfield")); });
  add_overload(r.add("particlemass", "the integral of particlefield(...): sum_p a_p 64 pi r_p^3 / 315"),
               {param("particles", P), optional_param("attribute", S, std::string("density")),
                unset_param("radius", F, "each particle's radius attribute")},
               F, [](const CallArgs& a) {
                 return Value(float(
                     particle_mass(a.particles("particles"), a.string("attribute"), radius_arg(a, "particlemass"))));
               });
  {
    Builtin& b =
        r.add("rasterize", "particlefield(...) sampled at a domain's cell centres, in parallel: a cached scalarfield");
    add_overload(b,
                 {param("particles", P), param("domain", D), optional_param("attribute", S, std::string("density")),
                  unset_param("radius", F, "each particle's radius attribute")},
                 SF, [](const CallArgs& a) {
                   return Value(grid_field(sample_to_grid(attribute_field(a, false, "rasterize"), a.domain("domain"))));
                 });
  }
  {
    Builtin& b = r.add(
        "wisps", "FSPN wisps: numchildren children per guide particle, noise-displaced, splatted into a density cache");
    b.details = kWispDetails;
    add_overload(
        b, wisp_params_list({param("guides", P), param("domain", D)}, int64_t(100000)), SF, [](const CallArgs& a) {
          const auto start = std::chrono::steady_clock::now();
          const WispGenerator gen(a.particles("guides"), wisp_params(a), radius_arg(a, "wisps"));
          WispStats stats;
          GridRef grid = rasterize_wisps(gen, a.domain("domain"), &stats);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          char line[200];
          std::snprintf(line, sizeof line,
                        "wisps: %lld children in %.2f s, %lld (%.2f%%) partly or wholly outside the domain\n",
                        static_cast<long long>(stats.generated), seconds, static_cast<long long>(stats.clipped),
                        stats.generated ? 100.0 * double(stats.clipped) / double(stats.generated) : 0.0);
          (a.err ? *a.err : std::cerr) << line;
          return Value(grid_field(grid));
        });
  }
  {
    Builtin& b =
        r.add("wispchildren", "the children wisps() would splat, as particles (to inspect or export; at most 10^7)");
    b.details = kWispDetails;
    add_overload(b, wisp_params_list({param("guides", P)}, int64_t(1000)), P, [](const CallArgs& a) {
      const WispGenerator gen(a.particles("guides"), wisp_params(a), radius_arg(a, "wispchildren"));
      const int64_t n = gen.params().children;
      if (double(n) * double(gen.guides()) > 1e7)
        throw Error("wispchildren: at most 10^7 children; splat more with wisps()");
      ParticleSet p;
      p.positions.resize(size_t(n) * gen.guides());
      std::vector<float> guide(p.positions.size());
      for (size_t g = 0; g < gen.guides(); ++g)
        for (int64_t first = 0; first < n; first += kWalkLength) {
          const int64_t count = std::min(kWalkLength, n - first);
          gen.children(g, first, count, &p.positions[g * size_t(n) + size_t(first)]);
          for (int64_t i = 0; i < count; ++i) guide[g * size_t(n) + size_t(first + i)] = float(g);
        }
      p.scalars["guide"] = std::move(guide);
      return particles(std::move(p));
    });
  }
}

}  // namespace felt::lang
