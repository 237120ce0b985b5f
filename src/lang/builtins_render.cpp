// Builtins of the renderer: cameras, lights and render().
#include <chrono>
#include <cstdio>

#include "lang/builtins.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt::lang {

namespace {

constexpr Kind F = Kind::Float, I = Kind::Int, S = Kind::String, V = Kind::Vector, SF = Kind::ScalarField,
               VF = Kind::VectorField, D = Kind::Domain, C = Kind::Camera, L = Kind::Light;

Sampling sampling_named(const std::string& s) {
  if (s == "constant") return Sampling::Constant;
  if (s == "linear") return Sampling::Linear;
  if (s == "jittered") return Sampling::Jittered;
  if (s == "subdivide") return Sampling::Subdivide;
  throw Error("sampling must be \"constant\", \"linear\", \"jittered\" or \"subdivide\", got \"" + s + "\"");
}

Shadows shadows_named(const std::string& s) {
  if (s == "exact") return Shadows::Exact;
  if (s == "grid") return Shadows::Grid;
  throw Error("shadows must be \"exact\" or \"grid\", got \"" + s + "\"");
}

Phase phase_named(const std::string& s, double g, double n, double mu, double backscatter) {
  if (s == "isotropic") return Phase::isotropic();
  if (s == "hg" || s == "henyey-greenstein") return Phase::henyey_greenstein(g);
  if (s == "ff" || s == "fournier-forand")
    return backscatter > 0 ? Phase::fournier_forand_backscatter(n, backscatter) : Phase::fournier_forand(n, mu);
  throw Error("phase must be \"isotropic\", \"hg\" or \"ff\", got \"" + s + "\"");
}

int checked_int(int64_t v, const char* what) {
  if (v < 1 || v > 65536) throw Error(std::string(what) + " must be between 1 and 65536");
  return int(v);
}

}  // namespace

void register_render_builtins(Registry& r) {
  add_overload(r.add("camera", "a pinhole camera: camera(eye, lookat, up, fov_degrees, width, height)"),
               {param("eye", V), param("lookat", V), optional_param("up", V, Vec3(0, 1, 0)), optional_param("fov", F, 40.0),
                optional_param("width", I, int64_t(640)), optional_param("height", I, int64_t(480))},
               C, [](const CallArgs& a) {
                 return Value(Camera::perspective(a.vec(0), a.vec(1), a.vec(2), float(a.f(3)), checked_int(a.i(4), "width"),
                                                  checked_int(a.i(5), "height")));
               });
  add_overload(r.add("orthocamera", "an orthographic camera: orthocamera(eye, lookat, up, view_height, width, height)"),
               {param("eye", V), param("lookat", V), optional_param("up", V, Vec3(0, 1, 0)), param("viewheight", F),
                optional_param("width", I, int64_t(640)), optional_param("height", I, int64_t(480))},
               C, [](const CallArgs& a) {
                 return Value(Camera::orthographic(a.vec(0), a.vec(1), a.vec(2), float(a.f(3)),
                                                   checked_int(a.i(4), "width"), checked_int(a.i(5), "height")));
               });
  add_overload(r.add("pointlight", "a point light: pointlight(position, rgb intensity)"),
               {param("position", V), optional_param("color", V, Vec3(1, 1, 1))}, L, [](const CallArgs& a) {
                 Light l;
                 l.kind = Light::Kind::Point;
                 l.position = a.vec(0);
                 l.color = a.vec(1);
                 return Value(l);
               });
  add_overload(r.add("directionallight", "a distant light: directionallight(direction it travels, rgb intensity)"),
               {param("direction", V), optional_param("color", V, Vec3(1, 1, 1))}, L, [](const CallArgs& a) {
                 if (!(length(a.vec(0)) > 0)) throw Error("directionallight: direction must not be zero");
                 Light l;
                 l.kind = Light::Kind::Directional;
                 l.direction = normalize(a.vec(0));
                 l.color = a.vec(1);
                 return Value(l);
               });
  Builtin& b = r.add("render", "ray-march density and colour fields into an image (.exr or .png), eqs. 1.1-1.4");
  b.details =
      "render(path, camera, density, bounds, emission = (0,0,0), scattering = (1,1,1), lights = light[], light = one light,\n"
      "       kappa = 1, step = 0.01, sampling = \"constant\" | \"linear\" | \"jittered\" | \"subdivide\",\n"
      "       samples = 4, shadows = \"exact\" | \"grid\", shadowstep = step, shadowres = 64, shadowdomain = bounds,\n"
      "       phase = \"isotropic\" | \"hg\" | \"ff\", g = 0, n = 1.1, mu = 3.5, backscatter = 0 (ff by (n, B)),\n"
      "       threshold = 0.001, frame = -1 (fills %04d in path), background = (0,0,0) (png only), seed = 0)\n"
      "The march runs where camera rays cross `bounds`. EXR holds premultiplied RGBA (A = 1 - T).\n"
      "felt run --width W --height H --step S -o PATH override the script.";
  add_overload(
      b,
      {param("path", S), param("camera", C), param("density", SF), param("bounds", D),
       optional_param("emission", VF, Field(Vec3(0, 0, 0))), optional_param("scattering", VF, Field(Vec3(1, 1, 1))),
       optional_param("lights", Type(L, true), std::make_shared<Array>()), optional_param("kappa", F, 1.0),
       optional_param("step", F, 0.01), optional_param("sampling", S, std::string("constant")),
       optional_param("samples", I, int64_t(4)), optional_param("shadows", S, std::string("exact")),
       optional_param("shadowstep", F, 0.0), optional_param("shadowres", I, int64_t(64)),
       optional_param("shadowdomain", D, Domain()), optional_param("phase", S, std::string("isotropic")),
       optional_param("g", F, 0.0), optional_param("n", F, 1.1), optional_param("mu", F, 3.5),
       optional_param("backscatter", F, 0.0), optional_param("threshold", F, 0.001), optional_param("frame", I, int64_t(-1)),
       optional_param("background", V, Vec3(0, 0, 0)), optional_param("seed", I, int64_t(0)),
       optional_param("light", L, Light{Light::Kind::Directional, Vec3(), Vec3(0, -1, 0), Vec3(0, 0, 0)})},
      Kind::Void, [](const CallArgs& a) {
        const RenderOverrides ov = a.render ? *a.render : RenderOverrides{};
        Camera cam = a[1].as_camera();
        if (ov.width > 0 || ov.height > 0)
          cam = cam.resized(ov.width > 0 ? ov.width : cam.width(), ov.height > 0 ? ov.height : cam.height());
        RenderInputs in;
        in.density = a.field(2);
        in.emission = a.field(4);
        in.scattering = a.field(5);
        std::vector<Light> lights;
        for (const Value& l : *a[6].as_array()) lights.push_back(l.as_light());
        if (!(a[24].as_light().color == Vec3(0, 0, 0))) lights.push_back(a[24].as_light());  // light = one light
        RenderSettings s;
        s.bounds = a[3].as_domain();
        s.kappa = float(a.f(7));
        s.step = ov.step > 0 ? ov.step : float(a.f(8));
        s.sampling = sampling_named(a.str(9));
        s.samples = int(std::clamp<int64_t>(a.i(10), 0, 1000));
        s.shadows = shadows_named(a.str(11));
        s.shadow_step = float(a.f(12));
        s.shadow_resolution = int(std::clamp<int64_t>(a.i(13), 0, 100000));
        // The default domain() is the unit cube; an explicit one is used only if given.
        const Domain& sd = a[14].as_domain();
        if (sd.cell_count() > 1) s.shadow_domain = sd;
        s.phase = phase_named(a.str(15), a.f(16), a.f(17), a.f(18), a.f(19));
        s.threshold = float(a.f(20));
        s.seed = uint32_t(a.i(23) & 0xffffffff);
        s.progress = progress_enabled();
        const int frame = ov.frame >= 0 ? ov.frame : int(a.i(21));
        const std::string pattern = ov.output.empty() ? a.str(0) : ov.output;
        const std::string path = a.output_path(frame >= 0 ? frame_path(pattern, frame) : pattern);
        RenderStats stats;
        const Image img = render(cam, in, lights, s, &stats);
        const Vec3 bgv = a.vec(22);
        const float bg[3] = {bgv.x, bgv.y, bgv.z};
        write_image(path, img, bg);
        // R2: the share of the threads' time spent evaluating fields.
        const double share = stats.field_seconds / std::max(stats.seconds * thread_count(), 1e-9);
        std::fprintf(stderr,
                     "render: wrote %s (%dx%d) in %.2f s, %.2f M samples, %.2f M samples/s, %.0f%% in field evaluation, "
                     "%.0f%% of the bounds skipped as empty\n",
                     path.c_str(), img.width, img.height, stats.seconds, double(stats.samples) * 1e-6,
                     double(stats.samples) * 1e-6 / std::max(stats.seconds, 1e-9), 100.0 * std::min(share, 1.0),
                     100.0 * stats.empty_fraction);
        return Value();
      });
}

}  // namespace felt::lang
