// Phase functions of appendix A: how much light scatters through an angle.
#pragma once

#include <vector>

namespace felt {

enum class PhaseKind { Isotropic, HenyeyGreenstein, FournierForand };

// P(cos theta), theta the angle between the light's travel direction and the direction
// toward the camera (cos theta = n . n_L in eq. A.4).
//  - Isotropic is P = 1, as the notes allow: unnormalised (it integrates to 4 pi), so a
//    light of intensity 1 lights a white medium with weight 1.
//  - Henyey-Greenstein (A.8) and Fournier-Forand (A.9-A.12) integrate to 1 over the sphere.
class Phase {
 public:
  static Phase isotropic();
  static Phase henyey_greenstein(double g);           // -1 < g < 1
  static Phase fournier_forand(double n, double mu);  // n > 1 refractive index, mu slope (3 < mu <= 5 physically)
  // The (n, B) parameterisation: mu chosen so the backscattered fraction is B.
  static Phase fournier_forand_backscatter(double n, double backscatter);

  // From cos(theta): below theta ~ 1e-4 the cosine is 1 in floating point, so the
  // extreme forward peak of Fournier-Forand is capped at its value there.
  double operator()(double cos_theta) const;
  // From the angle itself, exact down to theta -> 0 (for integrals and plots).
  double at_angle(double theta) const;
  PhaseKind kind() const { return kind_; }
  double g() const { return g_; }
  double mu() const { return mu_; }
  // Fraction of scattered light going backwards (theta > 90 degrees), by quadrature.
  double backscatter_fraction() const;

 private:
  PhaseKind kind_ = PhaseKind::Isotropic;
  double g_ = 0, n_ = 1.1, mu_ = 3.5;
};

// Draws scattering angles from a phase function: cos theta (theta measured from the
// direction of travel) and the weight value / density the draw needs to be unbiased.
// Isotropic and Henyey-Greenstein invert their distributions exactly (weight 1);
// Fournier-Forand, which has no closed-form inverse, draws from a table of its
// distribution over theta (bins packed toward its forward peak, uniform within a bin)
// and weighs by the true value over the table's density, so it is unbiased too, with
// weights within a few percent of 1.
class PhaseSampler {
 public:
  explicit PhaseSampler(const Phase& phase);
  // The normalised phase function (isotropic: 1 / (4 pi)).
  double value(double cos_theta) const;
  double sample(double u, double* weight) const;
  // The density over the sphere with which sample() draws cos_theta (per steradian;
  // value() itself where it is drawn exactly): for multiple importance sampling.
  double pdf(double cos_theta) const;

 private:
  Phase phase_;
  std::vector<double> theta_, cdf_;  // bin edges in theta, and the distribution at them
};

// What a sampler's draws say of its phase function: `draws` stratified draws, weighted,
// binned by theta between `edges` (radians, ascending, from 0 to pi), each bin's weight
// over its solid angle — an estimate of the normalised phase function per steradian
// there, to set beside its value (figures A.1 and A.2, felt phaseplot).
std::vector<double> sampled_density(const PhaseSampler& sampler, const std::vector<double>& edges, int draws);

}  // namespace felt
