// Environment radiance and its importance sampling over a lattice of (u, v) cells.
#include "render/environment.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/luminance.h"
#include "util/error.h"
#include "util/input_file.h"
#include "util/memory_limit.h"

namespace felt {

namespace {

using std::numbers::pi_v;

// The first index i with cdf[i + 1] > u among n cells (cdf: n + 1 ascending sums from 0
// to 1), and where u falls within that cell, in [0, 1).
int pick(const float* cdf, int n, float u, float* within) {
  const int i = std::clamp(int(std::upper_bound(cdf + 1, cdf + n, u) - (cdf + 1)), 0, n - 1);
  const float mass = cdf[i + 1] - cdf[i];
  *within = mass > 0 ? std::clamp((u - cdf[i]) / mass, 0.0f, std::nextafter(1.0f, 0.0f)) : 0.5f;
  return i;
}

void check_colour(const Vec3& c, const char* what) {
  for (int k = 0; k < 3; ++k)
    if (!(c[k] >= 0) || !std::isfinite(c[k]))
      throw Error(std::string("render: ") + what + " must be finite and non-negative");
}

}  // namespace

Environment Environment::constant(const Vec3& radiance) {
  check_colour(radiance, "sky");
  Environment e;
  if (std::max({radiance.x, radiance.y, radiance.z}) <= 0) return e;
  e.kind_ = Kind::Constant;
  e.constant_ = radiance;
  return e;
}

Environment Environment::gradient(const Vec3& zenith, const Vec3& horizon, const Vec3& ground) {
  check_colour(zenith, "sky");
  check_colour(horizon, "skyhorizon");
  check_colour(ground, "skyground");
  Environment e;
  e.kind_ = Kind::Gradient;
  e.zenith_ = zenith, e.horizon_ = horizon, e.ground_ = ground;
  // Rows of equal angle; the luminance is linear in y on each hemisphere and the horizon
  // is a row boundary, so its larger end value bounds it over a row.
  constexpr int kRows = 64;
  e.rows_ = kRows, e.cols_ = 1;
  std::vector<float> w(kRows);
  for (int r = 0; r < kRows; ++r) {
    const float y0 = std::cos(pi_v<float> * float(r) / kRows), y1 = std::cos(pi_v<float> * float(r + 1) / kRows);
    const float l = std::max(luminance(e.radiance(Vec3(0, y0, -std::sqrt(std::max(0.0f, 1 - y0 * y0))))),
                             luminance(e.radiance(Vec3(0, y1, -std::sqrt(std::max(0.0f, 1 - y1 * y1))))));
    w[size_t(r)] = std::max(l, 0.0f) * (y0 - y1);
  }
  e.build_distribution(w);
  return e;
}

Environment Environment::latlong(const std::string& path, float strength, float rotation_degrees) {
  if (!(strength >= 0) || !std::isfinite(strength)) throw Error("skymap: strength must be finite and non-negative");
  if (!std::isfinite(rotation_degrees)) throw Error("skymap: rotation must be finite");
  require_readable(path);
  Environment e;
  e.kind_ = Kind::Map;
  e.cos_rot_ = std::cos(rotation_degrees * (pi_v<float> / 180));
  e.sin_rot_ = std::sin(rotation_degrees * (pi_v<float> / 180));
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i data = file.header().dataWindow();
    for (const char* n : {"R", "G", "B"})
      if (!file.header().channels().findChannel(n))
        throw Error("the sky map '" + path + "' has no channel " + std::string(n) + " (an RGB latitude-longitude EXR)");
    const int64_t w = int64_t(data.max.x) - data.min.x + 1, h = int64_t(data.max.y) - data.min.y + 1;
    if (w < 1 || h < 1 || w > 1 << 16 || h > 1 << 16) throw Error("the sky map '" + path + "' has no sensible size");
    // The pixels, and the sampling tables over them.
    check_allocation(double(w) * double(h) * 6 * sizeof(float), "the sky map '" + path + "'");
    e.width_ = int(w), e.height_ = int(h);
    e.rgb_.assign(size_t(w * h * 3), 0.0f);
    Imf::FrameBuffer fb;
    const size_t xs = 3 * sizeof(float), ys = xs * size_t(w);
    char* base = reinterpret_cast<char*>(e.rgb_.data()) - ptrdiff_t(data.min.x) * ptrdiff_t(xs) -
                 ptrdiff_t(data.min.y) * ptrdiff_t(ys);
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
    file.setFrameBuffer(fb);
    file.readPixels(data.min.y, data.max.y);
  } catch (const Error&) { throw; } catch (const std::exception& ex) {
    throw Error("cannot read the sky map '" + path + "': " + ex.what());
  }
  for (float& v : e.rgb_) {
    if (!(v >= 0) || !std::isfinite(v))
      throw Error("the sky map '" + path + "' holds a negative or non-finite radiance");
    v *= strength;
  }
  // Each pixel's weight: the largest luminance of it and its neighbours (the bilinear
  // lookup reaches them), times its row's solid angle.
  const int W = e.width_, H = e.height_;
  std::vector<float> lum(size_t(W) * size_t(H)), weight(lum.size());
  for (size_t i = 0; i < lum.size(); ++i) lum[i] = luminance(Vec3(e.rgb_[3 * i], e.rgb_[3 * i + 1], e.rgb_[3 * i + 2]));
  for (int j = 0; j < H; ++j) {
    const float area = std::cos(pi_v<float> * float(j) / float(H)) - std::cos(pi_v<float> * float(j + 1) / float(H));
    for (int i = 0; i < W; ++i) {
      float m = 0;
      for (int b = std::max(j - 1, 0); b <= std::min(j + 1, H - 1); ++b)
        for (int a = -1; a <= 1; ++a) m = std::max(m, lum[size_t(b) * size_t(W) + size_t((i + a + W) % W)]);
      weight[size_t(j) * size_t(W) + size_t(i)] = m * area;
    }
  }
  e.rows_ = H, e.cols_ = W;
  e.build_distribution(weight);
  return e;
}

void Environment::build_distribution(const std::vector<float>& weights) {
  // Sums in double: a large map's cumulative sums lose its faint cells in float.
  double total = 0;
  for (float w : weights) total += double(w);
  if (!(total > 0)) {  // all black
    *this = Environment();
    return;
  }
  row_cdf_.assign(size_t(rows_) + 1, 0.0f);
  cell_cdf_.assign(size_t(rows_) * size_t(cols_ + 1), 0.0f);
  cell_pdf_.assign(weights.size(), 0.0f);
  double running = 0;
  for (int r = 0; r < rows_; ++r) {
    const float* w = &weights[size_t(r) * size_t(cols_)];
    float* cdf = &cell_cdf_[size_t(r) * size_t(cols_ + 1)];
    double row = 0;
    for (int c = 0; c < cols_; ++c) row += double(w[c]);
    double in_row = 0;
    for (int c = 0; c < cols_; ++c) {
      in_row += double(w[c]);
      cdf[c + 1] = row > 0 ? float(in_row / row) : float(c + 1) / float(cols_);
      cell_pdf_[size_t(r) * size_t(cols_) + size_t(c)] = float(double(w[c]) / total * double(rows_) * double(cols_));
    }
    running += row;
    row_cdf_[size_t(r) + 1] = float(running / total);
  }
  row_cdf_.back() = 1;
}

void Environment::to_uv(const Vec3& d, float* u, float* v) const {
  const float x = cos_rot_ * d.x - sin_rot_ * d.z, z = sin_rot_ * d.x + cos_rot_ * d.z;
  *u = std::clamp(0.5f + std::atan2(x, -z) / (2 * pi_v<float>), 0.0f, 1.0f);
  *v = std::clamp(std::acos(std::clamp(d.y, -1.0f, 1.0f)) / pi_v<float>, 0.0f, 1.0f);
}

Vec3 Environment::from_uv(float u, float v) const {
  const float phi = (u - 0.5f) * 2 * pi_v<float>, theta = v * pi_v<float>;
  const float s = std::sin(theta);
  const float x = s * std::sin(phi), z = -s * std::cos(phi);
  return Vec3(cos_rot_ * x + sin_rot_ * z, std::cos(theta), -sin_rot_ * x + cos_rot_ * z);
}

Vec3 Environment::radiance(const Vec3& d) const {
  switch (kind_) {
    case Kind::Black: return Vec3(0, 0, 0);
    case Kind::Constant: return constant_;
    case Kind::Gradient: {
      const float y = std::clamp(d.y, -1.0f, 1.0f);
      return y >= 0 ? horizon_ * (1 - y) + zenith_ * y : horizon_ * (1 + y) + ground_ * (-y);
    }
    case Kind::Map: {
      // Bilinear between pixel centres, wrapping around in u, held at the poles.
      float u, v;
      to_uv(d, &u, &v);
      const float x = u * float(width_) - 0.5f, y = std::clamp(v * float(height_) - 0.5f, 0.0f, float(height_ - 1));
      const float fx = std::floor(x), fy = std::floor(y);
      const float ax = x - fx, ay = y - fy;
      const int i0 = (int(fx) % width_ + width_) % width_, i1 = (i0 + 1) % width_;
      const int j0 = int(fy), j1 = std::min(j0 + 1, height_ - 1);
      auto at = [&](int i, int j) {
        const float* p = &rgb_[3 * (size_t(j) * size_t(width_) + size_t(i))];
        return Vec3(p[0], p[1], p[2]);
      };
      return (at(i0, j0) * (1 - ax) + at(i1, j0) * ax) * (1 - ay) + (at(i0, j1) * (1 - ax) + at(i1, j1) * ax) * ay;
    }
  }
  return Vec3(0, 0, 0);
}

Environment::Sample Environment::sample(float u1, float u2) const {
  Sample s;
  if (kind_ == Kind::Black) return s;
  if (kind_ == Kind::Constant) {  // uniform over the sphere
    const float y = 1 - 2 * u1, r = std::sqrt(std::max(0.0f, 1 - y * y)), phi = 2 * pi_v<float> * u2;
    s.direction = Vec3(r * std::cos(phi), y, r * std::sin(phi));
    s.radiance = constant_;
    s.pdf = 1 / (4 * pi_v<float>);
    return s;
  }
  float fv, fu;
  const int r = pick(row_cdf_.data(), rows_, u1, &fv);
  const int c = pick(&cell_cdf_[size_t(r) * size_t(cols_ + 1)], cols_, u2, &fu);
  const float u = (float(c) + fu) / float(cols_), v = (float(r) + fv) / float(rows_);
  if (!(std::sin(v * pi_v<float>) > 0)) return s;
  s.direction = from_uv(u, v);
  s.radiance = radiance(s.direction);
  // The density of the cell the direction falls in: the draw's own, but for rounding
  // at a cell's edge, and the one MIS weighs phase draws against.
  s.pdf = pdf(s.direction);
  return s;
}

float Environment::pdf(const Vec3& d) const {
  if (kind_ == Kind::Black) return 0;
  if (kind_ == Kind::Constant) return 1 / (4 * pi_v<float>);
  float u, v;
  to_uv(d, &u, &v);
  const float sin_theta = std::sin(v * pi_v<float>);
  if (!(sin_theta > 0)) return 0;
  const int c = std::min(int(u * float(cols_)), cols_ - 1), r = std::min(int(v * float(rows_)), rows_ - 1);
  return cell_pdf_[size_t(r) * size_t(cols_) + size_t(c)] / (2 * pi_v<float> * pi_v<float> * sin_theta);
}

}  // namespace felt
