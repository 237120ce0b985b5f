// Phase function evaluation, with the Fournier-Forand removable singularity handled.
#include "render/phase.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace felt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Fournier-Forand, eq. A.9, as a function of s = sin^2(theta / 2).
double ff(double n, double nu, double s) {
  const double k = 4.0 / (3.0 * (n - 1) * (n - 1));
  const double d180 = k;
  const double back = (1 - std::pow(d180, nu)) / (16 * kPi * (d180 - 1) * std::pow(d180, nu));
  const double cos_t = 1 - 2 * s;
  const double tail = back * (3 * cos_t * cos_t - 1);
  s = std::max(s, 1e-300);  // the forward peak is integrable but infinite at theta = 0
  const double d = k * s;
  const double e = 1 - d;
  if (std::fabs(e) < 1e-4) {
    // delta -> 1 (e = 1 - delta -> 0): the bracket and (1 - delta)^2 both vanish.
    // With 1 - d^nu = nu e - a1 e^2 + a2 e^3 + O(e^4),
    //   nu e - (1 - d^nu)          = a1 e^2 - a2 e^3
    //   d (1 - d^nu) - nu e        = -(a1 + nu) e^2 + (a1 + a2) e^3
    // so bracket / e^2 is finite and continuous through delta = 1.
    const double a1 = nu * (nu - 1) / 2, a2 = nu * (nu - 1) * (nu - 2) / 6;
    const double bracket_over_e2 = a1 - a2 * e + (-(a1 + nu) + (a1 + a2) * e) / s;
    return bracket_over_e2 / (4 * kPi * std::pow(d, nu)) + tail;
  }
  const double dnu = std::pow(d, nu);
  const double bracket = nu * e - (1 - dnu) + (d * (1 - dnu) - nu * e) / s;
  return bracket / (4 * kPi * e * e * dnu) + tail;
}

}  // namespace

Phase Phase::isotropic() { return Phase(); }

Phase Phase::henyey_greenstein(double g) {
  if (!(g > -1 && g < 1))
    throw Error("Henyey-Greenstein g must be between -1 and 1 (exclusive), got " + std::to_string(g));
  Phase p;
  p.kind_ = PhaseKind::HenyeyGreenstein;
  p.g_ = g;
  return p;
}

Phase Phase::fournier_forand(double n, double mu) {
  if (!(n > 1 && n < 2)) throw Error("Fournier-Forand n must be between 1 and 2, got " + std::to_string(n));
  if (!(mu > 1 && mu < 5.5)) throw Error("Fournier-Forand mu must be between 1 and 5.5, got " + std::to_string(mu));
  Phase p;
  p.kind_ = PhaseKind::FournierForand;
  p.n_ = n;
  p.mu_ = mu;
  return p;
}

Phase Phase::fournier_forand_backscatter(double n, double backscatter) {
  if (!(backscatter > 0 && backscatter < 0.5))
    throw Error("Fournier-Forand backscatter fraction must be between 0 and 0.5, got " + std::to_string(backscatter));
  // The backscatter fraction grows monotonically with mu: bisect.
  double lo = 3.0001, hi = 5.4999;
  if (fournier_forand(n, lo).backscatter_fraction() > backscatter ||
      fournier_forand(n, hi).backscatter_fraction() < backscatter)
    throw Error("no Fournier-Forand mu in (3, 5.5) gives backscatter " + std::to_string(backscatter) +
                " for n = " + std::to_string(n));
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fournier_forand(n, mid).backscatter_fraction() < backscatter ? lo : hi) = mid;
  }
  return fournier_forand(n, 0.5 * (lo + hi));
}

double Phase::at_angle(double theta) const {
  if (kind_ != PhaseKind::FournierForand) return (*this)(std::cos(theta));
  const double half = std::sin(theta / 2);
  return ff(n_, (3 - mu_) / 2, half * half);
}

double Phase::operator()(double cos_theta) const {
  switch (kind_) {
    case PhaseKind::Isotropic: return 1.0;
    case PhaseKind::HenyeyGreenstein: {
      const double denom = 1 + g_ * g_ - 2 * g_ * cos_theta;
      return (1 - g_ * g_) / (4 * kPi * denom * std::sqrt(denom));
    }
    case PhaseKind::FournierForand: return ff(n_, (3 - mu_) / 2, std::max((1 - cos_theta) / 2, 2.5e-9));
  }
  return 1.0;
}

PhaseSampler::PhaseSampler(const Phase& phase) : phase_(phase) {
  if (phase.kind() != PhaseKind::FournierForand) return;
  // Bin edges theta_i = pi (i / N)^3: the first bins a few 1e-10 wide, where the forward
  // peak lives; each bin's mass 2 pi int p(theta) sin(theta) dtheta by Simpson's rule.
  constexpr int kBins = 4096;
  theta_.resize(kBins + 1);
  cdf_.assign(kBins + 1, 0.0);
  for (int i = 0; i <= kBins; ++i) theta_[size_t(i)] = kPi * std::pow(double(i) / kBins, 3);
  auto f = [&](double t) { return 2 * kPi * phase.at_angle(t) * std::sin(t); };
  for (int i = 0; i < kBins; ++i) {
    const double a = theta_[size_t(i)], b = theta_[size_t(i) + 1];
    cdf_[size_t(i) + 1] = cdf_[size_t(i)] + (b - a) / 6 * (f(a) + 4 * f(0.5 * (a + b)) + f(b));
  }
  const double total = cdf_.back();
  for (double& c : cdf_) c /= total;
}

double PhaseSampler::value(double cos_theta) const {
  return phase_.kind() == PhaseKind::Isotropic ? 1 / (4 * kPi) : phase_(cos_theta);
}

double PhaseSampler::sample(double u, double* weight) const {
  *weight = 1;
  switch (phase_.kind()) {
    case PhaseKind::Isotropic: return 1 - 2 * u;
    case PhaseKind::HenyeyGreenstein: {
      const double g = phase_.g();
      if (std::fabs(g) < 1e-3) {  // too near isotropic to invert stably: a uniform draw, weighed
        const double c = 1 - 2 * u;
        *weight = 4 * kPi * phase_(c);
        return c;
      }
      const double q = (1 - g * g) / (1 - g + 2 * g * u);
      return std::clamp((1 + g * g - q * q) / (2 * g), -1.0, 1.0);
    }
    case PhaseKind::FournierForand: {
      // The bin u falls in, then theta uniform within it: the density over the sphere
      // there is (its mass / its width) / (2 pi sin theta).
      const size_t i = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
      const size_t bin = std::clamp<size_t>(i, 1, cdf_.size() - 1) - 1;
      const double a = theta_[bin], b = theta_[bin + 1], mass = cdf_[bin + 1] - cdf_[bin];
      const double within = mass > 0 ? (u - cdf_[bin]) / mass : 0.5;
      const double theta = a + std::clamp(within, 0.0, 1.0) * (b - a);
      const double density = mass / (b - a) / (2 * kPi * std::max(std::sin(theta), 1e-300));
      *weight = density > 0 ? phase_.at_angle(theta) / density : 0;
      return std::cos(theta);
    }
  }
  return 1 - 2 * u;
}

double PhaseSampler::pdf(double cos_theta) const {
  switch (phase_.kind()) {
    case PhaseKind::Isotropic: return 1 / (4 * kPi);
    case PhaseKind::HenyeyGreenstein: return std::fabs(phase_.g()) < 1e-3 ? 1 / (4 * kPi) : phase_(cos_theta);
    case PhaseKind::FournierForand: {
      const double theta = std::acos(std::clamp(cos_theta, -1.0, 1.0));
      const size_t i = size_t(std::upper_bound(theta_.begin(), theta_.end(), theta) - theta_.begin());
      const size_t bin = std::clamp<size_t>(i, 1, theta_.size() - 1) - 1;
      const double a = theta_[bin], b = theta_[bin + 1], mass = cdf_[bin + 1] - cdf_[bin];
      return mass / (b - a) / (2 * kPi * std::max(std::sin(theta), 1e-300));
    }
  }
  return 1 / (4 * kPi);
}

std::vector<double> sampled_density(const PhaseSampler& sampler, const std::vector<double>& edges, int draws) {
  if (edges.size() < 2 || draws < 1) throw Error("sampled_density: needs two bin edges and a draw at least");
  std::vector<double> sum(edges.size() - 1, 0.0);
  for (int i = 0; i < draws; ++i) {
    double w;
    const double theta = std::acos(std::clamp(sampler.sample((i + 0.5) / draws, &w), -1.0, 1.0));
    const size_t k = size_t(std::upper_bound(edges.begin(), edges.end(), theta) - edges.begin());
    if (k >= 1 && k < edges.size()) sum[k - 1] += w;
  }
  for (size_t b = 0; b < sum.size(); ++b)
    sum[b] /= double(draws) * 2 * kPi * (std::cos(edges[b]) - std::cos(edges[b + 1]));
  return sum;
}

double Phase::backscatter_fraction() const {
  // 2 pi * integral over cos theta in [-1, 0] / same over [-1, 1], Simpson in cos theta
  // (the forward peak lies outside the backward half).
  auto integrate = [&](double a, double b, int n) {
    const double h = (b - a) / n;
    double s = (*this)(a) + (*this)(b);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * (*this)(a + i * h);
    return s * h / 3;
  };
  const double back = integrate(-1, 0, 2000);
  // The forward half: substitute u = theta to resolve the peak.
  double fwd = 0;
  const int m = 20000;
  for (int i = 0; i < m; ++i) {
    const double t0 = (kPi / 2) * i / m, t1 = (kPi / 2) * (i + 1) / m, tm = 0.5 * (t0 + t1);
    fwd += at_angle(tm) * std::sin(tm) * (t1 - t0);
  }
  return back / (back + fwd);
}

}  // namespace felt
