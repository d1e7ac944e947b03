#include "rockdem/io/case_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <toml.hpp>

namespace rockdem {

namespace {
template <class T>
KeyField at(T& member) {
  return KeyField(&member);
}
}  // namespace

// Dimensional ranges: 1e-6 to 1e6 times the paper's Table 2 value (given in the meaning).
const std::vector<CaseKey>& case_keys() {
  using K = KeyType;
  const double unbounded = 0.0;
  static const std::vector<CaseKey> t = {
      {"name", K::name, "", true, unbounded, unbounded, false, false, {},
       "a plain file name: 1 to 64 of [A-Za-z0-9._+-], not starting with '.' or '-' (the default run folder runs/<name>)",
       [](CaseConfig& c) { return at(c.name); }},
      {"sample.shape", K::word, "", false, unbounded, unbounded, false, false, {"block", "cylinder", "disc"},
       "the sample's outline: the fcc block of sample.grid, or a cylinder of sample.diameter and sample.height, or a disc of sample.diameter and sample.thickness (axis along y, the Brazilian test), cut from the lattice",
       [](CaseConfig& c) { return at(c.sample.shape); }},
      {"sample.grid", K::grid, "", true, 1, 100000, false, false, {},
       "a block's fcc sites per axis [nx, ny, nz] (sites with even index sum; at most 1e8 elements and the memory this machine has)",
       [](CaseConfig& c) { return at(c.sample.grid); }, nullptr, "",
       [](const CaseConfig& c) { return c.sample.shape == SampleShape::block; }, "sample.shape = \"block\""},
      {"sample.diameter", K::real, "m", true, 1.09e-6, 1.09e6, false, false, {},
       "diameter of a cylinder or disc, every sphere inside it (the paper's block is 1.09 wide)",
       [](CaseConfig& c) { return at(c.sample.diameter); }, nullptr, "",
       [](const CaseConfig& c) { return c.sample.shape != SampleShape::block; }, "sample.shape = \"cylinder\" or \"disc\""},
      {"sample.height", K::real, "m", true, 2.65e-6, 2.65e6, false, false, {},
       "height of a cylinder, every sphere inside it (the paper's block is 2.65 high)",
       [](CaseConfig& c) { return at(c.sample.height); }, nullptr, "",
       [](const CaseConfig& c) { return c.sample.shape == SampleShape::cylinder; }, "sample.shape = \"cylinder\""},
      {"sample.thickness", K::real, "m", true, 1.09e-6, 1.09e6, false, false, {},
       "thickness of a disc along its axis y, every sphere inside it (the laboratory's: half the diameter)",
       [](CaseConfig& c) { return at(c.sample.thickness); }, nullptr, "",
       [](const CaseConfig& c) { return c.sample.shape == SampleShape::disc; }, "sample.shape = \"disc\""},
      {"sample.radius", K::real, "m", true, 5e-8, 5e4, false, false, {},
       "element radius r0 (Table 2: 0.05)", [](CaseConfig& c) { return at(c.material.r0); }},
      {"sample.mass", K::real, "kg", true, 1.12e-6, 1.12e6, false, false, {},
       "element mass m0 (Table 2: 1.12)", [](CaseConfig& c) { return at(c.material.m0); }},
      {"sample.weak_fraction", K::real, "", false, 0.0, 1.0, false, false, {},
       "fraction of bonds whose cohesion is c U[0,1) (case B: 0.01)",
       [](CaseConfig& c) { return at(c.sample.weak_fraction); }},
      {"sample.weak_seed", K::integer, "", false, 0, 9e18, false, false, {},
       "gsl_rng_mt19937 seed of the weak bonds' draw", [](CaseConfig& c) { return at(c.sample.weak_seed); }},
      {"material.ks", K::real, "N/m", true, 1.0, 1e12, false, false, {},
       "shear elastic constant (Table 2: 1e6)", [](CaseConfig& c) { return at(c.material.ks); }},
      {"material.kn", K::real, "N/m", false, 1.0, 1e12, false, false, {},
       "normal elastic constant (the text: kn = ks)", [](CaseConfig& c) { return at(c.material.kn); },
       [](const CaseConfig& c) { return c.material.ks; }, "= ks"},
      {"material.kr", K::real, "N", false, 0.1, 1e11, false, false, {},
       "rotational elastic constant (the text: kr = 2 r0 ks)", [](CaseConfig& c) { return at(c.material.kr); },
       [](const CaseConfig& c) { return 2.0 * c.material.r0 * c.material.ks; }, "= 2 radius ks"},
      {"material.cohesion", K::real, "N", true, 0.0, 1.27e8, false, false, {},
       "cohesion c (Table 2: 127)", [](CaseConfig& c) { return at(c.material.c); }},
      {"material.friction", K::real, "", true, 0.0, 10.0, false, false, {},
       "friction coefficient mu (Table 2: 0.6)", [](CaseConfig& c) { return at(c.material.mu); }},
      {"material.damping_normal", K::real, "", true, 0.0, 1.0, false, false, {},
       "normal damping factor hn (Table 2: 0.2)", [](CaseConfig& c) { return at(c.material.hn); }},
      {"material.damping_shear", K::real, "", true, 0.0, 1.0, false, false, {},
       "shear damping factor hs (Table 2: 0.2)", [](CaseConfig& c) { return at(c.material.hs); }},
      {"material.damping_rotation", K::real, "", true, 0.0, 1.0, false, false, {},
       "rotational damping factor hr (Table 2: 0.2)", [](CaseConfig& c) { return at(c.material.hr); }},
      {"walls.friction", K::real, "", true, 0.0, 10.0, false, false, {},
       "wall friction coefficient (the text: that of the elements)", [](CaseConfig& c) { return at(c.walls.mu); }},
      {"walls.stiffness_factor", K::real, "", false, 1e-6, 1e6, false, false, {},
       "wall contact stiffness / (kn, ks)", [](CaseConfig& c) { return at(c.walls.stiffness_factor); }},
      {"loading.strain_rate", K::real, "1/s", true, 1e-9, 1e3, false, false, {},
       "wall-gap strain rate (Table 2: 1e-3)", [](CaseConfig& c) { return at(c.loading.strain_rate); }},
      {"loading.final_strain", K::real, "", true, 0.0, 0.5, true, true, {},
       "strain at which the run ends (the text: 0.010)", [](CaseConfig& c) { return at(c.loading.final_strain); }},
      {"loading.time_step", K::real, "s", true, 1e-10, 100.0, false, false, {},
       "time step (Table 2: 1e-4; also below the stability bound)", [](CaseConfig& c) { return at(c.loading.dt); }},
      {"loading.test", K::word, "", false, unbounded, unbounded, false, false, {"compression", "confined", "tension"},
       "the laboratory test: compression between the platens (the paper's), the same with a block in a membrane at loading.confining_pressure (the triaxial test), or the end layers held by the platens and pulled apart (MODEL.md)",
       [](CaseConfig& c) { return at(c.loading.test); }},
      {"loading.confining_pressure", K::real, "Pa", true, 0.0, 1e12, false, false, {},
       "the confining pressure p on the block's six faces (the platens' stress is then the deviator; the paper's UCS is about 1.4e5)",
       [](CaseConfig& c) { return at(c.loading.confining_pressure); }, nullptr, "",
       [](const CaseConfig& c) { return c.loading.test == LabTest::confined; }, "loading.test = \"confined\""},
      {"loading.confining_ramp", K::real, "s", false, 0.0, 1e6, false, false, {},
       "time over which p rises linearly from 0 before the platens move (many transits of a wave, 0.02 s at the paper's element)",
       [](CaseConfig& c) { return at(c.loading.confining_ramp); }, nullptr, "",
       [](const CaseConfig& c) { return c.loading.test == LabTest::confined; }, "loading.test = \"confined\""},
      {"model.rotation_slip", K::word, "", false, unbounded, unbounded, false, false,
       {"contact_point", "unbonded_only", "relative_rotation"},
       "how rotations enter the shear slip (eqs. 6, 9, 11; MODEL.md)",
       [](CaseConfig& c) { return at(c.model.rotation_slip); }},
      {"model.rotation_constraint", K::word, "", false, unbounded, unbounded, false, false,
       {"none", "held_while_bonded", "held_until_first_break", "bond_moment"},
       "whether a bonded element rotates (\"constrained rotation\"; MODEL.md)",
       [](CaseConfig& c) { return at(c.model.rotation_constraint); }},
      {"model.strain_definition", K::word, "", false, unbounded, unbounded, false, false,
       {"wall_gap", "end_layers"}, "the strain of the headline numbers (both are recorded)",
       [](CaseConfig& c) { return at(c.model.strain_definition); }},
      {"model.stress_area", K::word, "", false, unbounded, unbounded, false, false, {"envelope", "centres"},
       "the area of the headline stress (both are recorded)", [](CaseConfig& c) { return at(c.model.stress_area); }},
      {"output.sample_every", K::integer, "", false, 1, 1e6, false, false, {},
       "steps between rows of stress_strain.csv", [](CaseConfig& c) { return at(c.output.sample_every); }},
      {"output.checkpoint_every", K::integer, "", false, 1, 1e12, false, false, {},
       "steps between checkpoints", [](CaseConfig& c) { return at(c.output.checkpoint_every); }},
      {"output.snapshot_strains", K::reals, "", false, 0.0, 0.5, false, true, {},
       "nominal strains of the VTK snapshots (each at most loading.final_strain)",
       [](CaseConfig& c) { return at(c.output.snapshot_strains); }},
      {"output.snapshot_broken", K::reals, "", false, 0.0, 1.0, true, false, {},
       "fractions of broken bonds that also take a snapshot", [](CaseConfig& c) { return at(c.output.snapshot_broken); }},
      {"output.snapshot_drop", K::reals, "", false, 0.0, 1.0, true, false, {},
       "fractions of the peak stress: a snapshot when the stress, after its largest value so far, first falls below each",
       [](CaseConfig& c) { return at(c.output.snapshot_drop); }},
  };
  return t;
}

const CaseKey* find_case_key(const std::string& key) {
  for (const CaseKey& k : case_keys())
    if (key == k.key) return &k;
  return nullptr;
}

namespace {
// The field of a key in a config that is only read.
KeyField field_of(const CaseKey& k, const CaseConfig& c) { return k.field(const_cast<CaseConfig&>(c)); }

const char* word_of(const char* key, int index) {
  return find_case_key(key)->words.at(static_cast<std::size_t>(index));
}

bool in_range(const CaseKey& k, double x) {
  return (k.lo_open ? x > k.lo : x >= k.lo) && (k.hi_open ? x < k.hi : x <= k.hi);
}
}  // namespace

const char* to_string(RotationSlip v) { return word_of("model.rotation_slip", static_cast<int>(v)); }
const char* to_string(RotationConstraint v) {
  return word_of("model.rotation_constraint", static_cast<int>(v));
}
const char* to_string(StrainDefinition v) {
  return word_of("model.strain_definition", static_cast<int>(v));
}
const char* to_string(StressArea v) { return word_of("model.stress_area", static_cast<int>(v)); }
const char* to_string(SampleShape v) { return word_of("sample.shape", static_cast<int>(v)); }
const char* to_string(LabTest v) { return word_of("loading.test", static_cast<int>(v)); }

double number_of(const CaseKey& k, const CaseConfig& c) {
  return std::visit(
      [&](auto* p) -> double {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_arithmetic_v<T>) return static_cast<double>(*p);
        else throw CaseError(std::string(k.key) + ": not a number key");
      },
      field_of(k, c));
}

void set_number(CaseConfig& c, const std::string& key, double value) {
  const CaseKey* k = find_case_key(key);
  if (!k) throw CaseError(key + ": unknown key");
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_integral_v<T>) {
          if (!(value == std::floor(value) && in_range(*k, value)))
            throw CaseError(key + ": must be a whole number in " + describe(*k));
        }
        if constexpr (std::is_arithmetic_v<T>) *p = static_cast<T>(value);
        else throw CaseError(key + ": not a number key");
      },
      k->field(c));
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t k = 0; k <= b.size(); ++k) row[k] = k;
  for (std::size_t x = 1; x <= a.size(); ++x) {
    std::size_t diag = row[0];
    row[0] = x;
    for (std::size_t y = 1; y <= b.size(); ++y) {
      const std::size_t up = row[y];
      row[y] = std::min({row[y] + 1, row[y - 1] + 1, diag + (a[x - 1] == b[y - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string suggestion(const std::string& word, const std::vector<std::string>& choices) {
  std::string best;
  std::size_t best_d = 3;  // suggest only close matches
  for (const auto& c : choices) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

namespace {

constexpr std::size_t kMaxCaseBytes = 1u << 20;  // case files are a few kB

// "section.name" in its two parts; a top-level key has the section "".
std::string section_of(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}
std::string name_of(const std::string& key) { return key.substr(key.find('.') + 1); }  // npos + 1 = 0

// The value of a key in a parsed file, or nullptr where it is absent.
const toml::value* value_at(const toml::value& root, const std::string& key) {
  const std::string section = section_of(key), name = name_of(key);
  const toml::value* t = &root;
  if (!section.empty()) {
    if (!root.contains(section) || !root.at(section).is_table()) return nullptr;
    t = &root.at(section);
  }
  return t->contains(name) ? &t->at(name) : nullptr;
}

// The keys of a section of a case file ("" for the top level), and the sections.
std::vector<std::string> keys_of(const std::string& section) {
  std::vector<std::string> names;
  for (const CaseKey& k : case_keys())
    if (section_of(k.key) == section) names.push_back(name_of(k.key));
  return names;
}
std::vector<std::string> sections() {
  std::vector<std::string> names;
  for (const CaseKey& k : case_keys()) {
    const std::string section = section_of(k.key);
    if (!section.empty() && std::find(names.begin(), names.end(), section) == names.end())
      names.push_back(section);
  }
  return names;
}

std::string where(const toml::value& v, const std::string& origin) {
  const auto loc = v.location();
  if (loc.file_name().rfind("--set ", 0) == 0) return loc.file_name();  // a command-line value
  if (loc.line() == 0) return origin;
  return origin + ":" + std::to_string(loc.line());
}

// A value as written in its file or --set (toml11 reads 1e400 as the largest double and
// 1e-400 as zero, so a range check on the value alone cannot tell them from real input).
std::string literal(const toml::value& v) {
  const auto loc = v.location();
  const std::string line = loc.line_str();
  if (loc.column() < 1 || loc.column() - 1 >= line.size()) return "";
  std::string t = line.substr(loc.column() - 1, loc.region());
  t.erase(std::remove(t.begin(), t.end(), '_'), t.end());
  return t;
}
bool out_of_double_range(const toml::value& v) {
  const double x = v.as_floating();
  if (!std::isfinite(x)) return false;  // inf and nan are TOML values: the ranges refuse them
  if (std::fabs(x) == DBL_MAX) return true;
  const std::string t = literal(v);
  errno = 0;
  std::strtod(t.c_str(), nullptr);
  return errno == ERANGE;
}

struct Reader {
  const toml::value& root;
  std::string origin;

  [[noreturn]] void fail(const toml::value& at, const std::string& key,
                         const std::string& why) const {
    throw CaseError(where(at, origin) + ": " + key + ": " + why);
  }
  double number(const toml::value& v, const std::string& k) const {
    if (v.is_floating()) {
      if (out_of_double_range(v))
        fail(v, k, "'" + literal(v) + "' is outside the range of a double (magnitudes 2.2e-308 to 1.8e308)");
      return v.as_floating();
    }
    if (v.is_integer()) return static_cast<double>(whole(v, k));
    fail(v, k, "must be a number");
  }
  // toml11 clamps an integer literal beyond 64 bits to the nearest limit: refuse the limits.
  std::int64_t whole(const toml::value& v, const std::string& k) const {
    const std::int64_t x = v.as_integer();
    if (x == INT64_MAX || x == INT64_MIN)
      fail(v, k, "'" + literal(v) + "' is outside the range of a 64-bit integer");
    return x;
  }
  // The value of key k, read into its field of c as its type says; an absent optional key
  // keeps c's value or takes its derived default.
  void read(const CaseKey& k, CaseConfig& c) const {
    const std::string key = k.key;
    const toml::value* v = value_at(root, key);
    if (k.applies && !k.applies(c)) {
      if (v) fail(*v, key, std::string("only with ") + k.applies_text);
      return;
    }
    if (!v) {
      if (k.required) throw CaseError(origin + ": " + key + ": required value is missing");
      if (k.derived) set_number(c, key, k.derived(c));
      return;
    }
    std::visit([&](auto* p) { read_into(k, *v, *p); }, k.field(c));
  }
  void read_into(const CaseKey& k, const toml::value& v, std::string& out) const {
    if (!v.is_string()) fail(v, k.key, "must be a string");
    out = v.as_string().str;
  }
  void read_into(const CaseKey& k, const toml::value& v, std::array<int, 3>& out) const {
    if (!v.is_array() || v.as_array().size() != 3)
      fail(v, k.key, "must be an array of three integers [nx, ny, nz]");
    for (int a = 0; a < 3; ++a) out[a] = static_cast<int>(counted(k, v.as_array()[a]));
  }
  void read_into(const CaseKey& k, const toml::value& v, double& out) const { out = number(v, k.key); }
  template <class T, std::enable_if_t<std::is_integral_v<T>, int> = 0>
  void read_into(const CaseKey& k, const toml::value& v, T& out) const {
    out = static_cast<T>(counted(k, v));
  }
  void read_into(const CaseKey& k, const toml::value& v, std::vector<double>& out) const {
    if (!v.is_array()) fail(v, k.key, "must be an array of numbers");
    out.clear();
    for (const auto& x : v.as_array()) out.push_back(number(x, k.key));
  }
  template <class T, std::enable_if_t<std::is_enum_v<T>, int> = 0>
  void read_into(const CaseKey& k, const toml::value& v, T& out) const {
    if (!v.is_string()) fail(v, k.key, "must be a string");
    const std::string got = v.as_string().str;
    const std::vector<std::string> allowed(k.words.begin(), k.words.end());
    const auto hit = std::find(allowed.begin(), allowed.end(), got);
    if (hit != allowed.end()) {
      out = static_cast<T>(hit - allowed.begin());
      return;
    }
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(v, k.key, "unknown value '" + got + "'; one of: " + list + suggestion(got, allowed));
  }
  // A whole number within its key's range, checked before it is narrowed to its field.
  std::int64_t counted(const CaseKey& k, const toml::value& v) const {
    if (!v.is_integer()) fail(v, k.key, k.type == KeyType::grid ? "must be an array of three integers" : "must be an integer");
    const std::int64_t x = whole(v, k.key);
    if (!in_range(k, static_cast<double>(x))) fail(v, k.key, "must be in " + describe(k) + " (got " + std::to_string(x) + ")");
    return x;
  }
};

void check_keys(const toml::value& root, const std::string& origin) {
  const std::vector<std::string> tables = sections(), top = keys_of("");
  for (const auto& kv : root.as_table()) {
    const std::string& key = kv.first;
    const toml::value& val = kv.second;
    if (std::find(tables.begin(), tables.end(), key) != tables.end()) {
      if (!val.is_table()) throw CaseError(where(val, origin) + ": " + key + ": must be a table [" + key + "]");
      const std::vector<std::string> known = keys_of(key);
      for (const auto& sub : val.as_table())
        if (std::find(known.begin(), known.end(), sub.first) == known.end())
          throw CaseError(where(sub.second, origin) + ": " + key + "." + sub.first +
                          ": unknown key" + suggestion(sub.first, known));
      continue;
    }
    if (std::find(top.begin(), top.end(), key) != top.end()) continue;
    std::vector<std::string> all = tables;
    all.insert(all.end(), top.begin(), top.end());
    throw CaseError(where(val, origin) + ": " + key + ": unknown key" + suggestion(key, all));
  }
}

// Case files are small and flat. The TOML parser recurses on nested arrays and inline
// tables, so deep nesting (found by the fuzzer) would overflow the stack: refuse it first.
void check_shape(const std::string& text, const std::string& origin) {
  if (text.size() > kMaxCaseBytes) throw CaseError(origin + ": larger than 1 MiB; not a case file");
  int depth = 0, line = 1;
  char quote = 0;
  bool comment = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char ch = text[k];
    // TOML is UTF-8; the parser mishandles malformed sequences (found by the fuzzer: '\x8e')
    const auto u = static_cast<unsigned char>(ch);
    if (u >= 0x80) {
      const int extra = u >= 0xf0 && u < 0xf5 ? 3 : u >= 0xe0 ? 2 : u >= 0xc2 && u < 0xe0 ? 1 : -1;
      bool ok = extra > 0 && k + extra < text.size();
      for (int b = 1; ok && b <= extra; ++b) ok = (static_cast<unsigned char>(text[k + b]) & 0xc0) == 0x80;
      if (!ok) throw CaseError(origin + ":" + std::to_string(line) + ": not valid UTF-8");
      k += static_cast<std::size_t>(extra);
      continue;
    }
    if (ch == '\0') throw CaseError(origin + ":" + std::to_string(line) + ": contains a NUL byte");
    if (ch == '\n') {
      ++line;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (ch == '\\' && quote == '"') ++k;
      else if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '#') comment = true;
    else if (ch == '"' || ch == '\'') quote = ch;
    else if (ch == '[' || ch == '{') {
      if (++depth > 16)
        throw CaseError(origin + ":" + std::to_string(line) + ": arrays or tables nested deeper than 16");
    } else if (ch == ']' || ch == '}') depth = std::max(0, depth - 1);
  }
}

}  // namespace

namespace {

// "section.key=value" into the parsed file, the value read as TOML.
void apply_override(toml::value& root, const std::string& item) {
  const auto eq = item.find('=');
  const std::string key = item.substr(0, eq);
  if (eq == std::string::npos || key.empty())
    throw CaseError("--set " + item + ": expected key=value, e.g. material.cohesion=100");
  const std::string origin = "--set " + item;  // messages quote the override as given
  check_shape(item, origin);
  const CaseKey* k = find_case_key(key);
  if (!k) {  // blamed on the override, not on the file it changes
    std::vector<std::string> all;
    for (const CaseKey& c : case_keys()) all.push_back(c.key);
    throw CaseError(origin + ": " + key + ": unknown key" + suggestion(key, all));
  }
  // A word key's value as typed on a command line, a bare word: the key table knows it is a
  // string (a quoted one, or anything else, is read as TOML)
  std::string text = item.substr(eq + 1);
  const bool bare = !text.empty() && std::all_of(text.begin(), text.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' || ch == '+';
  });
  if ((k->type == KeyType::word || k->type == KeyType::name) && bare) text = '"' + text + '"';
  toml::value snippet;
  try {
    std::istringstream in("v = " + text + "\n");
    snippet = toml::parse(in, origin);
  } catch (const std::exception& e) {
    throw CaseError(origin + ": not a TOML value: " + e.what());
  }
  const toml::value& v = snippet.at("v");
  const std::string section = section_of(key);
  if (section.empty()) {
    root[key] = v;
  } else {
    if (root.contains(section) && !root.at(section).is_table())
      throw CaseError(origin + ": " + section + " is not a table");
    if (!root.contains(section)) root[section] = toml::table{};
    root[section][name_of(key)] = v;
  }
}

}  // namespace

CaseConfig parse_case(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides) {
  check_shape(text, origin);
  toml::value root;
  try {
    std::istringstream in(text);
    root = toml::parse(in, origin);
  } catch (const std::exception& e) {
    throw CaseError(origin + ": not valid TOML: " + e.what());
  }
  for (const auto& o : overrides) apply_override(root, o);
  check_keys(root, origin);
  Reader r{root, origin};
  CaseConfig c;
  try {
    for (const CaseKey& k : case_keys()) r.read(k, c);
    if (c.sample.shape == SampleShape::cylinder)
      c.sample.grid = Sample::cylinder_grid(c.sample.diameter, c.sample.height, c.material.r0);
    if (c.sample.shape == SampleShape::disc)
      c.sample.grid = Sample::disc_grid(c.sample.diameter, c.sample.thickness, c.material.r0);
  } catch (const toml::exception& e) {
    throw CaseError(origin + ": " + e.what());
  }

  const auto errors = validation_errors(c);
  if (!errors.empty()) {
    // point at the line of the offending key where there is one
    const std::string& first = errors.front();
    const toml::value* v = value_at(root, first.substr(0, first.find(':')));
    throw CaseError((v ? where(*v, origin) : origin) + ": " + first);
  }
  return c;
}

namespace {
// The text of a case file, checked to be a regular file of at most 1 MiB before it is read
// (a FIFO or /dev/zero never ends; a directory is not a case file).
std::string case_text(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw CaseError(path + ": cannot open case file (no such file)");
  if (fs::is_directory(st)) throw CaseError(path + ": is a directory, not a case file");
  if (!fs::is_regular_file(st)) throw CaseError(path + ": is not a regular file (a FIFO or device?), not a case file");
  if (fs::file_size(path, ec) > kMaxCaseBytes) throw CaseError(path + ": larger than 1 MiB; not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path + ": cannot open case file");
  std::string text(kMaxCaseBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;  // a file that grew past the limit meanwhile is refused by check_shape
}
}  // namespace

CaseConfig read_case_file(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_case(case_text(path), path, overrides);
}

std::string where_key(const std::string& path, const std::vector<std::string>& overrides,
                      const std::string& key) {
  for (auto o = overrides.rbegin(); o != overrides.rend(); ++o)
    if (o->substr(0, o->find('=')) == key) return "--set " + *o;
  try {
    std::istringstream in(case_text(path));
    const toml::value root = toml::parse(in, path);
    const toml::value* v = value_at(root, key);
    return v ? where(*v, path) : path;
  } catch (const std::exception&) {
    return path;
  }
}

std::string describe(const CaseKey& k) {
  std::ostringstream s;
  switch (k.type) {
    case KeyType::name: return "a plain file name";
    case KeyType::word: {
      std::string words;
      for (const char* w : k.words) words += (words.empty() ? "" : " | ") + std::string(w);
      return words;
    }
    case KeyType::grid:
    case KeyType::integer: s << std::fixed << std::setprecision(0) << k.lo << ".." << k.hi; break;
    case KeyType::real:
    case KeyType::reals:
      s << std::setprecision(6) << (k.lo_open ? "(" : "[") << k.lo << ", " << k.hi << (k.hi_open ? ")" : "]")
        << (*k.unit ? " " : "") << k.unit;
  }
  return s.str();
}

namespace {
bool plain_file_name(const std::string& n) {
  if (n.empty() || n.size() > 64 || n[0] == '.' || n[0] == '-') return false;
  return std::all_of(n.begin(), n.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '+' || ch == '-';
  });
}
std::string printable(const std::string& n) {
  std::string out = n.substr(0, 80);
  for (char& ch : out)
    if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f) ch = '?';
  return out;
}
}  // namespace

std::vector<std::string> validation_errors(const CaseConfig& c) {
  std::vector<std::string> e;
  auto fmt = [](double x) {
    std::ostringstream s;
    s << std::setprecision(6) << x;
    return s.str();
  };
  for (const CaseKey& k : case_keys()) {
    const std::string key = k.key;
    if (k.applies && !k.applies(c)) continue;
    switch (k.type) {
      case KeyType::name:  // it builds the default run folder runs/<name> and heads every file
        if (!plain_file_name(c.name))
          e.push_back(key + ": must be a plain file name of 1 to 64 letters, digits, '.', '_', '+' or "
                      "'-', not starting with '.' or '-' (got '" + printable(c.name) + "')");
        break;
      case KeyType::grid:
        for (int n : c.sample.grid)
          if (!in_range(k, n)) e.push_back(key + ": each count must be in " + describe(k) + " (got " + std::to_string(n) + ")");
        break;
      case KeyType::real:
      case KeyType::integer:
        if (!in_range(k, number_of(k, c))) e.push_back(key + ": must be in " + describe(k) + " (got " + fmt(number_of(k, c)) + ")");
        break;
      case KeyType::reals:
        for (double x : *std::get<std::vector<double>*>(field_of(k, c)))
          if (!in_range(k, x)) e.push_back(key + ": " + fmt(x) + " is outside " + describe(k));
        break;
      case KeyType::word: break;  // an enum holds one of its words
    }
  }
  if (c.sample.shape == SampleShape::cylinder && e.empty()) {
    // a centre within one site of the axis in every layer, and two layers: two elements at least
    const double r0 = c.material.r0, site = r0 * std::sqrt(2.0);
    if (c.sample.diameter < 2.0 * (r0 + site))
      e.push_back("sample.diameter: must be at least 2 (r0 + r0 sqrt 2) = " + fmt(2.0 * (r0 + site)) +
                  " m, three sites across (got " + fmt(c.sample.diameter) + ")");
    if (c.sample.height < 2.0 * r0 + site)
      e.push_back("sample.height: must be at least 2 r0 + r0 sqrt 2 = " + fmt(2.0 * r0 + site) +
                  " m, two layers (got " + fmt(c.sample.height) + ")");
    for (int n : c.sample.grid)
      if (n > 100000) e.push_back("sample.diameter: more than 100000 sites across or up (sample.height)");
  }
  if (c.sample.shape == SampleShape::disc && e.empty()) {
    const double r0 = c.material.r0, site = r0 * std::sqrt(2.0);
    if (c.sample.diameter < 2.0 * (r0 + site))
      e.push_back("sample.diameter: must be at least 2 (r0 + r0 sqrt 2) = " + fmt(2.0 * (r0 + site)) +
                  " m, three sites across (got " + fmt(c.sample.diameter) + ")");
    if (c.sample.thickness < 2.0 * r0)
      e.push_back("sample.thickness: must be at least 2 r0 = " + fmt(2.0 * r0) + " m, one layer (got " +
                  fmt(c.sample.thickness) + ")");
    for (int n : c.sample.grid)
      if (n > 100000) e.push_back("sample.diameter: more than 100000 sites across or thick (sample.thickness)");
  }
  if (c.loading.test == LabTest::confined && c.sample.shape != SampleShape::block)
    e.push_back("loading.test: \"confined\" loads the lateral faces of a block: sample.shape must be \"block\"");
  const double cells = static_cast<double>(c.sample.grid[0]) * c.sample.grid[1] * c.sample.grid[2];
  // the sites with even index sum: half the cells, and the corner's extra one when all are odd
  const double elements = std::floor((cells + 1.0) / 2.0);
  if (c.sample.shape == SampleShape::block && elements < 2 && e.empty())
    e.push_back("sample.grid: the sample must hold at least two elements (got " + fmt(elements) + " in [" +
                std::to_string(c.sample.grid[0]) + ", " + std::to_string(c.sample.grid[1]) + ", " +
                std::to_string(c.sample.grid[2]) + "])");
  if (cells > 2e8) e.push_back("sample.grid: more than 1e8 elements (got " + fmt(cells / 2) + ")");
  if (e.empty()) {
    const double steps = c.loading.final_strain / (c.loading.strain_rate * c.loading.dt);
    if (!(steps >= 0.5)) e.push_back("loading.final_strain: reached in less than one time step");
    if (steps > 1e10) e.push_back("loading.time_step: more than 1e10 steps to final_strain (got " + fmt(steps) + ")");
  }
  if (c.output.snapshot_strains.size() + c.output.snapshot_broken.size() + c.output.snapshot_drop.size() > 1000)
    e.push_back("output.snapshot_strains: more than 1000 snapshots with output.snapshot_broken and output.snapshot_drop");
  for (double s : c.output.snapshot_strains)
    if (s > c.loading.final_strain)
      e.push_back("output.snapshot_strains: " + fmt(s) + " is beyond loading.final_strain");
  return e;
}

namespace {
struct Shortest {  // the shortest text that reads back to the same double
  double x;
};
std::ostream& operator<<(std::ostream& o, Shortest s) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, s.x);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // stay a TOML float
  return o << t;
}
}  // namespace

namespace {
// A key's value as TOML text.
std::string toml_text(const CaseKey& k, const CaseConfig& c) {
  std::ostringstream o;
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, std::string>) o << '"' << *p << '"';  // a plain file name: no escapes
        else if constexpr (std::is_same_v<T, double>) o << Shortest{*p};
        else if constexpr (std::is_integral_v<T>) o << *p;
        else if constexpr (std::is_enum_v<T>) o << '"' << k.words.at(static_cast<std::size_t>(*p)) << '"';
        else {
          o << '[';
          for (std::size_t n = 0; n < p->size(); ++n) {
            o << (n ? ", " : "");
            if constexpr (std::is_same_v<T, std::vector<double>>) o << Shortest{(*p)[n]};
            else o << (*p)[n];
          }
          o << ']';
        }
      },
      field_of(k, c));
  return o.str();
}
}  // namespace

std::string default_text(const CaseKey& k) {
  if (k.required) return "required";
  if (k.derived) return k.derived_text;
  return toml_text(k, CaseConfig{});
}

std::string case_to_toml(const CaseConfig& c) {
  std::ostringstream o;
  std::string section;
  for (const CaseKey& k : case_keys()) {
    if (k.applies && !k.applies(c)) continue;
    if (!section_of(k.key).empty() && section_of(k.key) != section) {
      section = section_of(k.key);
      o << "\n[" << section << "]\n";
    }
    o << name_of(k.key) << " = " << toml_text(k, c) << "\n";
  }
  return o.str();
}

}  // namespace rockdem
