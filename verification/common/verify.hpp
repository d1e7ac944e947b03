// verify.hpp: the small driver shared by the verification cases.
//
//   * expected.json read by nlohmann::json (a missing key's error names it);
//   * the one comparison every case uses, two-sided:
//       pass  <=>  |measured - expected| <= max(abs_tol, rel_tol * |expected|)
//     (rel_tol a fraction of the expected value, abs_tol in the quantity's own unit);
//   * Check: reads expected.json, compares named quantities, runs negative controls
//     (a comparison that must FAIL), writes <case>.csv with the header
//       case,quantity,measured,expected,rel_tol,abs_tol,pass
//     where a negative-control row is named "control:<quantity>" and pass = 1 means the
//     control was rejected, as it must be.
// Tested by verification/common/selftest.cpp (ctest verification.selftest).
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rockdem/model/case_config.hpp"
#include "rockdem/model/simulation.hpp"

namespace verif {

struct Tol {
  double expected, rel_tol, abs_tol;
};
bool within(double measured, const Tol& t);

struct Row {
  std::string quantity;
  double measured;
  Tol tol;
  bool pass;
};

class Check {
 public:
  Check(std::string case_name, const std::string& expected_path, std::string csv_path);
  const nlohmann::json& params() const { return doc_.at("parameters"); }
  const nlohmann::json& case_keys() const { return doc_.at("case_keys"); }
  double param(const std::string& key) const { return params().at(key).get<double>(); }
  // A parameter that is a list of three whole numbers, e.g. a grid [nx, ny, nz].
  std::array<int, 3> grid(const std::string& key) const;
  Tol tol(const std::string& quantity) const;  // from expected.json "quantities"
  // Compare with expected.json's entry for `quantity` (or an explicit Tol); records a row.
  bool compare(const std::string& quantity, double measured);
  bool compare(const std::string& quantity, double measured, const Tol& t);
  // A negative control: `measured` comes from a deliberately wrong run; the comparison with
  // the entry for `quantity` must fail. Records a "control:" row.
  bool control(const std::string& quantity, double measured);
  const std::vector<Row>& rows() const { return rows_; }
  int finish();  // writes the CSV, prints a table; 0 if every row passed and >= 1 control ran
 private:
  std::string case_, csv_;
  nlohmann::json doc_;
  std::vector<Row> rows_;
  int controls_ = 0;
};

// The main of every case: `int main(int argc, char** argv) { return verif::case_main(argc,
// argv, "NN_name", checks); }` with the command line `expected.json out.csv`. It reads
// expected.json into a Check, builds the case's configuration from its "case_keys"
// (config_from), runs `checks`, which compares and runs the negative controls, and returns
// Check::finish(). Exit status: 0 every row passed, 1 a row failed, no control ran, or the
// checks threw (the message printed), 2 a wrong command line.
using Checks = void (*)(Check& check, const rockdem::CaseConfig& cfg);
int case_main(int argc, char** argv, const char* case_name, Checks checks);

// The case's material and numerics from expected.json "case_keys": values of case-file keys
// (rockdem check --keys), set through the key table; keys left out keep the library's
// defaults. Strain rate zero: walls do not move.
rockdem::CaseConfig config_from(const nlohmann::json& case_keys);
// Start element e moving: v at t - dt/2 and u(t - dt) = u - dt v (the leapfrog state).
void set_velocity(rockdem::Simulation& sim, int e, const rockdem::Vec3& v);
void set_angular_velocity(rockdem::Simulation& sim, int e, const rockdem::Vec3& w);
// make_simulation() starts every bond at zero force, but the first increment of eqs. (2)-(3)
// is measured from u(t - dt): with initial velocities the bond's rest state would be the one
// at t - dt. This sets each intact bond's force history (fn, fs at t - dt) to minus its first
// increment, so that the force at t is zero: the rest state is the arrangement at t. (The
// shear history is then turned into the new tangent plane, an O((v dt / r0)^2) change.)
// Call after the set_velocity calls.
void bonds_at_rest_at_t(rockdem::Simulation& sim);

// The least-squares line y = intercept + slope x (GSL's gsl_fit_linear).
struct Line {
  double intercept, slope;
};
Line line_fit(const std::vector<double>& x, const std::vector<double>& y);

// Standard normal draws with the same bits on every platform (GSL's mt19937 and
// gsl_ran_gaussian_ziggurat; std::normal_distribution differs between standard libraries).
class Gaussian {
 public:
  explicit Gaussian(unsigned long seed);
  double operator()();
 private:
  std::shared_ptr<void> rng_;  // gsl_rng, freed with gsl_rng_free
};

}  // namespace verif

namespace verif {
// Two elements 2 r0 + gap apart along `axis` (unit), i = 0 at the origin, bonded with cohesion c
// when `bonded`, walls far away.
rockdem::Simulation make_pair(const rockdem::CaseConfig& cfg, const rockdem::Vec3& axis,
                              bool bonded, double c, double gap = 0.0);
}  // namespace verif
