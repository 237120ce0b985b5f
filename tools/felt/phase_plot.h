// felt phaseplot: the notes' figures A.1 (Henyey-Greenstein) and A.2 (Fournier-Forand)
// as SVG plots of FELT's own phase functions, with the density its sampler's weighted
// draws estimate over them: a picture of the functions and a check of their sampling.
#pragma once

#include <string>
#include <vector>

namespace felt {

struct PhasePlotOptions {
  std::string kind = "hg";     // "hg": the values are g; "ff": they are mu, with n
  std::vector<double> values;  // one curve each
  double n = 1.05;             // Fournier-Forand's refractive index
  int draws = 1000000;         // sampler draws per curve
  std::string output = "phase.svg";
};

// Writes the plot (atomically); felt::Error for an unknown kind, no values, or a
// parameter the phase function refuses.
void write_phase_plot(const PhasePlotOptions& options);

}  // namespace felt
