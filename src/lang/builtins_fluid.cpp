// Builtins of the fluid chapter: fftdivfree, integral, and endframe for frame loops.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "field/region_bounds.h"
#include "fluid/fftdivfree.h"
#include "grid/cache.h"
#include "lang/builtin_kinds.h"
#include "lang/builtins.h"
#include "util/error.h"

namespace felt::lang {

namespace {

using namespace kinds;

std::string bytes_text(double bytes) {
  char b[32];
  if (bytes >= 1024.0 * 1024 * 1024) std::snprintf(b, sizeof b, "%.2f GiB", bytes / (1024.0 * 1024 * 1024));
  else std::snprintf(b, sizeof b, "%.0f MiB", bytes / (1024.0 * 1024));
  return b;
}

// Resident memory now (Linux /proc/self/statm), 0 where unknown.
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return pages_resident * 4096.0;
}

double peak_resident_bytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return double(u.ru_maxrss) * 1024.0;  // kilobytes on Linux
}

std::string seconds_text(double s) {
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.2f s", s);
  else std::snprintf(b, sizeof b, "%dm%02ds", int(s / 60), int(std::fmod(s, 60.0)));
  return b;
}

}  // namespace

void register_fluid_builtins(Registry& r) {
  {
    Builtin& b = r.add("fftdivfree",
                       "the divergence-free part of u, sampled on the region's cells and projected by FFT (ch. 6.1)");
    b.details =
        "fftdivfree(u, region, boundary = \"periodic\" | \"closed\")\n"
        "Samples u at the cell centres of region, removes its gradient part and returns the result as a cached\n"
        "vectorfield (trilinear, like cacheread). \"periodic\": the flow repeats across space with the region as its "
        "period (the notes); the mean\n"
        "velocity is kept. \"closed\": the region's faces are walls with zero normal velocity (smoke in a box);\n"
        "outside the region the velocity is 0. The divergence of the result's Fourier (periodic) or sine/cosine\n"
        "(closed) series is zero to round-off; the result is bit-identical on any thread count. See docs/fluids.md.";
    add_overload(b, {param("u", VF), param("region", D), optional_param("boundary", S, std::string("periodic"))}, VF,
                 [](const CallArgs& a) {
                   const std::string& s = a.string("boundary");
                   if (s != "periodic" && s != "closed")
                     throw Error("fftdivfree: boundary must be \"periodic\" or \"closed\", got \"" + s + "\"");
                   const FlowBoundary boundary = s == "closed" ? FlowBoundary::Closed : FlowBoundary::Periodic;
                   return Value(grid_field(fft_divergence_free(a.field("u"), a.domain("region"), boundary)));
                 });
  }
  add_overload(
      r.add("integral", "the integral of a scalarfield over a domain (midpoint rule on its cells): mass, centroids"),
      {param("f", SF), param("domain", D)}, F,
      [](const CallArgs& a) { return Value(float(integrate(a.field("f"), a.domain("domain")))); });
  add_overload(r.add("maximum", "the largest value of a scalarfield at a domain's cell centres (NaN if any is NaN)"),
               {param("f", SF), param("domain", D)}, F,
               [](const CallArgs& a) { return Value(float(maximum_over_cells(a.field("f"), a.domain("domain")))); });
  {
    // Bounds over the domain's whole box (its world-aligned hull when it is rotated, padded
    // by field/region_bounds.h's rule, so they hold at every point computed inside it):
    // guaranteed, cheap, and as loose as the field's bounds are.
    auto bound_over = [](const CallArgs& a, bool upper, bool everywhere) {
      const WorldBox box = everywhere ? WorldBox{Vec3(-INFINITY), Vec3(INFINITY)} : padded_hull(a.domain("domain"));
      const Tape tape = compile({a.field("f")});
      Bound out;
      RegionBounds::bound(*make_box_evaluator(tape), box, &out);
      if (out.nan) return Value(float(NAN));
      return Value(upper ? out.v.hi : out.v.lo);
    };
    Builtin& upper = r.add("upperbound", "a guaranteed upper bound of a scalarfield over a domain's box, or all space");
    Builtin& lower = r.add("lowerbound", "a guaranteed lower bound of a scalarfield over a domain's box, or all space");
    upper.details = lower.details =
        "upperbound(f, domain), upperbound(f): from interval arithmetic over the box (a rotated domain's "
        "world-aligned\n"
        "hull), so as tight as the field's bounds: exact for a constant, the cells' range for a linear cache, the\n"
        "Bernstein hull for a cubic one. NaN where the field may be NaN.";
    add_overload(upper, {param("f", SF), param("domain", D)}, F,
                 [bound_over](const CallArgs& a) { return bound_over(a, true, false); });
    add_overload(upper, {param("f", SF)}, F, [bound_over](const CallArgs& a) { return bound_over(a, true, true); });
    add_overload(lower, {param("f", SF), param("domain", D)}, F,
                 [bound_over](const CallArgs& a) { return bound_over(a, false, false); });
    add_overload(lower, {param("f", SF)}, F, [bound_over](const CallArgs& a) { return bound_over(a, false, true); });
  }
  {
    Builtin& b = r.add("endframe", "end a frame of a frame loop: one summary line (time, memory, files written)");
    b.details =
        "endframe(frame, first, last)\n"
        "Prints to the error stream: frame F [bar] (n of N, P%): its time, the run's time and an estimate of what is\n"
        "left, resident and peak memory, and the files written since the previous endframe. Typical loop:\n"
        "  param int firstframe = 1;  param int lastframe = 200;   // felt run --frames A-B sets both\n"
        "  for (int frame = firstframe; frame <= lastframe; frame++) { ...; endframe(frame, firstframe, lastframe); }";
    add_overload(b, {param("frame", I), param("first", I), param("last", I)}, VOID, [](const CallArgs& a) {
      const int64_t frame = a.integer("frame"), first = a.integer("first"), last = a.integer("last");
      if (last < first)
        throw Error("endframe: last frame " + std::to_string(last) + " is before the first, " + std::to_string(first));
      RunLog fallback;
      RunLog& log = a.render && a.render->log ? *a.render->log : fallback;
      const auto now = RunLog::Clock::now();
      const double frame_s = std::chrono::duration<double>(now - log.frame_start).count();
      const double run_s = std::chrono::duration<double>(now - log.start).count();
      ++log.frames_done;
      const int64_t total = last - first + 1;
      const int64_t done = std::clamp<int64_t>(frame - first + 1, 0, total);
      // A bar of 20 marks over the run's frames, so the lines read as progress too.
      const int marks = int(20 * done / total);
      const std::string bar = "[" + std::string(size_t(marks), '#') + std::string(size_t(20 - marks), '.') + "]";
      std::string line = "frame " + std::to_string(frame) + " " + bar + " (" + std::to_string(done) + " of " +
                         std::to_string(total) + ", " + std::to_string(int(100.0 * double(done) / double(total))) +
                         "%): " + seconds_text(frame_s) + ", " + seconds_text(run_s) + " in all";
      if (done < total) line += ", about " + seconds_text(run_s / log.frames_done * double(total - done)) + " to go";
      line += "; " + bytes_text(resident_bytes()) + " resident, peak " + bytes_text(peak_resident_bytes());
      if (!log.frame_files.empty()) {
        line += "; wrote";
        for (size_t i = 0; i < log.frame_files.size(); ++i)  // once each, in order
          if (std::find(log.frame_files.begin(), log.frame_files.begin() + long(i), log.frame_files[i]) ==
              log.frame_files.begin() + long(i))
            line += " " + log.frame_files[i];
      }
      (a.err ? *a.err : std::cerr) << line << "\n" << std::flush;
      log.frame_files.clear();
      log.vdb_files.clear();  // a frame's files are complete: append starts the next afresh
      log.frame_start = now;
      return Value();
    });
  }
  add_overload(r.add("residentmemory", "the memory this run holds now, in MiB (Linux; 0 where unknown)"), {}, F,
               [](const CallArgs&) { return Value(resident_bytes() / (1024.0 * 1024.0)); });
}

}  // namespace felt::lang
