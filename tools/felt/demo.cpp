// The demo job: builds a field, evaluates it and its gradient over an image in parallel.
#include "demo.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "field/evaluate.h"
#include "image/png_io.h"
#include "noise/noise_fields.h"

namespace felt {

void run_demo(const DemoOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Field x = identity();
  const Field fs = fractal_sum(perlin(), 4, 2.0f, 2.1f, 0.5f);
  const Field ls = Field(0.6f) - length(x) + Field(0.35f) * abs(compose(fs, normalize(x)));
  const Field normal = -normalize(grad(ls));
  const Tape prog = compile({ls, normal});

  const float aspect = float(o.width) / float(o.height);
  std::vector<Vec3> points;
  points.reserve(size_t(o.width) * size_t(o.height));
  for (int py = 0; py < o.height; ++py)
    for (int px = 0; px < o.width; ++px) {
      const float u = ((float(px) + 0.5f) / float(o.width) * 2 - 1) * aspect;
      const float v = 1 - (float(py) + 0.5f) / float(o.height) * 2;
      points.push_back({u, v, 0.05f});
    }
  const std::vector<float> values = evaluate_points(prog, points);
  const size_t n = points.size();
  std::vector<uint8_t> rgba(n * 4);
  const Vec3 light = normalize(Vec3(-0.5f, 0.7f, 0.6f));
  for (size_t i = 0; i < n; ++i) {
    const float l = values[i];
    Vec3 c;
    if (l >= 0) {
      const Vec3 nrm(values[n + i], values[2 * n + i], values[3 * n + i]);
      const float diffuse = std::max(0.0f, -dot(nrm, light));
      c = Vec3(0.95f, 0.55f, 0.25f) * (0.15f + 0.85f * diffuse);
    } else {
      const float band = 0.5f + 0.5f * std::cos(l * 60.0f);
      const float fade = std::exp(3 * l);
      c = Vec3(0.15f, 0.25f, 0.45f) * (0.3f + 0.7f * band * fade);
    }
    rgba[4 * i] = linear_to_srgb8(c.x);
    rgba[4 * i + 1] = linear_to_srgb8(c.y);
    rgba[4 * i + 2] = linear_to_srgb8(c.z);
    rgba[4 * i + 3] = 255;
  }
  write_png(o.output, o.width, o.height, rgba);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "felt: wrote %s (%dx%d, %zu points with exact gradients, %.2f s, %.1f M points/s)\n",
               o.output.c_str(), o.width, o.height, n, secs, double(n) / secs * 1e-6);
}

}  // namespace felt
