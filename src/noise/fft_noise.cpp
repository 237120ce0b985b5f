// Spectral synthesis of Gaussian noise with FFTW (single precision).
#include "noise/fft_noise.h"

#include <fftw3.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <mutex>

#include "math/hash_rng.h"
#include "util/error.h"
#include "util/fftw_planner.h"
#include "util/memory_limit.h"

namespace felt {

GridRef fft_noise(const Domain& domain, float l, uint32_t seed) {
  if (!(l > 0) || !std::isfinite(l)) throw Error("fftnoise correlation length must be positive");
  const int64_t nx = domain.cells()[0], ny = domain.cells()[1], nz = domain.cells()[2];
  if (nx > 4096 || ny > 4096 || nz > 4096) throw Error("fftnoise: at most 4096 cells per axis");
  const int64_t n = nx * ny * nz;
  const int64_t nzc = nz / 2 + 1;  // r2c keeps half of the last axis
  check_allocation(double(n) * 4 + double(nx * ny * nzc) * 8, "fftnoise over " + domain.describe());
  auto grid = std::make_shared<GridData>(domain, 1, 0.0f);
  float* real = fftwf_alloc_real(size_t(n));
  fftwf_complex* spec = fftwf_alloc_complex(size_t(nx * ny * nzc));
  if (!real || !spec) {
    fftwf_free(real);
    fftwf_free(spec);
    throw Error("fftnoise: out of memory");
  }
  fftwf_plan forward, backward;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    // FFTW is row-major: index (i, j, k) of an nx x ny x nz array is ((i ny) + j) nz + k.
    // FELT stores x fastest, so FFTW's first axis is our z.
    forward = fftwf_plan_dft_r2c_3d(int(nz), int(ny), int(nx), real, spec, FFTW_ESTIMATE);
    backward = fftwf_plan_dft_c2r_3d(int(nz), int(ny), int(nx), spec, real, FFTW_ESTIMATE);
  }
  // White noise: Box-Muller on counter-based uniforms, one pair per cell.
  for (int64_t c = 0; c < n; ++c) {
    const float u1 = std::max(unit_float(hash32(seed, uint32_t(c), 0x51u)), 1e-7f);
    const float u2 = unit_float(hash32(seed, uint32_t(c), 0xa3u));
    real[c] = std::sqrt(-2.0f * std::log(u1)) * std::cos(6.2831853f * u2);
  }
  fftwf_execute(forward);
  const Vec3 L = domain.lengths();
  const int64_t nxc = nx / 2 + 1;  // the halved axis is x (FFTW's last)
  for (int64_t kz = 0; kz < nz; ++kz)
    for (int64_t ky = 0; ky < ny; ++ky)
      for (int64_t kx = 0; kx < nxc; ++kx) {
        auto wave = [](int64_t k, int64_t cells, float len) {
          const int64_t s = k <= cells / 2 ? k : k - cells;
          return 6.2831853f * float(s) / len;
        };
        const float wx = wave(kx, nx, L.x), wy = wave(ky, ny, L.y), wz = wave(kz, nz, L.z);
        const float gain = std::exp(-0.5f * (wx * wx + wy * wy + wz * wz) * l * l);
        fftwf_complex& v = spec[(kz * ny + ky) * nxc + kx];
        v[0] *= gain;
        v[1] *= gain;
      }
  spec[0][0] = spec[0][1] = 0;  // zero mean
  fftwf_execute(backward);
  double sum2 = 0;
  for (int64_t c = 0; c < n; ++c) sum2 += double(real[c]) * double(real[c]);
  // A correlation length far beyond the domain filters out every non-constant wave (or
  // a domain of one cell has none): there is no variance to normalise.
  const bool flat = !(sum2 > 1e-12 * double(n));
  const float scale = flat ? 0.0f : float(1.0 / std::sqrt(sum2 / double(n)));
  float* out = grid->mutable_data();
  for (int64_t c = 0; c < n; ++c) out[c] = real[c] * scale;
  grid->set_outside(Outside::Periodic);
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftwf_destroy_plan(forward);
    fftwf_destroy_plan(backward);
  }
  fftwf_free(real);
  fftwf_free(spec);
  if (flat) {
    char length[32];
    std::snprintf(length, sizeof length, "%g", double(l));
    throw Error(std::string("fftnoise: correlation length ") + length + " leaves no variation over " +
                domain.describe() + "; use a length below the domain's size");
  }
  return grid;
}

}  // namespace felt
