#include "rockdem/analysis/curve_analysis.hpp"

#include <algorithm>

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
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k <= ipk; ++k)
    if (stress[k] >= 0.1 * f.peak_stress && stress[k] <= 0.5 * f.peak_stress) {
      sx += strain[k], sy += stress[k], sxx += strain[k] * strain[k], sxy += strain[k] * stress[k];
      ++n;
    }
  f.fit_points = n;
  const double den = n * sxx - sx * sx;
  if (n >= 2 && den > 0.0) f.youngs_modulus = (n * sxy - sx * sy) / den;
  return f;
}

}  // namespace rockdem
