// Tests of the verification driver itself: the JSON reader, the two-sided comparison, and
// that Check reports a failing comparison and a control that did not fail.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "verify.hpp"

using namespace verif;

TEST_CASE("json reader: nested objects, arrays, numbers, strings", "[verify]") {
  const Json j = parse_json(R"({"a": 1.5e-3, "b": [1, -2, 3e2], "c": {"d": "x\"y"}, "e": true, "f": null})");
  CHECK(j.at("a").num() == 1.5e-3);
  REQUIRE(j.at("b").a.size() == 3);
  CHECK(j.at("b").a[1].num() == -2.0);
  CHECK(j.at("b").a[2].num() == 300.0);
  CHECK(j.at("c").at("d").str() == "x\"y");
  CHECK(j.at("e").b);
  CHECK(j.at("f").type == Json::Type::null);
  CHECK_THROWS(j.at("missing"));
  CHECK_THROWS(j.at("c").num());
  CHECK_THROWS(parse_json("{\"a\": 1,}"));
  CHECK_THROWS(parse_json("{\"a\": 1} x"));
  CHECK_THROWS(parse_json("[1, 2"));
}

TEST_CASE("json reader: every escape of the JSON grammar", "[verify]") {
  const Json j = parse_json(R"({"s": "a\"b\\c\/d\ne\tf\u00e9\ud83d\ude00"})");
  CHECK(j.at("s").str() == "a\"b\\c/d\ne\tf\xc3\xa9\xf0\x9f\x98\x80");  // UTF-8 out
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
