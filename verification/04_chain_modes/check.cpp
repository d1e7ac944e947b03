// Case 04: three-element bonded chain, normal and shear mode frequencies by FFT (README.md).
#include <gsl/gsl_fft_real.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "verify.hpp"

using rockdem::Vec3;

namespace {

// The two strongest spectral peaks of x (length a power of two, sampling step dt), in Hz,
// ascending: linear trend removed, Hann window, GSL radix-2 real FFT, Gaussian interpolation
// (a parabola through the logarithms of the three bins around a local maximum).
std::vector<double> two_peaks(std::vector<double> x, double dt) {
  const std::size_t n = x.size();
  // remove the least-squares line (a constant drift of a zero mode would leak otherwise)
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k);
  const verif::Line trend = verif::line_fit(t, x);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = (x[k] - trend.intercept - trend.slope * t[k]) * 0.5 * (1.0 - std::cos(2.0 * M_PI * t[k] / n));
  gsl_fft_real_radix2_transform(x.data(), 1, n);
  // half-complex: Re_k = x[k], Im_k = x[n - k] for 0 < k < n/2
  std::vector<double> mag(n / 2, 0.0);
  for (std::size_t k = 1; k < n / 2; ++k) mag[k] = std::hypot(x[k], x[n - k]);
  std::vector<std::pair<double, std::size_t>> maxima;
  for (std::size_t k = 2; k + 1 < n / 2; ++k)
    if (mag[k] > mag[k - 1] && mag[k] >= mag[k + 1]) maxima.push_back({mag[k], k});
  std::sort(maxima.rbegin(), maxima.rend());
  std::vector<double> f;
  for (std::size_t q = 0; q < 2 && q < maxima.size(); ++q) {
    const std::size_t k = maxima[q].second;
    const double a = std::log(mag[k - 1]), b = std::log(mag[k]), c = std::log(mag[k + 1]);
    const double delta = 0.5 * (a - c) / (a - 2.0 * b + c);
    f.push_back((k + delta) / (n * dt));
  }
  std::sort(f.begin(), f.end());
  while (f.size() < 2) f.push_back(0.0);
  return f;
}

struct Signals {
  std::vector<double> normal, shear_y, shear_z;  // bond 0-1 extension and slips (README)
};

Signals run(const rockdem::CaseConfig& cfg, double v, int samples) {
  const double r0 = cfg.material.r0;
  const std::vector<Vec3> pos{Vec3::Zero(), Vec3(2 * r0, 0, 0), Vec3(4 * r0, 0, 0)};
  rockdem::Simulation sim =
      rockdem::make_simulation(cfg, pos, {{0, 1}, {1, 2}}, {1e12, 1e12}, false);
  // zero momentum and zero angular momentum about element 1 (README): a = 0.1 r0 w, w = v / r0
  const double w = v / r0, a = 0.1 * r0 * w;
  verif::set_velocity(sim, 0, Vec3(v, -0.5 * v + a, -0.5 * v - a));
  verif::set_velocity(sim, 1, Vec3(-v, v, v));
  verif::set_velocity(sim, 2, Vec3(0, -0.5 * v - a, -0.5 * v + a));
  verif::set_angular_velocity(sim, 1, Vec3(0, w, w));
  verif::bonds_at_rest_at_t(sim);
  Signals s;
  for (int k = 0; k < samples; ++k) {
    rockdem::advance(sim);
    const Vec3 d = sim.el.u[1] - sim.el.u[0], p0 = sim.el.phi[0], p1 = sim.el.phi[1];
    s.normal.push_back(d.norm() - 2 * r0);
    s.shear_y.push_back(d.y() - r0 * (p0.z() + p1.z()));
    s.shear_z.push_back(d.z() + r0 * (p0.y() + p1.y()));
  }
  return s;
}

struct Freqs {
  std::vector<std::pair<std::string, double>> f;
};
Freqs measure(const rockdem::CaseConfig& cfg, double v, int samples) {
  const Signals s = run(cfg, v, samples);
  const double dt = cfg.loading.dt;
  const auto n = two_peaks(s.normal, dt), y = two_peaks(s.shear_y, dt), z = two_peaks(s.shear_z, dt);
  return {{{"normal_1", n[0]}, {"normal_2", n[1]}, {"shear_y_1", y[0]}, {"shear_y_2", y[1]},
           {"shear_z_1", z[0]}, {"shear_z_2", z[1]}}};
}

void checks(verif::Check& check, const rockdem::CaseConfig& cfg) {
  const double v = check.param("v"), dt = cfg.loading.dt;
  const int samples = static_cast<int>(check.param("samples"));
  const double bin = 1.0 / (samples * dt);

  // the estimator itself, on two exact sinusoids at the expected frequencies
  for (const char* pair : {"normal", "shear_y", "shear_z"}) {
    const std::string q1 = std::string("freq_") + pair + "_1", q2 = std::string("freq_") + pair + "_2";
    const double f1 = check.tol(q1).expected, f2 = check.tol(q2).expected;
    std::vector<double> x(samples);
    for (int k = 0; k < samples; ++k)
      x[k] = std::sin(2 * M_PI * f1 * (k + 1) * dt + 0.3) + 0.7 * std::sin(2 * M_PI * f2 * (k + 1) * dt + 1.1);
    const auto f = two_peaks(x, dt);
    check.compare(std::string("synthetic_error_bins_") + pair + "_1", (f[0] - f1) / bin);
    check.compare(std::string("synthetic_error_bins_") + pair + "_2", (f[1] - f2) / bin);
  }

  for (const auto& [name, f] : measure(cfg, v, samples).f) check.compare("freq_" + name, f);

  // negative control: kn and ks 1% stiffer, against the nominal expectations
  rockdem::CaseConfig wrong = cfg;
  wrong.material.kn *= 1.01;
  wrong.material.ks *= 1.01;
  wrong.material.kr *= 1.01;  // keeps kr = 2 r0 ks, so the rotational slip is 1% stiffer too
  for (const auto& [name, f] : measure(wrong, v, samples).f) check.control("freq_" + name, f);
}
}  // namespace

int main(int argc, char** argv) { return verif::case_main(argc, argv, "04_chain_modes", checks); }
