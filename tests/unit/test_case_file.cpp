// Case files: the paper's cases parse to Table 2; typos and unphysical values are named.
#include <catch2/catch.hpp>

#include <fstream>
#include <iomanip>
#include <sstream>

#include "rockdem/io/case_file.hpp"

using namespace rockdem;
using Catch::Matchers::Contains;

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string error_of(const std::string& text) {
  try {
    parse_case(text, "t.toml");
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}
std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}
const std::string case_a = read(ROCKDEM_CASES_DIR "/case_a.toml");
}  // namespace

TEST_CASE("case A holds Table 2", "[case]") {
  const CaseConfig c = parse_case(case_a, "case_a.toml");
  CHECK(c.material.r0 == 0.05);
  CHECK(c.material.m0 == 1.12);
  CHECK(c.material.ks == 1e6);
  CHECK(c.material.kn == 1e6);
  CHECK(c.material.kr == Approx(2 * 0.05 * 1e6).epsilon(1e-15));  // kr = 2 r0 ks
  CHECK(c.material.c == 127.0);
  CHECK(c.material.mu == 0.6);
  CHECK(c.loading.dt == 1e-4);
  CHECK(c.loading.strain_rate == 1e-3);
  CHECK(c.total_steps() == 100000);  // e = 0.010 at t = 10 s
  CHECK(c.model.rotation_slip == RotationSlip::contact_point);
  CHECK(c.model.rotation_constraint == RotationConstraint::held_while_bonded);  // MODEL.md
}

TEST_CASE("case B differs from A only in the weak bonds", "[case]") {
  CaseConfig a = parse_case(case_a, "a"), b = read_case_file(ROCKDEM_CASES_DIR "/case_b.toml");
  CHECK(b.sample.weak_fraction == 0.01);
  b.name = a.name;
  b.sample.weak_fraction = a.sample.weak_fraction;
  b.sample.weak_seed = a.sample.weak_seed;
  b.output.snapshot_strains = a.output.snapshot_strains;
  CHECK(case_to_toml(a) == case_to_toml(b));
}

TEST_CASE("a written case reads back the same", "[case]") {
  const CaseConfig c = parse_case(case_a, "a");
  CHECK(case_to_toml(parse_case(case_to_toml(c), "round")) == case_to_toml(c));
}

TEST_CASE("the rotation constraint is read, written and read back", "[case]") {
  const std::string base = replace(case_a, "rotation_constraint = \"held_while_bonded\"",
                                   "rotation_constraint = \"X\"");
  for (const auto c : {RotationConstraint::none, RotationConstraint::held_while_bonded,
                       RotationConstraint::held_until_first_break}) {
    const CaseConfig k = parse_case(replace(base, "\"X\"", std::string("\"") + to_string(c) + "\""), "a");
    CHECK(k.model.rotation_constraint == c);
    CHECK(parse_case(case_to_toml(k), "round").model.rotation_constraint == c);
  }
  CHECK_THAT(error_of(replace(base, "\"X\"", "\"held\"")),
             Contains("model.rotation_constraint: unknown value 'held'"));
}

TEST_CASE("errors name file - line and key", "[case]") {
  SECTION("unknown key, with a suggestion") {
    const auto e = error_of(replace(case_a, "cohesion = 127.0", "cohesoin = 127.0"));
    CHECK_THAT(e, Contains("t.toml:15: material.cohesoin: unknown key"));
    CHECK_THAT(e, Contains("did you mean 'cohesion'"));
  }
  SECTION("unknown section") {
    CHECK_THAT(error_of(case_a + "\n[wals]\nfriction = 1\n"), Contains("wals: unknown key (did you mean 'walls'?)"));
  }
  SECTION("negative radius") {
    CHECK_THAT(error_of(replace(case_a, "radius = 0.05", "radius = -0.05")),
               Contains("t.toml:6: sample.radius: must be in [5e-08, 50000] m (got -0.05)"));
  }
  SECTION("a literal beyond a double, read by the parser as the largest double or as zero") {
    CHECK_THAT(error_of(replace(case_a, "ks = 1.0e6", "ks = 1e400")),
               Contains("t.toml:12: material.ks: '1e400' is outside the range of a double"));
    CHECK_THAT(error_of(replace(case_a, "mass = 1.12", "mass = 1_0e-4_00")),
               Contains("t.toml:7: sample.mass: '10e-400' is outside the range of a double"));
  }
  SECTION("an integer beyond 64 bits, read by the parser as the limit") {
    CHECK_THAT(error_of(replace(case_a, "weak_seed = 0", "weak_seed = 9223372036854775808")),
               Contains("t.toml:9: sample.weak_seed: '9223372036854775808' is outside the range of a 64-bit integer"));
  }
  SECTION("a name that is a path") {
    CHECK_THAT(error_of(replace(case_a, "name = \"case_a\"", "name = \"../case_a\"")),
               Contains("t.toml:2: name: must be a plain file name"));
  }
  SECTION("damping above one") {
    CHECK_THAT(error_of(replace(case_a, "damping_shear = 0.2", "damping_shear = 1.5")),
               Contains("material.damping_shear: must be in [0, 1]"));
  }
  SECTION("wrong type") {
    CHECK_THAT(error_of(replace(case_a, "friction = 0.6        # mu", "friction = \"high\" # mu")),
               Contains("material.friction: must be a number"));
  }
  SECTION("missing value") {
    CHECK_THAT(error_of(replace(case_a, "time_step = 1.0e-4", "")),
               Contains("loading.time_step: required value is missing"));
  }
  SECTION("unknown option value") {
    CHECK_THAT(error_of(replace(case_a, "\"contact_point\"", "\"contact_pont\"")),
               Contains("model.rotation_slip: unknown value 'contact_pont'"));
  }
  SECTION("not TOML") {
    CHECK_THAT(error_of("name = \n"), Contains("t.toml: not valid TOML"));
  }
}

// The key table drives the reader: a required key left out is named as missing; an
// optional one takes the default the table documents (the paper's kn = ks and kr = 2 r0 ks,
// else CaseConfig's), and a value set by --set reaches the field the key names.
TEST_CASE("the key table: required keys, documented defaults, --set on every number key", "[case]") {
  const CaseConfig a = parse_case(case_a, "a");
  std::string minimal = "name = \"m\"\n";
  std::string section;
  for (const CaseKey& k : case_keys()) {
    const std::string key = k.key;
    const auto dot = key.find('.');
    if (dot == std::string::npos || !k.required || (k.applies && !k.applies(a))) continue;
    if (key.substr(0, dot) != section) minimal += "[" + (section = key.substr(0, dot)) + "]\n";
    const std::string line = key.substr(dot + 1) + " = ";
    const auto at = case_a.find("\n" + line, case_a.find("[" + section + "]"));
    REQUIRE(at != std::string::npos);
    minimal += case_a.substr(at + 1, case_a.find('\n', at + 1) - at);
  }
  const CaseConfig m = parse_case(minimal, "m.toml");
  CHECK(m.material.kn == m.material.ks);                              // the text: kn = ks
  CHECK(m.material.kr == 2.0 * m.material.r0 * m.material.ks);        // the text: kr = 2 r0 ks
  CHECK(m.model.rotation_constraint == RotationConstraint::none);     // MODEL.md: the default reading
  CHECK(m.walls.stiffness_factor == 1.0);
  CHECK(m.output.sample_every == 10);
  CHECK(default_text(*find_case_key("material.kn")) == "= ks");
  CHECK(default_text(*find_case_key("output.checkpoint_every")) == "10000");
  for (const CaseKey& k : case_keys()) {
    if (!k.required || (k.applies && !k.applies(a))) continue;
    const std::string key = k.key;
    const auto dot = key.find('.');
    const std::string line = key.substr(dot + 1) + " = ";
    const auto at = dot == std::string::npos ? minimal.find(line)
                                             : minimal.find("\n" + line, minimal.find("[" + key.substr(0, dot) + "]")) + 1;
    REQUIRE(at != std::string::npos);
    const std::string without = minimal.substr(0, at) + minimal.substr(minimal.find('\n', at) + 1);
    CHECK_THAT(error_of(without), Contains(key + ": required value is missing"));
  }
  for (const CaseKey& k : case_keys()) {  // a value next to case A's, valid with the others
    if ((k.type != KeyType::real && k.type != KeyType::integer) || (k.applies && !k.applies(a))) continue;
    const double x = number_of(k, a);
    const double v = k.type == KeyType::integer ? x + 1 : x == 0.0 ? 0.5 * (k.lo + k.hi) : 1.01 * x;
    std::ostringstream item;
    item << k.key << "=" << std::setprecision(17) << v << (k.type == KeyType::real ? "e0" : "");
    CHECK(number_of(k, parse_case(case_a, "a", {item.str()})) == v);
  }
}

TEST_CASE("where_key names the override, the line, or the file", "[case]") {
  const std::string path = ROCKDEM_CASES_DIR "/case_a.toml";
  CHECK(where_key(path, {}, "loading.time_step") == path + ":28");
  CHECK(where_key(path, {"loading.time_step=1e-5"}, "loading.time_step") == "--set loading.time_step=1e-5");
  CHECK(where_key(path, {}, "output.checkpoint_every") == path);  // left at its default
}

TEST_CASE("a directory or a device is not read as a case file", "[case]") {
  CHECK_THROWS_WITH(read_case_file(ROCKDEM_CASES_DIR), Contains("is a directory"));
  CHECK_THROWS_WITH(read_case_file("/dev/zero"), Contains("is not a regular file"));
}
