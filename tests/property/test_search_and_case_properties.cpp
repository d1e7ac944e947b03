// Properties of the contact search, the runner and the case files (10, 11, 12).
// RC_PARAMS="seed=..." reproduces a failure (generators.hpp).
#include <rapidcheck/catch.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "generators.hpp"
#include "rockdem/io/case_file.hpp"
#include "rockdem/model/contact_search.hpp"
#include "rockdem/driver/run.hpp"

using namespace rockdem;
using namespace rockdem::prop;
namespace fs = std::filesystem;

// Contact search: the cell list returns exactly the pairs of the brute-force search, for
// random clouds (uniform in a box of random aspect, clustered around a few centres, or on a
// line) and cutoffs from 1e-3 to 2 times the cloud's extent. Exact: both test the same
// squared distance against the same cutoff.
TEST_CASE("the cell list finds exactly the pairs brute force finds") {
  rc::prop("random cloud", [] {
    const int n = *rc::gen::inRange(0, 300);
    const Vec3 box(*log_real(1e-3, 10.0), *log_real(1e-3, 10.0), *log_real(1e-3, 10.0));
    const int shape = *rc::gen::inRange(0, 3);
    const Vec3 origin = *vec(100.0);
    std::vector<Vec3> centres;
    for (int c = 0; c < 3; ++c) centres.push_back(*vec(1.0));
    Array<Vec3> u;
    for (int e = 0; e < n; ++e) {
      const Vec3 r = *vec(1.0);
      if (shape == 0) u.push_back(origin + r.cwiseProduct(box));
      else if (shape == 1) u.push_back(origin + (centres[e % 3] + 0.01 * r).cwiseProduct(box));
      else u.push_back(origin + r.x() * box);
    }
    const double cutoff = *log_real(1e-3, 2.0) * box.norm();
    RC_ASSERT(pairs_within_cells(u, cutoff) == pairs_within_brute_force(u, cutoff));
  });
}

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// summary.json without the two lines that legitimately differ between runs.
std::string without_timing(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("\"wall_seconds\"") == std::string::npos && line.find("\"threads\"") == std::string::npos)
      out += line + "\n";
  return out;
}

std::map<std::string, std::string> folder(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& f : fs::recursive_directory_iterator(dir))
    if (f.is_regular_file()) {
      const std::string rel = fs::relative(f.path(), dir).string();
      files[rel] = rel == "summary.json" ? without_timing(slurp(f.path())) : slurp(f.path());
    }
  return files;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("rockdem_prop_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

}  // namespace

// Determinism: a small case (200 steps, strain rate high enough that bonds break, one
// snapshot) run twice with 1 thread, once with 2 and once with 3 gives byte-identical run
// folders (every file; summary.json less its wall_seconds and threads lines). With 3 threads on
// this 2-core machine, threads finish their shares at different times and take blocks from
// each other (step_kernel.cpp, Shares), so which thread computes a block varies from step to step. The sample is a [3, 3, 5] block
// (one block of the loop's fixed 1024-pair blocks) or an [8, 8, 10] block (two blocks, so the
// two threads really split the pairs and the ordered block sums are exercised). Random
// material, weak bonds and reading; 5 cases (each is three runs; RC_PARAMS max_success caps it).
TEST_CASE("the same case run twice and with 1, 2 and 3 threads writes identical files") {
  auto tiny_case = rc::gen::exec([] {
    CaseConfig c;
    c.name = "determinism";
    c.sample.grid = *rc::gen::element(std::array<int, 3>{3, 3, 5}, std::array<int, 3>{8, 8, 10});
    c.sample.weak_fraction = *real(0.0, 1.0);
    c.sample.weak_seed = static_cast<std::uint64_t>(*rc::gen::inRange(0, 1000000));
    c.material = *material(true);
    c.model.rotation_slip = *rotation_reading();
    c.model.rotation_constraint = *rotation_constraint();
    c.loading.dt = 0.5 * stable_time_step(c);
    c.loading.strain_rate = 0.02 / (200 * c.loading.dt);  // 2% strain in 200 steps
    c.loading.final_strain = 0.02;
    c.output.sample_every = 7;
    c.output.snapshot_strains = {0.01};
    return c;
  });
  rc::detail::TestParams params = rc::detail::configuration().testParams;
  params.maxSuccess = std::min(params.maxSuccess, 5);
  const auto result = rc::detail::checkProperty(
      rc::detail::toProperty([&] {
        const CaseConfig c = *tiny_case;
        RC_ASSERT(c.total_steps() == 200);
        TempDir a, b, t2, t3;
        // the whole path, whatever the reading: the literal readings create energy, and the
        // watchdog (run.hpp) would stop them at a step that is itself deterministic
        auto opts = [](const TempDir& d, int threads) {
          RunOptions o{d.path.string(), threads};
          o.energy_watchdog = false;
          return o;
        };
        RC_ASSERT(run_case(c, opts(a, 1)).status == RunStatus::completed);
        RC_ASSERT(run_case(c, opts(b, 1)).status == RunStatus::completed);
        RC_ASSERT(run_case(c, opts(t2, 2)).status == RunStatus::completed);
        RC_ASSERT(run_case(c, opts(t3, 3)).status == RunStatus::completed);
        const auto fa = folder(a.path), fb = folder(b.path), f2 = folder(t2.path),
                   f3 = folder(t3.path);
        RC_ASSERT(fa.size() >= 4u);
        RC_ASSERT(fa == fb);
        RC_ASSERT(fa == f2);
        RC_ASSERT(fa == f3);
        RC_CLASSIFY(fa.at("breaks.csv").find('\n', fa.at("breaks.csv").find('\n') + 1) !=
                        fa.at("breaks.csv").size() - 1,
                    "bonds broke");
      }),
      rc::detail::TestMetadata{}, params);
  std::ostringstream message;
  rc::detail::printResultMessage(result, message);
  INFO(message.str());
  CHECK(result.template is<rc::detail::SuccessResult>());
}

namespace {

void require_same(const CaseConfig& a, const CaseConfig& b) {
  RC_ASSERT(a.name == b.name);
  RC_ASSERT(a.sample.grid == b.sample.grid);
  RC_ASSERT(a.sample.weak_fraction == b.sample.weak_fraction);
  RC_ASSERT(a.sample.weak_seed == b.sample.weak_seed);
  const Material &m = a.material, &n = b.material;
  RC_ASSERT(m.r0 == n.r0);
  RC_ASSERT(m.m0 == n.m0);
  RC_ASSERT(m.kn == n.kn);
  RC_ASSERT(m.ks == n.ks);
  RC_ASSERT(m.kr == n.kr);
  RC_ASSERT(m.c == n.c);
  RC_ASSERT(m.mu == n.mu);
  RC_ASSERT(m.hn == n.hn);
  RC_ASSERT(m.hs == n.hs);
  RC_ASSERT(m.hr == n.hr);
  RC_ASSERT(a.walls.mu == b.walls.mu);
  RC_ASSERT(a.walls.stiffness_factor == b.walls.stiffness_factor);
  RC_ASSERT(a.loading.strain_rate == b.loading.strain_rate);
  RC_ASSERT(a.loading.final_strain == b.loading.final_strain);
  RC_ASSERT(a.loading.dt == b.loading.dt);
  RC_ASSERT(a.model.rotation_slip == b.model.rotation_slip);
  RC_ASSERT(a.model.rotation_constraint == b.model.rotation_constraint);
  RC_ASSERT(a.model.strain_definition == b.model.strain_definition);
  RC_ASSERT(a.model.stress_area == b.model.stress_area);
  RC_ASSERT(a.output.sample_every == b.output.sample_every);
  RC_ASSERT(a.output.snapshot_strains == b.output.snapshot_strains);
  RC_ASSERT(a.output.snapshot_broken == b.output.snapshot_broken);
  RC_ASSERT(a.output.checkpoint_every == b.output.checkpoint_every);
}

// An invalid value for one key: the key as messages name it, and how to break the config.
struct Breakage {
  std::string key;
  double value;
};

void apply(CaseConfig& c, const Breakage& b) {
  const std::map<std::string, double*> keys = {
      {"sample.radius", &c.material.r0},          {"sample.mass", &c.material.m0},
      {"sample.weak_fraction", &c.sample.weak_fraction},
      {"material.ks", &c.material.ks},            {"material.kn", &c.material.kn},
      {"material.kr", &c.material.kr},            {"material.cohesion", &c.material.c},
      {"material.friction", &c.material.mu},      {"material.damping_normal", &c.material.hn},
      {"material.damping_shear", &c.material.hs}, {"material.damping_rotation", &c.material.hr},
      {"walls.friction", &c.walls.mu},            {"walls.stiffness_factor", &c.walls.stiffness_factor},
      {"loading.strain_rate", &c.loading.strain_rate}, {"loading.final_strain", &c.loading.final_strain},
      {"loading.time_step", &c.loading.dt}};
  *keys.at(b.key) = b.value;
}

// The real keys of the key table (case_keys()) of every config (not those of one sample
// shape: the generated configs are blocks), whose ranges the properties below probe.
std::vector<const CaseKey*> real_keys() {
  std::vector<const CaseKey*> keys;
  for (const CaseKey& k : case_keys())
    if (k.type == KeyType::real && !k.applies) keys.push_back(&k);
  return keys;
}

// A value just outside a real key's documented range, below it or above it: the
// open bound itself, or beyond a closed bound by 1e-9 to 1e9 of its scale.
rc::Gen<Breakage> out_of_range() {
  return rc::gen::exec([] {
    const auto ranges = real_keys();
    const CaseKey& k = *ranges[*rc::gen::inRange<std::size_t>(0, ranges.size())];
    const double beyond = *log_real(1e-9, 1e9);
    const double below = k.lo_open ? k.lo : k.lo - beyond * std::max(std::fabs(k.lo), 1e-300) - (k.lo == 0.0 ? beyond : 0.0);
    const double above = k.hi_open ? k.hi : k.hi * (1.0 + beyond);
    return Breakage{k.key, *rc::gen::element(below, above)};
  });
}

// Invalid values per key: non-positive, negative, outside [0, 1], not finite (nan, inf).
rc::Gen<Breakage> breakage() {
  return rc::gen::exec([] {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const double neg = -*log_real(1e-9, 1e9);
    const double above_one = 1.0 + *log_real(1e-9, 1e9);
    const std::string key = *rc::gen::element<std::string>(
        "sample.radius", "sample.mass", "material.ks", "material.kn", "material.kr",
        "walls.stiffness_factor", "loading.strain_rate", "loading.time_step",  // > 0
        "material.cohesion", "material.friction", "walls.friction",           // >= 0
        "sample.weak_fraction", "material.damping_normal", "material.damping_shear",
        "material.damping_rotation",                                          // in [0, 1]
        "loading.final_strain");                                              // (0, 0.5)
    const bool positive = key == "sample.radius" || key == "sample.mass" || key == "material.ks" ||
                          key == "material.kn" || key == "material.kr" ||
                          key == "walls.stiffness_factor" || key == "loading.strain_rate" ||
                          key == "loading.time_step";
    const bool unit = key.find("damping") != std::string::npos || key == "sample.weak_fraction";
    std::vector<double> bad = {neg, nan};
    if (positive) bad.push_back(0.0);
    if (unit) bad.push_back(above_one);
    if (!unit) bad.push_back(inf);
    if (key == "loading.final_strain") bad = {neg, 0.0, nan, 0.5 + *real(0.0, 10.0)};
    return Breakage{key, *rc::gen::elementOf(bad)};
  });
}

}  // namespace

// Round trip: any valid config written by case_to_toml parses back to the same config,
// field by field and exactly (17 significant digits round-trip a double).
TEST_CASE("a valid case written and read back is the same case") {
  rc::prop("random valid case", [] {
    const CaseConfig c = *valid_case();
    RC_PRE(validation_errors(c).empty());
    require_same(c, parse_case(case_to_toml(c), "roundtrip.toml"));
  });
}

// Rejection: one invalid value in an otherwise valid config is reported by
// validation_errors and by parse_case (the config written and parsed), and both messages
// name the key.
TEST_CASE("an invalid value is rejected with an error naming the key") {
  rc::prop("random invalid case", [] {
    CaseConfig c = *valid_case();
    RC_PRE(validation_errors(c).empty());
    const Breakage b = *rc::gen::oneOf(breakage(), out_of_range());
    apply(c, b);
    const auto errors = validation_errors(c);
    RC_ASSERT(!errors.empty());
    RC_ASSERT(errors.front().rfind(b.key + ":", 0) == 0);
    try {
      parse_case(case_to_toml(c), "invalid.toml");
      RC_FAIL("parse_case accepted " + b.key + " = " + std::to_string(b.value));
    } catch (const CaseError& e) {
      const std::string what = e.what();
      RC_ASSERT(what.find(b.key + ":") != std::string::npos);
    }
  });
}

// A misspelt key (one letter changed) is rejected naming the key as written.
TEST_CASE("an unknown key is rejected with an error naming it") {
  rc::prop("random misspelling", [] {
    const CaseConfig c = *valid_case();
    RC_PRE(validation_errors(c).empty());
    const std::string key = *rc::gen::element<std::string>("radius", "mass", "cohesion",
                                                           "friction", "strain_rate", "time_step");
    std::string text = case_to_toml(c);
    const std::size_t at = text.find("\n" + key + " = ");
    RC_ASSERT(at != std::string::npos);
    const std::size_t pos = at + 1 + *rc::gen::inRange<std::size_t>(0, key.size());
    const char letter = *rc::gen::inRange('a', static_cast<char>('z' + 1));
    RC_PRE(text[pos] != letter);
    text[pos] = letter;
    const std::string typo = text.substr(at + 1, key.size());
    try {
      parse_case(text, "typo.toml");
      RC_FAIL("parse_case accepted the key " + typo);
    } catch (const CaseError& e) {
      const std::string what = e.what();
      RC_ASSERT(what.find(typo) != std::string::npos);
    }
  });
}

// The documented ranges are the accepted ones: a valid case with one key set to a closed
// bound of its range, or to a value inside it, is accepted.
TEST_CASE("every value within its documented range is accepted") {
  rc::prop("random key at or inside its range", [] {
    CaseConfig c = *valid_case();
    RC_PRE(validation_errors(c).empty());
    const auto ranges = real_keys();
    const CaseKey& k = *ranges[*rc::gen::inRange<std::size_t>(0, ranges.size())];
    const double inside = k.lo + *real(0.01, 0.99) * (k.hi - k.lo);
    std::vector<double> values = {inside};
    if (!k.lo_open) values.push_back(k.lo);
    if (!k.hi_open) values.push_back(k.hi);
    const double v = *rc::gen::elementOf(values);
    apply(c, Breakage{k.key, v});
    RC_ASSERT(number_of(k, c) == v);  // the table reads the field the key names
    // other checks may object (a step count beyond 1e10), never the range itself
    for (const std::string& e : validation_errors(c))
      RC_ASSERT(e.find(std::string(k.key) + ": must be in") == std::string::npos);
  });
}

// A name that is not a plain file name (a path, "..", a control character, too long)
// is refused naming the key: it builds the default run folder runs/<name>.
TEST_CASE("a case name that is not a plain file name is refused") {
  rc::prop("random bad name", [] {
    CaseConfig c = *valid_case();
    RC_PRE(validation_errors(c).empty());
    const std::string good = c.name;
    c.name = *rc::gen::element<std::string>("", ".", "..", "../" + good, good + "/x", "/" + good,
                                            "-" + good, "." + good, good + "\t", good + "\x01",
                                            good + " x", good + std::string(65, 'y'));
    const auto errors = validation_errors(c);
    RC_ASSERT(!errors.empty());
    RC_ASSERT(errors.front().rfind("name: must be a plain file name", 0) == 0);
  });
}
