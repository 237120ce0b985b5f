// Edge-avoiding a-trous passes over RGBA, with the luminance variance filtered alongside.
#include "render/denoise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/luminance.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {

namespace {

constexpr float kB3[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};

float luminance_of(const float* rgba) { return luminance(Vec3(rgba[0], rgba[1], rgba[2])); }

const ImageLayer& layer_of(const Image& img, const char* name, size_t channels) {
  const ImageLayer* l = img.layer(name);
  if (!l || l->channels.size() != channels || l->values.size() != size_t(img.width) * size_t(img.height) * channels)
    throw Error(std::string("render: denoise needs the image's ") + name +
                " layer, which only integrator = \"volpath\" writes");
  return *l;
}

}  // namespace

void denoise(Image& img, const DenoiseSettings& s) {
  const ImageLayer& albedo = layer_of(img, "albedo", 3);
  const ImageLayer& depth = layer_of(img, "depth", 1);
  const ImageLayer& variance = layer_of(img, "variance", 4);
  const int W = img.width, H = img.height;
  const size_t n = size_t(W) * size_t(H);
  std::vector<float> color = img.rgba, next(color.size());
  // The variance of each pixel's luminance (the channels' covariance left out) and of
  // its alpha, filtered with it.
  std::vector<float> var_l(n), var_a(n), next_l(n), next_a(n);
  for (size_t i = 0; i < n; ++i) {
    const float* v = variance.at(i);
    var_l[i] = 0.2126f * 0.2126f * v[0] + 0.7152f * 0.7152f * v[1] + 0.0722f * 0.0722f * v[2];
    var_a[i] = v[3];
  }
  PerThread<int> rows;
  for (int pass = 0, hole = 1; pass < s.passes; ++pass, hole *= 2) {
    for_each_batch(H, 1, rows, [&](int, int64_t y0, int64_t) {
      const int y = int(y0);
      for (int x = 0; x < W; ++x) {
        const size_t p = size_t(y) * size_t(W) + size_t(x);
        const float* cp = &color[4 * p];
        float* out = &next[4 * p];
        if (!(var_l[p] > 0) && !(var_a[p] > 0)) {  // noiseless: kept as it is
          std::copy(cp, cp + 4, out);
          next_l[p] = var_l[p], next_a[p] = var_a[p];
          continue;
        }
        const float lp = luminance_of(cp), zp = depth.at(p)[0];
        const float* ap = albedo.at(p);
        // The variance that scales the luminance's weight smoothed by a 3x3 Gaussian, as
        // SVGF's: an estimate from a few samples is noisy itself.
        float sum_g = 0, sum_gv = 0;
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) {
            const int qx = x + i, qy = y + j;
            if (qx < 0 || qx >= W || qy < 0 || qy >= H) continue;
            const float g = (i == 0 ? 0.5f : 0.25f) * (j == 0 ? 0.5f : 0.25f);
            sum_g += g, sum_gv += g * var_l[size_t(qy) * size_t(W) + size_t(qx)];
          }
        const float scale_l = s.sigma_luminance * std::sqrt(sum_gv / sum_g) + 1e-10f;
        const float scale_a = s.sigma_luminance * std::sqrt(var_a[p]) + s.sigma_alpha;
        float sum[4] = {0, 0, 0, 0}, weights = 0, sum_vl = 0, sum_va = 0;
        for (int j = -2; j <= 2; ++j) {
          const int qy = y + j * hole;
          if (qy < 0 || qy >= H) continue;
          for (int i = -2; i <= 2; ++i) {
            const int qx = x + i * hole;
            if (qx < 0 || qx >= W) continue;
            const size_t q = size_t(qy) * size_t(W) + size_t(qx);
            const float* cq = &color[4 * q];
            const float* aq = albedo.at(q);
            const float zq = depth.at(q)[0];
            float da = 0;
            for (int c = 0; c < 3; ++c) da = std::max(da, std::fabs(ap[c] - aq[c]));
            const float dz = zp > 0 && zq > 0 ? std::fabs(zp - zq) / (s.sigma_depth * std::max(zp, zq)) : 0.0f;
            const float e = std::fabs(lp - luminance_of(cq)) / scale_l + std::fabs(cp[3] - cq[3]) / scale_a +
                            (da * da) / (s.sigma_albedo * s.sigma_albedo) + dz;
            const float w = kB3[i + 2] * kB3[j + 2] * std::exp(-e);
            for (int c = 0; c < 4; ++c) sum[c] += w * cq[c];
            weights += w;
            sum_vl += w * w * var_l[q];
            sum_va += w * w * var_a[q];
          }
        }
        // The pixel itself has weight 9/64 at least: weights > 0.
        for (int c = 0; c < 4; ++c) out[c] = sum[c] / weights;
        next_l[p] = sum_vl / (weights * weights);
        next_a[p] = sum_va / (weights * weights);
      }
    });
    color.swap(next);
    var_l.swap(next_l);
    var_a.swap(next_a);
  }
  ImageLayer noisy{"noisy", {"R", "G", "B", "A"}, std::move(img.rgba)};
  img.rgba = std::move(color);
  img.layers.push_back(std::move(noisy));
}

}  // namespace felt
