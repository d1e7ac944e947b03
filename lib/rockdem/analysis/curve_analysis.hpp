// curve_analysis.hpp: the numbers read off a stress-strain curve.
//
//   peak:        largest stress and its strain;
//   drop strain: first strain after the peak where the stress is below half the peak;
//   modulus:     least-squares slope through the origin-free line fitted to the pre-peak
//                points whose stress lies between 10% and 50% of the peak (the elastic part,
//                away from the start-up transient and from the damage before the peak).
#pragma once
#include <vector>

namespace rockdem {

struct CurveFeatures {
  double peak_stress = 0.0, strain_at_peak = 0.0;
  double strain_at_drop = -1.0;   // -1 when the stress never fell below half the peak
  double youngs_modulus = 0.0;    // Pa; 0 when fewer than two points lie in the fit window
  int fit_points = 0;
};

CurveFeatures analyse_curve(const std::vector<double>& strain, const std::vector<double>& stress);

}  // namespace rockdem
