#include "rockdem/io/case_file.hpp"

#include <algorithm>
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
#include <map>
#include <set>
#include <sstream>
#include <toml.hpp>

namespace rockdem {

const std::vector<ChoiceKey>& choice_keys() {
  static const std::vector<ChoiceKey> t = {
      {"model.rotation_slip", {"contact_point", "unbonded_only", "relative_rotation"},
       "how rotations enter the shear slip (eqs. 6, 9, 11; MODEL.md)"},
      {"model.rotation_constraint", {"none", "held_while_bonded", "held_until_first_break"},
       "whether a bonded element rotates (\"constrained rotation\"; MODEL.md)"},
      {"model.strain_definition", {"wall_gap", "end_layers"},
       "the strain of the headline numbers (both are recorded)"},
      {"model.stress_area", {"envelope", "centres"},
       "the area of the headline stress (both are recorded)"},
  };
  return t;
}

namespace {
const char* choice_name(const char* key, int index) {
  for (const ChoiceKey& k : choice_keys())
    if (std::string(k.key) == key) return k.choices.at(static_cast<std::size_t>(index));
  return "?";
}
}  // namespace

const char* to_string(RotationSlip v) { return choice_name("model.rotation_slip", static_cast<int>(v)); }
const char* to_string(RotationConstraint v) {
  return choice_name("model.rotation_constraint", static_cast<int>(v));
}
const char* to_string(StrainDefinition v) {
  return choice_name("model.strain_definition", static_cast<int>(v));
}
const char* to_string(StressArea v) { return choice_name("model.stress_area", static_cast<int>(v)); }

namespace {

constexpr std::size_t kMaxCaseBytes = 1u << 20;  // case files are a few kB

// The schema: section -> keys. Keys marked '?' are optional.
const std::map<std::string, std::vector<std::string>>& schema() {
  static const std::map<std::string, std::vector<std::string>> s = {
      {"", {"name"}},
      {"sample", {"grid", "radius", "mass", "weak_fraction?", "weak_seed?"}},
      {"material", {"ks", "kn?", "kr?", "cohesion", "friction", "damping_normal",
                    "damping_shear", "damping_rotation"}},
      {"walls", {"friction", "stiffness_factor?"}},
      {"loading", {"strain_rate", "final_strain", "time_step"}},
      {"model", {"rotation_slip?", "rotation_constraint?", "strain_definition?", "stress_area?"}},
      {"output", {"sample_every?", "checkpoint_every?", "snapshot_strains?", "snapshot_broken?"}},
  };
  return s;
}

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

std::string strip(const std::string& key) {
  return key.back() == '?' ? key.substr(0, key.size() - 1) : key;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& choices) {
  std::string best;
  std::size_t best_d = 3;  // suggest only close matches
  for (const auto& c : choices) {
    const std::size_t d = edit_distance(word, strip(c));
    if (d < best_d) best_d = d, best = strip(c);
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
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
  const toml::value* find(const std::string& section, const std::string& key) const {
    const toml::value* t = &root;
    if (!section.empty()) {
      if (!root.contains(section)) return nullptr;
      t = &root.at(section);
    }
    return t->contains(key) ? &t->at(key) : nullptr;
  }
  std::string full(const std::string& section, const std::string& key) const {
    return section.empty() ? key : section + "." + key;
  }
  const toml::value& need(const std::string& section, const std::string& key) const {
    const toml::value* v = find(section, key);
    if (!v) throw CaseError(origin + ": " + full(section, key) + ": required value is missing");
    return *v;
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
  double real(const std::string& s, const std::string& k, const double* fallback = nullptr) const {
    const toml::value* v = find(s, k);
    if (!v && fallback) return *fallback;
    return number(v ? *v : need(s, k), full(s, k));
  }
  long integer(const std::string& s, const std::string& k, long fallback) const {
    const toml::value* v = find(s, k);
    if (!v) return fallback;
    if (!v->is_integer()) fail(*v, full(s, k), "must be an integer");
    return static_cast<long>(whole(*v, full(s, k)));
  }
  // The index of a choice key's value among its choices (choice_keys()); 0 when absent.
  int choice(const std::string& key) const {
    const auto dot = key.find('.');
    const toml::value* v = find(key.substr(0, dot), key.substr(dot + 1));
    if (!v) return 0;
    if (!v->is_string()) fail(*v, key, "must be a string");
    const std::string got = v->as_string().str;
    for (const ChoiceKey& c : choice_keys()) {
      if (c.key != key) continue;
      const std::vector<std::string> allowed(c.choices.begin(), c.choices.end());
      const auto at = std::find(allowed.begin(), allowed.end(), got);
      if (at != allowed.end()) return static_cast<int>(at - allowed.begin());
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(*v, key, "unknown value '" + got + "'; one of: " + list + suggestion(got, allowed));
    }
    fail(*v, key, "not a choice key");
  }
};

void check_keys(const toml::value& root, const std::string& origin) {
  const auto& sch = schema();
  std::vector<std::string> sections;
  for (const auto& kv : sch)
    if (!kv.first.empty()) sections.push_back(kv.first);
  for (const auto& kv : root.as_table()) {
    const std::string& key = kv.first;
    const toml::value& val = kv.second;
    if (sch.count(key) && !key.empty()) {
      if (!val.is_table()) throw CaseError(where(val, origin) + ": " + key + ": must be a table [" + key + "]");
      const auto& known = sch.at(key);
      for (const auto& sub : val.as_table()) {
        const bool ok = std::any_of(known.begin(), known.end(),
                                    [&](const std::string& k) { return strip(k) == sub.first; });
        if (!ok)
          throw CaseError(where(sub.second, origin) + ": " + key + "." + sub.first +
                          ": unknown key" + suggestion(sub.first, known));
      }
      continue;
    }
    const auto& top = sch.at("");
    if (std::find(top.begin(), top.end(), key) != top.end()) continue;
    std::vector<std::string> all = sections;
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
  const auto dot = key.find('.');
  if (eq == std::string::npos || key.empty())
    throw CaseError("--set " + item + ": expected key=value, e.g. material.cohesion=100");
  const std::string origin = "--set " + item;  // messages quote the override as given
  check_shape(item, origin);
  toml::value snippet;
  try {
    std::istringstream in("v = " + item.substr(eq + 1) + "\n");
    snippet = toml::parse(in, origin);
  } catch (const std::exception& e) {
    throw CaseError(origin + ": not a TOML value: " + e.what());
  }
  const toml::value& v = snippet.at("v");
  if (dot == std::string::npos) {
    root[key] = v;
  } else {
    const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
    if (root.contains(section) && !root.at(section).is_table())
      throw CaseError(origin + ": " + section + " is not a table");
    if (!root.contains(section)) root[section] = toml::table{};
    root[section][name] = v;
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
    const toml::value& name = r.need("", "name");
    if (!name.is_string()) r.fail(name, "name", "must be a string");
    c.name = name.as_string().str;

    const toml::value& grid = r.need("sample", "grid");
    if (!grid.is_array() || grid.as_array().size() != 3)
      r.fail(grid, "sample.grid", "must be an array of three integers [nx, ny, nz]");
    for (int a = 0; a < 3; ++a) {
      const toml::value& g = grid.as_array()[a];
      if (!g.is_integer()) r.fail(g, "sample.grid", "must be an array of three integers");
      const auto gi = r.whole(g, "sample.grid");
      if (gi < 1 || gi > 100000) r.fail(g, "sample.grid", "each count must be in 1..100000");
      c.sample.grid[a] = static_cast<int>(gi);
    }
    Material& m = c.material;
    m.r0 = r.real("sample", "radius");
    m.m0 = r.real("sample", "mass");
    const double zero = 0.0;
    c.sample.weak_fraction = r.real("sample", "weak_fraction", &zero);
    const long seed = r.integer("sample", "weak_seed", 0);
    if (seed < 0) r.fail(*r.find("sample", "weak_seed"), "sample.weak_seed", "must be >= 0");
    c.sample.weak_seed = static_cast<std::uint64_t>(seed);

    m.ks = r.real("material", "ks");
    m.kn = r.real("material", "kn", &m.ks);                 // paper: kn = ks
    const double kr_paper = 2.0 * m.r0 * m.ks;             // paper: kr = 2 r0 ks
    m.kr = r.real("material", "kr", &kr_paper);
    m.c = r.real("material", "cohesion");
    m.mu = r.real("material", "friction");
    m.hn = r.real("material", "damping_normal");
    m.hs = r.real("material", "damping_shear");
    m.hr = r.real("material", "damping_rotation");

    c.walls.mu = r.real("walls", "friction");
    const double one = 1.0;
    c.walls.stiffness_factor = r.real("walls", "stiffness_factor", &one);

    c.loading.strain_rate = r.real("loading", "strain_rate");
    c.loading.final_strain = r.real("loading", "final_strain");
    c.loading.dt = r.real("loading", "time_step");

    c.model.rotation_slip = static_cast<RotationSlip>(r.choice("model.rotation_slip"));
    c.model.rotation_constraint = static_cast<RotationConstraint>(r.choice("model.rotation_constraint"));
    c.model.strain_definition = static_cast<StrainDefinition>(r.choice("model.strain_definition"));
    c.model.stress_area = static_cast<StressArea>(r.choice("model.stress_area"));

    const long every = r.integer("output", "sample_every", 10);
    if (every < 1 || every > 1000000)
      r.fail(*r.find("output", "sample_every"), "output.sample_every", "must be in 1..1000000");
    c.output.sample_every = static_cast<int>(every);
    c.output.checkpoint_every = r.integer("output", "checkpoint_every", 10000);
    if (c.output.checkpoint_every < 1 || c.output.checkpoint_every > 1000000000000L)
      r.fail(*r.find("output", "checkpoint_every"), "output.checkpoint_every", "must be in 1..1e12");
    if (const toml::value* snaps = r.find("output", "snapshot_strains")) {
      if (!snaps->is_array()) r.fail(*snaps, "output.snapshot_strains", "must be an array of numbers");
      for (const auto& s : snaps->as_array()) c.output.snapshot_strains.push_back(r.number(s, "output.snapshot_strains"));
    }
    if (const toml::value* snaps = r.find("output", "snapshot_broken")) {
      if (!snaps->is_array()) r.fail(*snaps, "output.snapshot_broken", "must be an array of numbers");
      for (const auto& s : snaps->as_array()) c.output.snapshot_broken.push_back(r.number(s, "output.snapshot_broken"));
    }
  } catch (const toml::exception& e) {
    throw CaseError(origin + ": " + e.what());
  }

  const auto errors = validation_errors(c);
  if (!errors.empty()) {
    // point at the line of the offending key where there is one
    const std::string& first = errors.front();
    const std::string key = first.substr(0, first.find(':'));
    const auto dot = key.find('.');
    const toml::value* v =
        dot == std::string::npos ? r.find("", key) : r.find(key.substr(0, dot), key.substr(dot + 1));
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
    const auto dot = key.find('.');
    const toml::value* t = &root;
    if (dot != std::string::npos) {
      if (!root.contains(key.substr(0, dot))) return path;
      t = &root.at(key.substr(0, dot));
    }
    const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
    return t->is_table() && t->contains(name) ? where(t->at(name), path) : path;
  } catch (const std::exception&) {
    return path;
  }
}

const std::vector<KeyRange>& key_ranges() {
  // Dimensional values: 1e-6 to 1e6 times the paper's Table 2 value (given in the meaning).
  static const std::vector<KeyRange> t = {
      {"sample.radius", "m", 5e-8, 5e4, false, false, "element radius r0 (Table 2: 0.05)",
       [](const CaseConfig& c) { return c.material.r0; }},
      {"sample.mass", "kg", 1.12e-6, 1.12e6, false, false, "element mass m0 (Table 2: 1.12)",
       [](const CaseConfig& c) { return c.material.m0; }},
      {"sample.weak_fraction", "", 0.0, 1.0, false, false,
       "fraction of bonds whose cohesion is c U[0,1) (case B: 0.01)",
       [](const CaseConfig& c) { return c.sample.weak_fraction; }},
      {"material.ks", "N/m", 1.0, 1e12, false, false, "shear elastic constant (Table 2: 1e6)",
       [](const CaseConfig& c) { return c.material.ks; }},
      {"material.kn", "N/m", 1.0, 1e12, false, false, "normal elastic constant (default: ks)",
       [](const CaseConfig& c) { return c.material.kn; }},
      {"material.kr", "N", 0.1, 1e11, false, false, "rotational elastic constant (default: 2 r0 ks)",
       [](const CaseConfig& c) { return c.material.kr; }},
      {"material.cohesion", "N", 0.0, 1.27e8, false, false, "cohesion c (Table 2: 127)",
       [](const CaseConfig& c) { return c.material.c; }},
      {"material.friction", "", 0.0, 10.0, false, false, "friction coefficient mu (Table 2: 0.6)",
       [](const CaseConfig& c) { return c.material.mu; }},
      {"material.damping_normal", "", 0.0, 1.0, false, false, "normal damping factor hn (Table 2: 0.2)",
       [](const CaseConfig& c) { return c.material.hn; }},
      {"material.damping_shear", "", 0.0, 1.0, false, false, "shear damping factor hs (Table 2: 0.2)",
       [](const CaseConfig& c) { return c.material.hs; }},
      {"material.damping_rotation", "", 0.0, 1.0, false, false,
       "rotational damping factor hr (Table 2: 0.2)", [](const CaseConfig& c) { return c.material.hr; }},
      {"walls.friction", "", 0.0, 10.0, false, false, "wall friction coefficient (paper: that of the elements)",
       [](const CaseConfig& c) { return c.walls.mu; }},
      {"walls.stiffness_factor", "", 1e-6, 1e6, false, false,
       "wall contact stiffness / (kn, ks) (default: 1)",
       [](const CaseConfig& c) { return c.walls.stiffness_factor; }},
      {"loading.strain_rate", "1/s", 1e-9, 1e3, false, false, "wall-gap strain rate (Table 2: 1e-3)",
       [](const CaseConfig& c) { return c.loading.strain_rate; }},
      {"loading.final_strain", "", 0.0, 0.5, true, true, "strain at which the run ends (paper: 0.010)",
       [](const CaseConfig& c) { return c.loading.final_strain; }},
      {"loading.time_step", "s", 1e-10, 100.0, false, false,
       "time step (Table 2: 1e-4; also below the stability bound)",
       [](const CaseConfig& c) { return c.loading.dt; }},
  };
  return t;
}

std::string describe(const KeyRange& k) {
  std::ostringstream s;
  s << std::setprecision(6) << (k.lo_open ? "(" : "[") << k.lo << ", " << k.hi
    << (k.hi_open ? ")" : "]") << (*k.unit ? " " : "") << k.unit;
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
  // the name builds the default run folder runs/<name> and stands in every file's header
  if (!plain_file_name(c.name))
    e.push_back("name: must be a plain file name of 1 to 64 letters, digits, '.', '_', '+' or "
                "'-', not starting with '.' or '-' (got '" + printable(c.name) + "')");
  for (const KeyRange& k : key_ranges()) {
    const double x = k.get(c);
    const bool ok = (k.lo_open ? x > k.lo : x >= k.lo) && (k.hi_open ? x < k.hi : x <= k.hi);
    if (!ok) e.push_back(std::string(k.key) + ": must be in " + describe(k) + " (got " + fmt(x) + ")");
  }
  const double cells = static_cast<double>(c.sample.grid[0]) * c.sample.grid[1] * c.sample.grid[2];
  if (cells < 2) e.push_back("sample.grid: the sample must hold at least two elements");
  if (cells > 2e8) e.push_back("sample.grid: more than 1e8 elements (got " + fmt(cells / 2) + ")");
  if (e.empty()) {
    const double steps = c.loading.final_strain / (c.loading.strain_rate * c.loading.dt);
    if (!(steps >= 0.5)) e.push_back("loading.final_strain: reached in less than one time step");
    if (steps > 1e10) e.push_back("loading.time_step: more than 1e10 steps to final_strain (got " + fmt(steps) + ")");
  }
  if (c.output.snapshot_strains.size() + c.output.snapshot_broken.size() > 1000)
    e.push_back("output.snapshot_strains: more than 1000 snapshots with output.snapshot_broken");
  for (double s : c.output.snapshot_strains)
    if (!(s >= 0.0 && s <= c.loading.final_strain))
      e.push_back("output.snapshot_strains: " + fmt(s) + " is outside [0, final_strain]");
  for (double f : c.output.snapshot_broken)
    if (!(f > 0.0 && f <= 1.0)) e.push_back("output.snapshot_broken: " + fmt(f) + " is outside (0, 1]");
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

std::string case_to_toml(const CaseConfig& c) {
  std::ostringstream o;
  const Material& m = c.material;
  o << "name = \"" << c.name << "\"\n\n[sample]\n";  // a plain file name: no escapes

  o << "grid = [" << c.sample.grid[0] << ", " << c.sample.grid[1] << ", " << c.sample.grid[2] << "]\n";
  o << "radius = " << Shortest{m.r0} << "\nmass = " << Shortest{m.m0} << "\nweak_fraction = " << Shortest{c.sample.weak_fraction}
    << "\nweak_seed = " << c.sample.weak_seed << "\n\n[material]\n";
  o << "ks = " << Shortest{m.ks} << "\nkn = " << Shortest{m.kn} << "\nkr = " << Shortest{m.kr} << "\ncohesion = " << Shortest{m.c}
    << "\nfriction = " << Shortest{m.mu} << "\ndamping_normal = " << Shortest{m.hn} << "\ndamping_shear = " << Shortest{m.hs}
    << "\ndamping_rotation = " << Shortest{m.hr} << "\n\n[walls]\n";
  o << "friction = " << Shortest{c.walls.mu} << "\nstiffness_factor = " << Shortest{c.walls.stiffness_factor} << "\n\n[loading]\n";
  o << "strain_rate = " << Shortest{c.loading.strain_rate} << "\nfinal_strain = " << Shortest{c.loading.final_strain}
    << "\ntime_step = " << Shortest{c.loading.dt} << "\n\n[model]\n";
  o << "rotation_slip = \"" << to_string(c.model.rotation_slip) << "\"\nrotation_constraint = \""
    << to_string(c.model.rotation_constraint) << "\"\nstrain_definition = \""
    << to_string(c.model.strain_definition) << "\"\nstress_area = \"" << to_string(c.model.stress_area)
    << "\"\n\n[output]\nsample_every = " << c.output.sample_every
    << "\ncheckpoint_every = " << c.output.checkpoint_every << "\nsnapshot_strains = [";
  for (std::size_t k = 0; k < c.output.snapshot_strains.size(); ++k)
    o << (k ? ", " : "") << Shortest{c.output.snapshot_strains[k]};
  o << "]\nsnapshot_broken = [";
  for (std::size_t k = 0; k < c.output.snapshot_broken.size(); ++k)
    o << (k ? ", " : "") << Shortest{c.output.snapshot_broken[k]};
  o << "]\n";
  return o.str();
}

}  // namespace rockdem
