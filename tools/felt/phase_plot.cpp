// SVG by hand: a log-scale plot is a few dozen lines, not a dependency.
#include "phase_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "render/phase.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/output_path.h"

namespace felt {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLeft = 80, kRight = 620, kTop = 44, kBottom = 390;  // the plot area
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// Theta in degrees along x: linear from 0 for Henyey-Greenstein, logarithmic from 0.1
// for Fournier-Forand, whose forward peak lives in the first degree.
struct Axis {
  bool log;
  double lo, hi;
  double x(double degrees) const {
    const double f = log ? std::log10(degrees / lo) / std::log10(hi / lo) : (degrees - lo) / (hi - lo);
    return kLeft + f * (kRight - kLeft);
  }
};

}  // namespace

void write_phase_plot(const PhasePlotOptions& o) {
  if (o.kind != "hg" && o.kind != "ff")
    throw Error("phaseplot: the kind is hg (Henyey-Greenstein, values g) or ff (Fournier-Forand, values mu), not '" +
                o.kind + "'");
  if (o.values.empty() || o.values.size() > 6) throw Error("phaseplot: give one to six values");
  if (o.draws < 1000 || o.draws > 100000000) throw Error("phaseplot: draws must be between 10^3 and 10^8");
  if (o.output.size() < 4 || o.output.compare(o.output.size() - 4, 4, ".svg") != 0)
    throw Error("phaseplot: the plot is an SVG file, not '" + o.output + "'");
  check_output_path(o.output);
  const bool ff = o.kind == "ff";
  std::vector<Phase> phases;
  for (double v : o.values) phases.push_back(ff ? Phase::fournier_forand(o.n, v) : Phase::henyey_greenstein(v));
  const Axis ax{ff, ff ? 0.1 : 0.0, 180.0};
  // Bins: 3 degrees wide, or 40 a decade-and-a-bit logarithmically.
  std::vector<double> edges;
  if (ff)
    for (int i = 0; i <= 40; ++i) edges.push_back(0.1 * std::pow(1800.0, i / 40.0) * kPi / 180);
  else
    for (int i = 0; i <= 60; ++i) edges.push_back(3.0 * i * kPi / 180);
  // The curves, and the decades they span.
  std::vector<std::vector<std::pair<double, double>>> curves(phases.size());
  double lo = 1e300, hi = 0;
  for (size_t k = 0; k < phases.size(); ++k)
    for (int i = 0; i <= 480; ++i) {
      const double deg = ff ? 0.1 * std::pow(1800.0, i / 480.0) : 180.0 * i / 480;
      const double p = phases[k].at_angle(deg * kPi / 180);
      curves[k].emplace_back(deg, p);
      lo = std::min(lo, p), hi = std::max(hi, p);
    }
  const double y0 = std::floor(std::log10(lo)), y1 = std::ceil(std::log10(hi));
  auto y = [&](double p) { return kBottom - (std::log10(p) - y0) / (y1 - y0) * (kBottom - kTop); };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"660\" height=\"440\" font-family=\"sans-serif\" "
                    "font-size=\"12\">\n<rect width=\"660\" height=\"440\" fill=\"white\"/>\n";
  const std::string title = ff ? "Fournier-Forand, n = " + number(o.n) + " (fig. A.2)" : "Henyey-Greenstein (fig. A.1)";
  svg += "<text x=\"350\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">" + title +
         "</text>\n<text x=\"350\" y=\"33\" text-anchor=\"middle\" font-size=\"11\">lines: the phase function; "
         "dots: what FELT's sampler gives in bins of theta from " +
         std::to_string(o.draws) + " weighted draws</text>\n";
  // Axes, decades and degree ticks.
  svg += "<rect x=\"" + number(kLeft) + "\" y=\"" + number(kTop) + "\" width=\"" + number(kRight - kLeft) +
         "\" height=\"" + number(kBottom - kTop) + "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double d = y0; d <= y1; ++d) {
    const std::string yy = number(y(std::pow(10.0, d)));
    svg += "<line x1=\"" + number(kLeft) + "\" x2=\"" + number(kRight) + "\" y1=\"" + yy + "\" y2=\"" + yy +
           "\" stroke=\"#ddd\"/>\n<text x=\"" + number(kLeft - 6) + "\" y=\"" + yy +
           "\" text-anchor=\"end\" dominant-baseline=\"middle\">1e" + number(d) + "</text>\n";
  }
  const std::vector<double> ticks =
      ff ? std::vector<double>{0.1, 1, 10, 100, 180} : std::vector<double>{0, 30, 60, 90, 120, 150, 180};
  for (double t : ticks) {
    const std::string xx = number(ax.x(t));
    svg += "<line x1=\"" + xx + "\" x2=\"" + xx + "\" y1=\"" + number(kTop) + "\" y2=\"" + number(kBottom) +
           "\" stroke=\"#ddd\"/>\n<text x=\"" + xx + "\" y=\"" + number(kBottom + 16) + "\" text-anchor=\"middle\">" +
           number(t) + "</text>\n";
  }
  svg += "<text x=\"350\" y=\"428\" text-anchor=\"middle\">scattering angle theta (degrees)</text>\n"
         "<text x=\"18\" y=\"215\" text-anchor=\"middle\" transform=\"rotate(-90 18 215)\">p(theta) per "
         "steradian</text>\n";
  for (size_t k = 0; k < phases.size(); ++k) {
    const char* colour = kColours[k];
    svg += "<polyline fill=\"none\" stroke-width=\"1.5\" stroke=\"" + std::string(colour) + "\" points=\"";
    for (const auto& [deg, p] : curves[k]) svg += number(ax.x(deg)) + "," + number(y(p)) + " ";
    svg += "\"/>\n";
    const std::vector<double> density = sampled_density(PhaseSampler(phases[k]), edges, o.draws);
    for (size_t b = 0; b < density.size(); ++b) {
      if (!(density[b] > 0)) continue;  // no draw landed there: nothing to show on a log scale
      const double a = edges[b] * 180 / kPi, c = edges[b + 1] * 180 / kPi;
      const double mid = ff ? std::sqrt(a * c) : 0.5 * (a + c);
      const double yy = y(density[b]);
      if (yy < kTop || yy > kBottom) continue;
      svg += "<circle r=\"2.5\" fill=\"" + std::string(colour) + "\" cx=\"" + number(ax.x(mid)) + "\" cy=\"" +
             number(yy) + "\"/>\n";
    }
    const double ly = kTop + 18 + 18 * double(k);
    svg += "<line x1=\"470\" x2=\"500\" y1=\"" + number(ly) + "\" y2=\"" + number(ly) + "\" stroke=\"" + colour +
           "\" stroke-width=\"2\"/>\n<text x=\"508\" y=\"" + number(ly) + "\" dominant-baseline=\"middle\">" +
           (ff ? "mu = " : "g = ") + number(o.values[k]) + "</text>\n";
  }
  svg += "</svg>\n";
  write_atomically(o.output, [&](const std::string& temp) {
    std::ofstream f(temp, std::ios::binary);
    f << svg;
    if (!f) throw Error("cannot write '" + o.output + "'");
  });
}

}  // namespace felt
