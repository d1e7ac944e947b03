// Tests of the verification driver itself: reading expected.json, the two-sided comparison,
// and that Check reports a failing comparison and a control that did not fail.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "verify.hpp"

using namespace verif;

namespace {
void write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}
}  // namespace

TEST_CASE("Check reads expected.json: parameters, grids, and errors that name the key or file", "[verify]") {
  const std::string json = "selftest_reader.json", csv = "selftest_reader.csv";
  write(json, R"({"parameters": {"kn": 2e6, "grid": [3, 4, 5], "short": [1, 2]},
                  "case_keys": {"material.kn": 3e6},
                  "quantities": {"q": {"expected": 1.0, "rel_tol": 1e-3, "abs_tol": 0.0}}})");
  const Check c("selftest", json, csv);
  CHECK(c.param("kn") == 2e6);
  CHECK(c.grid("grid") == std::array<int, 3>{3, 4, 5});
  CHECK(c.tol("q").rel_tol == 1e-3);
  CHECK(config_from(c.case_keys()).material.kn == 3e6);
  CHECK_THROWS_WITH(c.param("missing"), Catch::Contains("missing"));
  CHECK_THROWS_WITH(c.grid("short"), Catch::Contains("short"));
  CHECK_THROWS_WITH(c.tol("absent"), Catch::Contains("absent"));
  write(json, R"({"parameters": {"kn": 1,}})");
  CHECK_THROWS_WITH(Check("selftest", json, csv), Catch::Contains(json));
  CHECK_THROWS_WITH(Check("selftest", "no_such_expected.json", csv), Catch::Contains("no_such_expected.json"));
  std::remove(json.c_str());
}

TEST_CASE("within is two-sided and uses max(abs_tol, rel_tol |expected|)", "[verify]") {
  const Tol t{10.0, 1e-2, 0.0};
  CHECK(within(10.0, t));
  CHECK(within(10.09, t));
  CHECK(within(9.91, t));
  CHECK_FALSE(within(10.11, t));
  CHECK_FALSE(within(9.89, t));  // below as well as above
  const Tol z{0.0, 1e-2, 1e-6};   // expected zero: the absolute tolerance governs
  CHECK(within(5e-7, z));
  CHECK(within(-5e-7, z));
  CHECK_FALSE(within(2e-6, z));
  CHECK_FALSE(within(-2e-6, z));
  CHECK_FALSE(within(std::nan(""), z));
  CHECK_FALSE(within(INFINITY, Tol{0.0, 0.0, 1e300}));
}

TEST_CASE("Check: rows, controls and the exit status", "[verify]") {
  const std::string json = "selftest_expected.json", csv = "selftest.csv";
  {
    std::ofstream f(json);
    f << R"({"parameters": {"kn": 2e6}, "quantities": {"q": {"expected": 1.0, "rel_tol": 1e-3, "abs_tol": 0.0}}})";
  }
  {
    Check c("selftest", json, csv);
    CHECK(c.param("kn") == 2e6);
    CHECK(c.compare("q", 1.0005));
    CHECK(c.control("q", 1.01));  // a control that fails the comparison is a good control
    CHECK(c.finish() == 0);
    std::ifstream f(csv);
    std::string header;
    std::getline(f, header);
    CHECK(header == "case,quantity,measured,expected,rel_tol,abs_tol,pass");
  }
  {
    Check c("selftest", json, csv);
    CHECK_FALSE(c.compare("q", 1.002));
    CHECK(c.control("q", 1.01));
    CHECK(c.finish() == 1);  // a failed comparison fails the case
  }
  {
    Check c("selftest", json, csv);
    CHECK(c.compare("q", 1.0));
    CHECK_FALSE(c.control("q", 1.0));  // a control that passes is a defect
    CHECK(c.finish() == 1);
  }
  {
    Check c("selftest", json, csv);
    CHECK(c.compare("q", 1.0));
    CHECK(c.finish() == 1);  // no control ran
  }
  std::remove(json.c_str());
  std::remove(csv.c_str());
}

TEST_CASE("case_main: the command line, the checks' rows and a check that throws", "[verify]") {
  const std::string json = "selftest_main.json", csv = "selftest_main.csv";
  write(json, R"({"case_keys": {"material.kn": 3e6}, "parameters": {},
                  "quantities": {"q": {"expected": 1.0, "rel_tol": 1e-3, "abs_tol": 0.0}}})");
  std::string prog = "selftest", a1 = json, a2 = csv;
  char* argv[] = {prog.data(), a1.data(), a2.data()};
  const Checks good = [](Check& c, const rockdem::CaseConfig& cfg) {
    c.compare("q", cfg.material.kn / 3e6);  // the case keys reach the checks
    c.control("q", 1.01);
  };
  CHECK(case_main(3, argv, "selftest", good) == 0);
  CHECK(case_main(2, argv, "selftest", good) == 2);
  CHECK(case_main(3, argv, "selftest", [](Check& c, const rockdem::CaseConfig&) {
          c.compare("q", 1.01);
          c.control("q", 1.01);
        }) == 1);
  CHECK(case_main(3, argv, "selftest", [](Check&, const rockdem::CaseConfig&) {
          throw std::runtime_error("a check that cannot run");
        }) == 1);
  std::remove(json.c_str());
  std::remove(csv.c_str());
}
