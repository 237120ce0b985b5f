// Builtins of shapes: triangle meshes, their files, and level sets from and to them.
#include <cmath>
#include <iostream>

#include "field/evaluate.h"
#include "geom/closest_point.h"
#include "geom/knife.h"
#include "geom/levelset_domain.h"
#include "geom/levelset_mesh.h"
#include "geom/mesh_io.h"
#include "geom/splat.h"
#include "grid/cache.h"
#include "lang/builtin_kinds.h"
#include "lang/builtins.h"
#include "util/error.h"

namespace felt::lang {

namespace {

using namespace kinds;

Value shape(Mesh m) { return Value(std::shared_ptr<const Mesh>(std::make_shared<Mesh>(std::move(m)))); }

}  // namespace

void register_shape_builtins(Registry& r) {
  add_overload(r.add("readshape", "load a triangle mesh from an .obj or .ply file"), {param("path", S)}, SH,
               [](const CallArgs& a) { return shape(read_mesh(a.string("path"))); });
  add_overload(r.add("writeshape", "save a shape as .obj or .ply (ply keeps vertex attributes)"),
               {param("shape", SH), param("path", S)}, VOID, [](const CallArgs& a) {
                 write_mesh(a.output_path(a.string("path")), a.shape("shape"));
                 return Value();
               });
  add_overload(
      r.add("meshlevelset", "signed distance to a closed shape, positive inside, cached over a domain"),
      {param("shape", SH), param("domain", D), optional_param("bandwidth", F, 3.0)}, SF, [](const CallArgs& a) {
        return Value(grid_field(mesh_to_levelset(a.shape("shape"), a.domain("domain"), a.number("bandwidth"))));
      });
  Builtin& ls2shape =
      r.add("ls2shape", "the zero surface of a level set (positive inside) sampled over a domain, as a shape");
  ls2shape.details =
      "ls2shape(levelset, domain), or ls2shape(levelset): the domain is found from the level set's interval bounds\n"
      "(the box where it can be >= 0, to a 64th of its size, within 10^4 of the origin), with the cells of the\n"
      "finest cache it reads, or a 128th of its longest side; an inside that reaches too far, or none, is an error.";
  add_overload(ls2shape, {param("levelset", SF), param("domain", D)}, SH,
               [](const CallArgs& a) { return shape(levelset_to_mesh(a.field("levelset"), a.domain("domain"))); });
  add_overload(ls2shape, {param("levelset", SF)}, SH, [](const CallArgs& a) {
    const Field& f = a.field("levelset");
    return shape(levelset_to_mesh(f, levelset_domain(f)));
  });
  add_overload(
      r.add("splat",
            "ch. 3.6: a cached field from a vertex attribute, spheres of `radius` averaged where they overlap"),
      {param("shape", SH), param("attribute", S), param("domain", D), param("radius", F),
       optional_param("fallback", F, 0.0)},
      SF, [](const CallArgs& a) {
        return Value(grid_field(splat_attribute(a.shape("shape"), a.string("attribute"), a.domain("domain"),
                                                a.number("radius"), a.number("fallback"))));
      });
  add_overload(r.add("setattribute", "a copy of a shape whose vertices carry a field's values as a named attribute"),
               {param("shape", SH), param("attribute", S), param("values", SF)}, SH, [](const CallArgs& a) {
                 Mesh m = a.shape("shape");
                 if (a.string("attribute").empty()) throw Error("setattribute: the attribute name must not be empty");
                 const std::vector<float> v = evaluate_points(compile({a.field("values")}), m.vertices);
                 m.attributes[a.string("attribute")] = v;
                 return shape(std::move(m));
               });
  {
    Builtin& b = r.add("knifecut", "ch. 5: the non-empty pieces of a level set cut by knives, as level sets");
    b.details =
        "knifecut(l0, knives, region, form = \"min\" | \"product\", prune = true)\n"
        "One level set per sign pattern of the knives (knife j positive, then negative), min(l0, +-k_1, ..., +-k_N)\n"
        "(form = \"product\": the notes' eq. 5.3 knife by knife). Patterns are tried as a tree: a partial piece whose\n"
        "interval bounds and cell centres show no inside on the region prunes all its completions, and no empty\n"
        "piece is returned (prune = false returns all 2^N, empty ones too). A piece may still have several\n"
        "connected parts: pieces(levelset, region) splits them.";
    add_overload(b,
                 {param("l0", SF), param("knives", Type(SF, true)), param("region", D),
                  optional_param("form", S, std::string("min")), optional_param("prune", Kind::Bool, true)},
                 Type(SF, true), [](const CallArgs& a) {
                   const std::string& form = a.string("form");
                   if (form != "min" && form != "product")
                     throw Error("knifecut: form must be \"min\" or \"product\", got \"" + form + "\"");
                   std::vector<Field> knives;
                   for (const Value& k : *a.get("knives").as_array()) knives.push_back(k.as_field());
                   CutStats stats;
                   const std::vector<Field> pieces =
                       knife_cut(a.field("l0"), knives, a.domain("region"),
                                 form == "min" ? CutForm::Min : CutForm::Product, &stats, a.get("prune").as_bool());
                   (a.err ? *a.err : std::cerr)
                       << "knifecut: " << stats.pieces << " of " << stats.patterns << " sign patterns kept, "
                       << stats.tested << " partial pieces tested\n";
                   auto out = std::make_shared<Array>(SF);
                   for (const Field& f : pieces) out->push_back(Value(f));
                   return Value(out);
                 });
  }
  {
    Builtin& b = r.add(
        "pieces", "the connected parts of a level set's inside, meshed over a region: one shape each, largest first");
    b.details =
        "Besides the largest, parts enclosing less than a cell of the region are dropped: below its resolution,\n"
        "they are the slivers marching cubes leaves at creases and thin edges (min() of a level set and a knife).";
    add_overload(b, {param("levelset", SF), param("region", D)}, Type(SH, true), [](const CallArgs& a) {
      const Vec3 h = a.domain("region").cell_size();
      const double least = double(h.x) * h.y * h.z;
      auto out = std::make_shared<Array>(SH);
      for (Mesh& m : mesh_components(levelset_to_mesh(a.field("levelset"), a.domain("region"))))
        if (out->empty() || std::fabs(m.volume()) >= least) out->push_back(shape(std::move(m)));
      return Value(out);
    });
  }
  {
    Builtin& b = r.add(
        "translate",
        "a shape moved by an offset, or a level set moved by it (compose(f, identity() - offset)): exploded views");
    add_overload(b, {param("shape", SH), param("offset", V)}, SH, [](const CallArgs& a) {
      Mesh m = a.shape("shape");
      for (Vec3& v : m.vertices) v = v + a.vector("offset");
      return shape(std::move(m));
    });
    add_overload(b, {param("levelset", SF), param("offset", V)}, SF, [](const CallArgs& a) {
      return Value(compose(a.field("levelset"), identity() - Field(a.vector("offset"))));
    });
  }
  {
    Builtin& b =
        r.add("transferattribute",
              "ch. 4.3: a copy of a shape whose vertices carry a reference's attributes, sampled at X(vertex)");
    b.details =
        "transferattribute(object, reference, X): each vertex x of the object takes every attribute of the reference\n"
        "at the reference's closest surface point to X(x), interpolated over its triangle (X: a nacelle warp, which\n"
        "maps the object's surface onto the reference's). Attributes \"u\" and \"v\" are texture coordinates: .obj\n"
        "files get them as vt, .ply files as properties u and v (Blender reads both).";
    add_overload(
        b, {param("object", SH), param("reference", SH), param("X", Kind::VectorField)}, SH, [](const CallArgs& a) {
          Mesh object = a.shape("object");
          const Mesh& reference = a.shape("reference");
          if (reference.attributes.empty())
            throw Error("transferattribute: the reference shape has no attributes to transfer");
          const TriangleLocator locator(reference);
          const std::vector<float> mapped = evaluate_points(compile({a.field("X")}), object.vertices);
          const size_t n = object.vertices.size();
          for (const auto& [name, values] : reference.attributes) object.attributes[name].assign(n, 0.0f);
          for (size_t i = 0; i < n; ++i) {
            const SurfacePoint s = locator.closest(Vec3(mapped[i], mapped[n + i], mapped[2 * n + i]));
            const auto& tri = reference.triangles[s.triangle];
            for (const auto& [name, values] : reference.attributes)
              object.attributes[name][i] =
                  s.weights[0] * values[tri[0]] + s.weights[1] * values[tri[1]] + s.weights[2] * values[tri[2]];
          }
          return shape(std::move(object));
        });
  }
  add_overload(r.add("area", "surface area of a shape"), {param("shape", SH)}, F,
               [](const CallArgs& a) { return Value(a.shape("shape").area()); });
  add_overload(r.add("volume", "volume enclosed by a closed shape"), {param("shape", SH)}, F,
               [](const CallArgs& a) { return Value(a.shape("shape").volume()); });
  add_overload(r.add("vertexcount", "number of vertices of a shape"), {param("shape", SH)}, I,
               [](const CallArgs& a) { return Value(int64_t(a.shape("shape").vertices.size())); });
  add_overload(r.add("trianglecount", "number of triangles of a shape"), {param("shape", SH)}, I,
               [](const CallArgs& a) { return Value(int64_t(a.shape("shape").triangles.size())); });
}

}  // namespace felt::lang
