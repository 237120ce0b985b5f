// FFT projection onto divergence-free velocities: periodic (r2c/c2r) and closed walls
// (sine/cosine r2r), each 3D transform run as plane and column transforms on all cores.
#include "fluid/fftdivfree.h"

#include <fftw3.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include "field/evaluator.h"
#include "field/tape.h"
#include "grid/cell_centres.h"
#include "grid/grid_leaf.h"
#include "util/error.h"
#include "util/fftw_planner.h"
#include "util/memory_limit.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct FftwFree {
  void operator()(float* p) const { fftwf_free(p); }
};
// FFTW's allocator aligns every buffer alike, which its new-array execute functions need.
using FloatBuffer = std::unique_ptr<float[], FftwFree>;

FloatBuffer alloc_floats(int64_t n) {
  float* p = fftwf_alloc_real(size_t(std::max<int64_t>(n, 1)));
  if (!p) throw Error("fftdivfree: out of memory");
  return FloatBuffer(p);
}

// Where the spectra live. Periodic rows hold nx/2 + 1 complex numbers (r2c keeps half
// of the x axis), closed rows nx reals. Planes are padded to 64 bytes so that every
// plane has the alignment its plan was made for.
struct Layout {
  int64_t nx, ny, nz;
  bool periodic;
  int64_t row() const { return periodic ? 2 * (nx / 2 + 1) : nx; }  // floats
  int64_t plane() const { return (ny * row() + 15) / 16 * 16; }     // floats
  int64_t slab() const { return nz * row(); }                       // floats: one y row of every plane
};

// The transforms of one layout, planned once. FFTW_ESTIMATE plans depend only on the
// sizes, so every run computes the same bits; each runs on one thread, many at once.
struct Plans {
  // Per velocity component: closed walls take a sine series along the component's own
  // axis and cosines along the others; periodic components share one set.
  fftwf_plan plane_forward[3] = {}, plane_inverse[3] = {}, column_forward[3] = {}, column_inverse[3] = {};
  std::vector<fftwf_plan> owned;
  bool periodic;

  // Component c's xy plane: samples `real` to its spectrum `spec`, and back.
  void forward_plane(int c, float* real, float* spec) const {
    if (periodic) fftwf_execute_dft_r2c(plane_forward[c], real, reinterpret_cast<fftwf_complex*>(spec));
    else fftwf_execute_r2r(plane_forward[c], real, spec);
  }
  void inverse_plane(int c, float* spec, float* real) const {
    if (periodic) fftwf_execute_dft_c2r(plane_inverse[c], reinterpret_cast<fftwf_complex*>(spec), real);
    else fftwf_execute_r2r(plane_inverse[c], spec, real);
  }
  // Component c's z columns of one slab, in place.
  void columns(int c, bool forward, float* slab) const {
    const fftwf_plan p = forward ? column_forward[c] : column_inverse[c];
    if (periodic) {
      auto* cs = reinterpret_cast<fftwf_complex*>(slab);
      fftwf_execute_dft(p, cs, cs);
    } else {
      fftwf_execute_r2r(p, slab, slab);
    }
  }

  explicit Plans(const Layout& l) : periodic(l.periodic) {
    const int nx = int(l.nx), ny = int(l.ny), nz = int(l.nz);
    FloatBuffer real = alloc_floats(l.nx * l.ny), spec = alloc_floats(l.plane()), slab = alloc_floats(l.slab());
    auto keep = [&](fftwf_plan p) {
      if (!p)
        throw Error("fftdivfree: FFTW could not plan a transform of " + std::to_string(nx) + "x" + std::to_string(ny) +
                    "x" + std::to_string(nz));
      owned.push_back(p);
      return p;
    };
    constexpr unsigned kFlags = FFTW_ESTIMATE | FFTW_DESTROY_INPUT;
    // FFTW is row-major and FELT stores x fastest, so a plane is ny rows of nx.
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    if (l.periodic) {
      auto* cspec = reinterpret_cast<fftwf_complex*>(spec.get());
      auto* cslab = reinterpret_cast<fftwf_complex*>(slab.get());
      const int nxc = nx / 2 + 1;
      fftwf_plan pf = keep(fftwf_plan_dft_r2c_2d(ny, nx, real.get(), cspec, kFlags));
      fftwf_plan pi = keep(fftwf_plan_dft_c2r_2d(ny, nx, cspec, real.get(), kFlags));
      fftwf_plan cf =
          keep(fftwf_plan_many_dft(1, &nz, nxc, cslab, nullptr, nxc, 1, cslab, nullptr, nxc, 1, FFTW_FORWARD, kFlags));
      fftwf_plan ci =
          keep(fftwf_plan_many_dft(1, &nz, nxc, cslab, nullptr, nxc, 1, cslab, nullptr, nxc, 1, FFTW_BACKWARD, kFlags));
      for (int c = 0; c < 3; ++c) {
        plane_forward[c] = pf;
        plane_inverse[c] = pi;
        column_forward[c] = cf;
        column_inverse[c] = ci;
      }
      return;
    }
    // DST-II / DCT-II forward (RODFT10 / REDFT10), their inverses DST-III / DCT-III.
    auto forward_kind = [](bool normal) { return normal ? FFTW_RODFT10 : FFTW_REDFT10; };
    auto inverse_kind = [](bool normal) { return normal ? FFTW_RODFT01 : FFTW_REDFT01; };
    for (int c = 0; c < 3; ++c) {
      plane_forward[c] =
          keep(fftwf_plan_r2r_2d(ny, nx, real.get(), spec.get(), forward_kind(c == 1), forward_kind(c == 0), kFlags));
      plane_inverse[c] =
          keep(fftwf_plan_r2r_2d(ny, nx, spec.get(), real.get(), inverse_kind(c == 1), inverse_kind(c == 0), kFlags));
      const fftw_r2r_kind zf = forward_kind(c == 2), zi = inverse_kind(c == 2);
      column_forward[c] =
          keep(fftwf_plan_many_r2r(1, &nz, nx, slab.get(), nullptr, nx, 1, slab.get(), nullptr, nx, 1, &zf, kFlags));
      column_inverse[c] =
          keep(fftwf_plan_many_r2r(1, &nz, nx, slab.get(), nullptr, nx, 1, slab.get(), nullptr, nx, 1, &zi, kFlags));
    }
  }
  ~Plans() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftwf_plan p : owned) fftwf_destroy_plan(p);
  }
  Plans(const Plans&) = delete;
  Plans& operator=(const Plans&) = delete;
};

// A simulation projects the same shape every frame: its plans are made once, and its
// spectra stay allocated for the next frame (fresh ones cost a page fault per 4 KiB).
// Four shapes are kept; a fifth evicts one (the first in key order).
struct Shape {
  explicit Shape(const Layout& l) : plans(l) {}
  const Plans plans;
  std::mutex busy;         // held by the projection using the spectra
  FloatBuffer spectra[3];  // allocated on first use
};

std::shared_ptr<Shape> shape_for(const Layout& l) {
  // Never destroyed: plans outlive every caller, and destroying them at exit would need
  // the planner's lock after it may be gone.
  static std::mutex mutex;
  static auto* cache = new std::map<std::tuple<bool, int64_t, int64_t, int64_t>, std::shared_ptr<Shape>>;
  const auto key = std::make_tuple(l.periodic, l.nx, l.ny, l.nz);
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache->find(key);
  if (it != cache->end()) return it->second;
  if (cache->size() >= 4) cache->erase(cache->begin());
  auto shape = std::make_shared<Shape>(l);
  cache->emplace(key, shape);
  return shape;
}

// Periodic wavenumber of spectral index s along an axis of n cells and length L; the
// Nyquist wave (s = n / 2, n even) is flagged: its derivative is invisible at samples.
struct Wave {
  float k;
  bool nyquist;
};
Wave periodic_wave(int64_t s, int64_t n, float length) {
  if (n % 2 == 0 && s == n / 2) return {0.0f, true};
  const int64_t signed_s = s <= n / 2 ? s : s - n;
  return {float(2 * kPi * double(signed_s) / double(length)), false};
}

// P = I - k k^T / |k|^2 on each (kx, ky, kz) of one y row of every plane (the slab
// holds the three components' column-transformed rows), scaled by 1/n for the inverse.
void project_periodic_slab(const Layout& l, const std::vector<Wave> waves[3], int64_t y, float* const slab[3]) {
  const int64_t nxc = l.nx / 2 + 1;
  const float scale = float(1.0 / (double(l.nx) * double(l.ny) * double(l.nz)));
  const Wave wy = waves[1][size_t(y)];
  for (int64_t z = 0; z < l.nz; ++z) {
    const Wave wz = waves[2][size_t(z)];
    for (int64_t x = 0; x < nxc; ++x) {
      const Wave wx = waves[0][size_t(x)];
      float* a = slab[0] + 2 * (z * nxc + x);
      float* b = slab[1] + 2 * (z * nxc + x);
      float* c = slab[2] + 2 * (z * nxc + x);
      if (wx.nyquist) a[0] = a[1] = 0;
      if (wy.nyquist) b[0] = b[1] = 0;
      if (wz.nyquist) c[0] = c[1] = 0;
      const float k2 = wx.k * wx.k + wy.k * wy.k + wz.k * wz.k;
      // d = (k . u) / |k|^2, removed along k; the 1/n of the inverse transforms rides along.
      const float over = k2 > 0 ? 1.0f / k2 : 0.0f;
      for (int part = 0; part < 2; ++part) {  // real, imaginary
        const float d = (wx.k * a[part] + wy.k * b[part] + wz.k * c[part]) * over;
        a[part] = (a[part] - wx.k * d) * scale;
        b[part] = (b[part] - wy.k * d) * scale;
        c[part] = (c[part] - wz.k * d) * scale;
      }
    }
  }
}

// The closed box: pressure modes cos(kx x) cos(ky y) cos(kz z) with k = pi (m, p, q) / L.
// Component x of mode (m, p, q) is the sine coefficient m of x (stored at m - 1), so
// the three components of one mode sit at shifted places: x at (m - 1, p, q), y at
// (m, p - 1, q), z at (m, p, q - 1). The slab holds row p of the x and z spectra and row
// p - 1 of the y spectrum. The sine Nyquist entries (index n, stored at n - 1) have no
// pressure mode and are zeroed.
void project_closed_slab(const Layout& l, const Vec3& lengths, int64_t y, float* const slab[3]) {
  const int64_t nx = l.nx, nz = l.nz;
  const float scale = float(1.0 / (8.0 * double(l.nx) * double(l.ny) * double(l.nz)));
  const float ky = float(kPi * double(y) / double(lengths.y));
  float* sx = slab[0];
  float* sy = y >= 1 ? slab[1] : nullptr;
  float* sz = slab[2];
  for (int64_t q = 0; q < nz; ++q) {
    const float kz = float(kPi * double(q) / double(lengths.z));
    for (int64_t m = 0; m < nx; ++m) {
      const float kx = float(kPi * double(m) / double(lengths.x));
      float* a = m >= 1 ? &sx[q * nx + m - 1] : nullptr;
      float* b = sy ? &sy[q * nx + m] : nullptr;
      float* c = q >= 1 ? &sz[(q - 1) * nx + m] : nullptr;
      const float av = a ? *a : 0.0f, bv = b ? *b : 0.0f, cv = c ? *c : 0.0f;
      const float k2 = kx * kx + ky * ky + kz * kz;
      if (!(k2 > 0)) continue;
      const float d = (kx * av + ky * bv + kz * cv) / k2;
      if (a) *a = av - kx * d;
      if (b) *b = bv - ky * d;
      if (c) *c = cv - kz * d;
    }
  }
  for (int64_t q = 0; q < nz; ++q) sx[q * nx + nx - 1] = 0;
  for (int64_t m = 0; m < nx; ++m) sz[(nz - 1) * nx + m] = 0;
  for (float* s : {sx, sy, sz})
    if (s)
      for (int64_t i = 0; i < l.slab(); ++i) s[i] *= scale;
}

struct PlaneState {
  std::unique_ptr<PointEvaluator> evaluator;
  FloatBuffer real[3];
};

}  // namespace

GridRef fft_divergence_free(const Field& u, const Domain& region, FlowBoundary boundary) {
  if (!u.valid() || u.type() != FieldType::Vector) throw Error("fftdivfree: the velocity must be a vectorfield");
  const Layout l{region.cells()[0], region.cells()[1], region.cells()[2], boundary == FlowBoundary::Periodic};
  if (l.nx > (1 << 20) || l.ny > (1 << 20) || l.nz > (1 << 20))
    throw Error("fftdivfree: at most 1048576 cells per axis, got " + region.describe());
  // Three spectra, the result and the planes' scratch.
  check_allocation(3.0 * double(l.nz) * double(l.plane()) * 4 + 3.0 * double(region.cell_count()) * 4,
                   "fftdivfree over " + region.describe());
  auto result = std::make_shared<GridData>(region, 3, 0.0f, GridData::Unset{});  // step 3 writes every cell
  const std::shared_ptr<Shape> shape = shape_for(l);
  const Plans* plans = &shape->plans;
  // The shape's spectra, unless another projection of the same shape holds them now.
  std::unique_lock<std::mutex> own(shape->busy, std::try_to_lock);
  FloatBuffer own_spectra[3];
  FloatBuffer* spectrum = own.owns_lock() ? shape->spectra : own_spectra;
  for (int c = 0; c < 3; ++c)
    if (!spectrum[c]) spectrum[c] = alloc_floats(l.nz * l.plane());
  const Mat3& axes = region.rotation();
  const bool rotated = !(axes == Mat3::identity());
  const Vec3 lengths = region.lengths();
  const int64_t plane_cells = l.nx * l.ny;
  Progress progress("fftdivfree", 2 * l.nz + l.ny);

  // 1. Sample each xy plane (in the region's own axes) and transform it.
  // A velocity cached on the region's own cells (the previous frame's projection, a
  // cacheread): its values are copied as they are.
  const GridRef* same_cells = grid_on_cells(u, region);
  const GridData* cached =
      same_cells && (*same_cells)->components() == 3 && !(*same_cells)->sparse() ? same_cells->get() : nullptr;
  const Tape tape = compile({cached ? Field(Vec3(0, 0, 0)) : u});
  PerThread<PlaneState> plane_state([&] {
    PlaneState s;
    s.evaluator = make_point_evaluator(tape);
    for (FloatBuffer& r : s.real) r = alloc_floats(plane_cells);
    return s;
  });
  // `at` gives the cell's position, wanted only for the message.
  auto store = [&](PlaneState& s, int64_t q, const Vec3& w, auto at) {
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
      char where[96];
      const Vec3 p = at();
      std::snprintf(where, sizeof where, "(%g, %g, %g)", double(p.x), double(p.y), double(p.z));
      throw Error(std::string("fftdivfree: the velocity is not finite at ") + where);
    }
    const Vec3 along = rotated ? w * axes : w;  // components along the region's axes
    for (int c = 0; c < 3; ++c) s.real[c][q] = along[c];
  };
  auto sample_plane = [&](PlaneState& s, int64_t z) {
    eval_cell_centres(
        *s.evaluator, region, z * plane_cells, plane_cells,
        [&](int64_t first, int64_t m, float* const* vals, const float* xs, const float* ys, const float* zs) {
          for (int64_t q = 0; q < m; ++q)
            store(s, first - z * plane_cells + q, Vec3(vals[0][q], vals[1][q], vals[2][q]),
                  [&] { return Vec3(xs[q], ys[q], zs[q]); });
        });
  };
  for_each_batch(
      l.nz, 1, plane_state,
      [&](PlaneState& s, int64_t z, int64_t) {
        if (cached) {
          const float* v = cached->data() + z * plane_cells * 3;
          for (int64_t q = 0; q < plane_cells; ++q)
            store(s, q, Vec3(v[3 * q], v[3 * q + 1], v[3 * q + 2]),
                  [&] { return region.cell_center(q % l.nx, q / l.nx, z); });
        } else {
          sample_plane(s, z);
        }
        for (int c = 0; c < 3; ++c) plans->forward_plane(c, s.real[c].get(), spectrum[c].get() + z * l.plane());
      },
      &progress);

  // 2. For each y row: transform the z columns, project, transform back.
  struct Slabs {
    FloatBuffer s[3];
  };
  PerThread<Slabs> slab_state([&] {
    Slabs b;
    for (FloatBuffer& s : b.s) s = alloc_floats(l.slab());
    return b;
  });
  const int64_t row = l.row();
  std::vector<Wave> waves[3];
  if (l.periodic)
    for (int a = 0; a < 3; ++a)
      for (int64_t i = 0; i < (a == 0 ? l.nx / 2 + 1 : region.cells()[size_t(a)]); ++i)
        waves[a].push_back(periodic_wave(i, region.cells()[size_t(a)], lengths[a]));
  for_each_batch(
      l.ny, 1, slab_state,
      [&](Slabs& b, int64_t y, int64_t) {
        // The closed y spectrum contributes its row y - 1 (see project_closed_slab).
        const int64_t source_row[3] = {y, l.periodic ? y : y - 1, y};
        float* slab[3] = {b.s[0].get(), b.s[1].get(), b.s[2].get()};
        for (int c = 0; c < 3; ++c) {
          if (source_row[c] < 0) continue;
          for (int64_t z = 0; z < l.nz; ++z)
            std::memcpy(slab[c] + z * row, spectrum[c].get() + z * l.plane() + source_row[c] * row,
                        size_t(row) * sizeof(float));
          plans->columns(c, true, slab[c]);
        }
        if (l.periodic) project_periodic_slab(l, waves, y, slab);
        else project_closed_slab(l, lengths, y, slab);
        for (int c = 0; c < 3; ++c) {
          if (source_row[c] < 0) continue;
          plans->columns(c, false, slab[c]);
          for (int64_t z = 0; z < l.nz; ++z)
            std::memcpy(spectrum[c].get() + z * l.plane() + source_row[c] * row, slab[c] + z * row,
                        size_t(row) * sizeof(float));
        }
        // The y spectrum's sine Nyquist row (ny - 1) has no pressure mode: the last task,
        // the only one that owns it, clears it.
        if (!l.periodic && y == l.ny - 1)
          for (int64_t z = 0; z < l.nz; ++z)
            std::memset(spectrum[1].get() + z * l.plane() + (l.ny - 1) * row, 0, size_t(row) * sizeof(float));
      },
      &progress);

  // 3. Transform each plane back and store world-space vectors.
  float* out = result->mutable_data();
  for_each_batch(
      l.nz, 1, plane_state,
      [&](PlaneState& s, int64_t z, int64_t) {
        for (int c = 0; c < 3; ++c) plans->inverse_plane(c, spectrum[c].get() + z * l.plane(), s.real[c].get());
        float* o = out + z * plane_cells * 3;
        for (int64_t q = 0; q < plane_cells; ++q) {
          const Vec3 along(s.real[0][q], s.real[1][q], s.real[2][q]);
          const Vec3 w = rotated ? axes * along : along;
          o[3 * q] = w.x;
          o[3 * q + 1] = w.y;
          o[3 * q + 2] = w.z;
        }
      },
      &progress);
  if (l.periodic) result->set_outside(Outside::Periodic);
  return result;
}

}  // namespace felt
