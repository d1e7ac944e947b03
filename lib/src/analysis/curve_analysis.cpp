#include "rockdem/analysis/curve_analysis.hpp"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <functional>

namespace rockdem {

CurveFeatures analyse_curve(const std::vector<double>& strain, const std::vector<double>& stress) {
  CurveFeatures f;
  if (stress.empty()) return f;
  const std::size_t ipk = static_cast<std::size_t>(
      std::max_element(stress.begin(), stress.end()) - stress.begin());
  f.peak_stress = stress[ipk];
  f.strain_at_peak = strain[ipk];
  for (std::size_t k = ipk; k < stress.size(); ++k)
    if (stress[k] < 0.5 * f.peak_stress) {
      f.strain_at_drop = strain[k];
      break;
    }
  std::vector<double> x, y;
  for (std::size_t k = 0; k <= ipk; ++k)
    if (stress[k] >= 0.1 * f.peak_stress && stress[k] <= 0.5 * f.peak_stress) x.push_back(strain[k]), y.push_back(stress[k]);
  f.fit_points = static_cast<int>(x.size());
  if (x.size() >= 2 && std::adjacent_find(x.begin(), x.end(), std::not_equal_to<>()) != x.end()) {
    double intercept, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &intercept, &f.youngs_modulus, &cov00, &cov01, &cov11, &sumsq);
  }
  return f;
}

}  // namespace rockdem
