// Builtins of the renderer: cameras, lights and render().
#include <chrono>
#include <cstdio>
#include <iostream>

#include "lang/builtin_kinds.h"
#include "lang/builtins.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/progress.h"
#include "util/text_hash.h"

namespace felt::lang {

namespace {

using namespace kinds;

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

Integrator integrator_named(const std::string& s) {
  if (s == "march") return Integrator::March;
  if (s == "volpath") return Integrator::VolPath;
  throw Error("integrator must be \"march\" or \"volpath\", got \"" + s + "\"");
}

// The light from afar: a map, a gradient (when a horizon is given) or a constant sky.
Environment sky_of(const CallArgs& a) {
  if (a.given("skymap")) {
    if (a.given("skyhorizon") || a.given("skyground"))
      throw Error("render: skymap and a gradient sky (skyhorizon, skyground) exclude each other");
    return Environment::latlong(a.string("skymap"), a.number("skystrength"), a.number("skyrotation"));
  }
  if (a.given("skyground") && !a.given("skyhorizon"))
    throw Error("render: skyground needs skyhorizon (a gradient sky)");
  if (!a.given("skyhorizon")) return Environment::constant(a.vector("sky"));
  const Vec3 horizon = a.vector("skyhorizon");
  return Environment::gradient(a.vector("sky"), horizon, a.given("skyground") ? a.vector("skyground") : horizon);
}

Phase phase_named(const std::string& s, float g, float n, float mu) {
  if (s == "isotropic") return Phase::isotropic();
  if (s == "hg" || s == "henyey-greenstein") return Phase::henyey_greenstein(g);
  if (s == "ff" || s == "fournier-forand") return Phase::fournier_forand(n, mu);
  throw Error("phase must be \"isotropic\", \"hg\" or \"ff\", got \"" + s + "\"");
}

// Fournier-Forand given its backscatter fraction B instead of mu (A.12).
Phase phase_by_backscatter(const std::string& s, float n, float backscatter) {
  if (s != "ff" && s != "fournier-forand")
    throw Error("backscatter = ... is a parameter of phase = \"ff\", not \"" + s + "\"");
  return Phase::fournier_forand_backscatter(n, backscatter);
}

int checked_int(int64_t v, const char* what) {
  if (v < 1 || v > 65536) throw Error(std::string(what) + " must be between 1 and 65536");
  return int(v);
}

}  // namespace

void register_render_builtins(Registry& r) {
  add_overload(
      r.add("camera", "a pinhole camera: camera(eye, lookat, up, fov_degrees, width, height)"),
      {param("eye", V), param("lookat", V), optional_param("up", V, Vec3(0, 1, 0)), optional_param("fov", F, 40.0),
       optional_param("width", I, int64_t(640)), optional_param("height", I, int64_t(480))},
      C, [](const CallArgs& a) {
        return Value(Camera::perspective(a.vector("eye"), a.vector("lookat"), a.vector("up"), a.number("fov"),
                                         checked_int(a.integer("width"), "width"),
                                         checked_int(a.integer("height"), "height")));
      });
  add_overload(r.add("orthocamera", "an orthographic camera: orthocamera(eye, lookat, up, view_height, width, height)"),
               {param("eye", V), param("lookat", V), optional_param("up", V, Vec3(0, 1, 0)), param("viewheight", F),
                optional_param("width", I, int64_t(640)), optional_param("height", I, int64_t(480))},
               C, [](const CallArgs& a) {
                 return Value(Camera::orthographic(a.vector("eye"), a.vector("lookat"), a.vector("up"),
                                                   a.number("viewheight"), checked_int(a.integer("width"), "width"),
                                                   checked_int(a.integer("height"), "height")));
               });
  add_overload(r.add("pointlight", "a point light: pointlight(position, rgb intensity)"),
               {param("position", V), optional_param("color", V, Vec3(1, 1, 1))}, L, [](const CallArgs& a) {
                 Light l;
                 l.kind = Light::Kind::Point;
                 l.position = a.vector("position");
                 l.color = a.vector("color");
                 return Value(l);
               });
  add_overload(r.add("directionallight", "a distant light: directionallight(direction it travels, rgb intensity)"),
               {param("direction", V), optional_param("color", V, Vec3(1, 1, 1))}, L, [](const CallArgs& a) {
                 if (!(length(a.vector("direction")) > 0)) throw Error("directionallight: direction must not be zero");
                 Light l;
                 l.kind = Light::Kind::Directional;
                 l.direction = normalize(a.vector("direction"));
                 l.color = a.vector("color");
                 return Value(l);
               });
  Builtin& b = r.add("render", "ray-march density and colour fields into an image (.exr or .png), eqs. 1.1-1.4");
  b.details =
      "render(path, camera, density, bounds, emission = (0,0,0), scattering = (1,1,1), lights = light[], light = one "
      "light,\n"
      "       kappa = 1, step = 0.01, sampling = \"constant\" | \"linear\" | \"jittered\" | \"subdivide\",\n"
      "       samples = 4, shadows = \"exact\" | \"grid\", shadowstep = step, shadowres = 64, shadowdomain = bounds,\n"
      "       phase = \"isotropic\" | \"hg\" | \"ff\", g = 0, n = 1.1, mu = 3.5, backscatter = B (ff by (n, B) instead "
      "of mu),\n"
      "       threshold = 0.001, frame = F (fills %04d in path), background = (0,0,0) (png only), seed = 0,\n"
      "       integrator = \"march\" | \"volpath\", spp = 16, maxdepth = 64, sky = (0,0,0) (the zenith's, with\n"
      "       skyhorizon = H, skyground = skyhorizon: a gradient), skymap = \"env.exr\", skystrength = 1,\n"
      "       skyrotation = 0 (degrees about +y), skyvisible = false, noise = 0 (adaptive: a pixel stops once its\n"
      "       standard error is within noise of it), minspp = 16, denoise = false (an a-trous filter guided by the\n"
      "       AOVs; the noisy image kept as layer noisy), majorantres = 0 (zones of the majorants along the\n"
      "       bounds' longest side; 0: about 8 steps, at most 64), exposure = 0 (stops))\n"
      "The march runs where camera rays cross `bounds`. EXR holds premultiplied RGBA (A = 1 - T).\n"
      "integrator = \"volpath\" traces multiple scattering without bias (delta and ratio tracking against the\n"
      "density's interval bounds): spp paths per pixel, at most maxdepth scatterings, albedo = scattering (clamped\n"
      "to [0,1]), lights of irradiance 4 pi their colour, a sky lighting the volume: constant, a gradient from\n"
      "sky (up, +y) through skyhorizon to skyground, or a latitude-longitude EXR (top row +y, centre column -z),\n"
      "importance sampled; skyvisible = true shows it through the volume (an opaque image); kappa must be > 0\n"
      "(docs/rendering.md, \"Multiple scattering\").\n"
      "felt run --width W --height H --step S -o PATH override the script; -o names one image, so a second\n"
      "render() onto the same file is an error (give -o a %04d pattern and each render() its own frame).\n"
      "Statistics of each render go to the error stream.";
  add_overload(
      b,
      {param("path", S),
       param("camera", C),
       param("density", SF),
       param("bounds", D),
       optional_param("emission", VF, Field(Vec3(0, 0, 0))),
       optional_param("scattering", VF, Field(Vec3(1, 1, 1))),
       optional_param("lights", Type(L, true), std::make_shared<Array>(L)),
       optional_param("kappa", F, 1.0),
       optional_param("step", F, 0.01),
       optional_param("sampling", S, std::string("constant")),
       optional_param("samples", I, int64_t(4)),
       optional_param("shadows", S, std::string("exact")),
       unset_param("shadowstep", F, "step"),
       optional_param("shadowres", I, int64_t(64)),
       unset_param("shadowdomain", D, "bounds"),
       optional_param("phase", S, std::string("isotropic")),
       optional_param("g", F, 0.0),
       optional_param("n", F, 1.1),
       optional_param("mu", F, 3.5),
       unset_param("backscatter", F, "none (ff by n and mu)"),
       optional_param("threshold", F, 0.001),
       unset_param("frame", I, "none"),
       optional_param("background", V, Vec3(0, 0, 0)),
       optional_param("seed", I, int64_t(0)),
       unset_param("light", L, "none"),
       optional_param("integrator", S, std::string("march")),
       optional_param("spp", I, int64_t(16)),
       optional_param("maxdepth", I, int64_t(64)),
       optional_param("sky", V, Vec3(0, 0, 0)),
       unset_param("skyhorizon", V, "none (a constant sky)"),
       unset_param("skyground", V, "skyhorizon"),
       unset_param("skymap", S, "none"),
       optional_param("skystrength", F, 1.0),
       optional_param("skyrotation", F, 0.0),
       optional_param("skyvisible", Kind::Bool, false),
       optional_param("noise", F, 0.0),
       optional_param("minspp", I, int64_t(16)),
       optional_param("denoise", Kind::Bool, false),
       optional_param("majorantres", I, int64_t(0)),
       optional_param("exposure", F, 0.0)},
      Kind::Void, [](const CallArgs& a) {
        const RenderOverrides ov = a.render ? *a.render : RenderOverrides{};
        Camera cam = a.get("camera").as_camera();
        if (ov.width > 0 || ov.height > 0)
          cam = cam.resized(ov.width > 0 ? ov.width : cam.width(), ov.height > 0 ? ov.height : cam.height());
        RenderInputs in;
        in.density = a.field("density");
        in.emission = a.field("emission");
        in.scattering = a.field("scattering");
        std::vector<Light> lights;
        for (const Value& l : *a.get("lights").as_array()) lights.push_back(l.as_light());
        if (a.given("light")) lights.push_back(a.get("light").as_light());
        RenderSettings s;
        s.bounds = a.domain("bounds");
        s.kappa = a.number("kappa");
        s.step = ov.step > 0 ? ov.step : a.number("step");
        s.sampling = sampling_named(a.string("sampling"));
        s.samples = int(std::clamp<int64_t>(a.integer("samples"), 0, 1000));
        s.shadows = shadows_named(a.string("shadows"));
        if (a.given("shadowstep")) s.shadow_step = a.number("shadowstep");
        s.shadow_resolution = int(std::clamp<int64_t>(a.integer("shadowres"), 0, 100000));
        if (a.given("shadowdomain")) s.shadow_domain = a.domain("shadowdomain");
        s.phase = a.given("backscatter")
                      ? phase_by_backscatter(a.string("phase"), a.number("n"), a.number("backscatter"))
                      : phase_named(a.string("phase"), a.number("g"), a.number("n"), a.number("mu"));
        s.threshold = a.number("threshold");
        s.seed = uint32_t(a.integer("seed") & 0xffffffff);
        s.integrator = integrator_named(a.string("integrator"));
        s.spp = int(std::clamp<int64_t>(a.integer("spp"), 0, int64_t(1) << 30));
        s.max_depth = int(std::clamp<int64_t>(a.integer("maxdepth"), 0, int64_t(1) << 30));
        s.sky = sky_of(a);
        s.sky_visible = a.get("skyvisible").as_bool();
        s.noise = a.number("noise");
        s.denoise = a.get("denoise").as_bool();
        s.majorant_resolution = int(std::clamp<int64_t>(a.integer("majorantres"), -1, 100000));
        s.min_spp = int(std::clamp<int64_t>(a.integer("minspp"), 0, int64_t(1) << 30));
        s.exposure = a.number("exposure");
        s.progress = progress_enabled();
        if (ov.strips > 0) {
          s.strip = ov.strip;
          s.strips = ov.strips;
        }
        if (a.given("frame") && a.integer("frame") < 0) throw Error("render: frame must be 0 or more");
        const bool has_frame = ov.frame >= 0 || a.given("frame");
        const int frame = ov.frame >= 0 ? ov.frame : has_frame ? int(a.integer("frame")) : 0;
        const std::string pattern = ov.output.empty() ? a.string("path") : ov.output;
        // A host that collects the images (Python) may ask for no file at all.
        const bool to_file = !(ov.images && pattern.empty());
        const std::string image_name = has_frame ? frame_path(pattern, frame) : pattern;
        std::string path = to_file ? a.output_path(image_name) : std::string();
        if (to_file && ov.strips > 0) path = strip_path(path, ov.strip, ov.strips);
        // -o names one image: a second render() that would land on the same file would
        // silently replace the first, so it is an error (a %04d pattern with distinct
        // frames names distinct files).
        if (to_file && !ov.output.empty() && ov.written && !ov.written->insert(path).second)
          throw Error("-o " + ov.output + " names one image, but this script renders more than one to '" + path +
                      "': give -o a %04d pattern and each render() its own frame, or leave -o out so each render() "
                      "writes the path it names");
        if (to_file) check_image_path(path);
        RenderStats stats;
        Image img = render(cam, in, lights, s, &stats);
        if (ov.strips > 0) {
          img.strip = ov.strip;
          img.strips = ov.strips;
          char id[24];  // this image of this job
          std::snprintf(id, sizeof id, "%016llx", static_cast<unsigned long long>(text_hash(image_name, ov.job)));
          img.render_id = id;
        }
        const Vec3 bgv = a.vector("background");
        const float bg[3] = {bgv.x, bgv.y, bgv.z};
        if (to_file) write_image(path, img, bg);
        // R2: the share of the threads' time spent evaluating fields.
        const double share = stats.field_seconds / std::max(stats.seconds * thread_count(), 1e-9);
        char line[512];
        std::snprintf(line, sizeof line,
                      "render: %s (%dx%d) in %.2f s, %.2f M samples, %.2f M samples/s, %.0f%% in field evaluation, "
                      "%.0f%% of the bounds skipped as empty, %.0f%% of the samples from constant zones, %.0f%% on "
                      "pruned tapes%s\n",
                      to_file ? ("wrote " + path).c_str() : "rendered", img.width, img.height, stats.seconds,
                      double(stats.samples) * 1e-6, double(stats.samples) * 1e-6 / std::max(stats.seconds, 1e-9),
                      100.0 * std::min(share, 1.0), 100.0 * stats.empty_fraction,
                      100.0 * double(stats.constant_samples) / double(std::max<uint64_t>(stats.samples, 1)),
                      100.0 * double(stats.pruned_samples) / double(std::max<uint64_t>(stats.samples, 1)),
                      stats.compiled_density ? ", the density compiled" : "");
        (a.err ? *a.err : std::cerr) << line << std::flush;
        if (s.integrator == Integrator::VolPath) {
          std::snprintf(line, sizeof line,
                        "render: volpath, %.1f paths a pixel (at most %d), noise %.2f%%: %.2f M tentative collisions, "
                        "tracking efficiency %.2f, %llu majorant violations\n",
                        stats.mean_spp, s.spp, 100 * stats.noise, double(stats.tentative_collisions) * 1e-6,
                        stats.tracking_efficiency, static_cast<unsigned long long>(stats.majorant_violations));
          (a.err ? *a.err : std::cerr) << line << std::flush;
        }
        if (ov.images) ov.images->push_back(std::move(img));
        return Value();
      });
}

}  // namespace felt::lang
