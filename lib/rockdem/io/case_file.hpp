// case_file.hpp: reading, validating and writing case files (TOML).
//
// Every key is known: a typo is an error with a "did you mean" suggestion, as is a wrong
// type, a missing required value or an unphysical one. Messages name the file, the line
// and the key ("case.toml:12: material.ks: must be > 0 (got -1)").
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "rockdem/model/case_config.hpp"

namespace rockdem {

struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parse TOML text; `origin` names the file in messages. `overrides` are "section.key=value"
// (value in TOML syntax, e.g. material.cohesion=100; a word key's value may be a bare word,
// model.rotation_slip=unbonded_only), applied before validation, so they are checked like the
// file (the command line's --set); an unknown key is blamed on its override.
// Throws CaseError.
CaseConfig parse_case(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides = {});
// A regular file of at most 1 MiB; a directory, FIFO or device is refused before reading.
CaseConfig read_case_file(const std::string& path, const std::vector<std::string>& overrides = {});

// Where a key's value comes from, for messages about it: "--set KEY" when an override sets
// it, else "FILE:LINE", or FILE when the key is left at its default.
std::string where_key(const std::string& path, const std::vector<std::string>& overrides,
                      const std::string& key);

// The keys of a case file, one row each: the schema, the reader, the validation, the writer
// (case_to_toml), --set and `rockdem check --keys` all work from this table, so a key is
// declared once. Dimensional ranges are 1e-6 to 1e6 times the paper's Table 2 value, so
// that no derived quantity (damping coefficients, the stability bound, the step count)
// overflows or loses its precision.
enum class KeyType {
  name,     // a plain file name (the default run folder runs/<name>)
  grid,     // three integers
  real,     // a number
  integer,  // a whole number
  reals,    // an array of numbers, each within the range
  word,     // one of a list of words: the readings of the paper's ambiguities
};
// Where a key's value lives in a CaseConfig.
using KeyField = std::variant<std::string*, std::array<int, 3>*, double*, int*, long*,
                              std::uint64_t*, std::vector<double>*, RotationSlip*,
                              RotationConstraint*, StrainDefinition*, StressArea*, SampleShape*, LabTest*>;
struct CaseKey {
  const char* key;             // "section.name", or "name" at the top
  KeyType type;
  const char* unit;            // SI; "" for dimensionless
  bool required;
  double lo, hi;               // range of the number (of each number of a grid or list)
  bool lo_open, hi_open;       // whether the bound itself is excluded
  std::vector<const char*> words;  // a word key's values in the order of its enum, default first
  const char* meaning;
  KeyField (*field)(CaseConfig&);
  // the default of an optional key that follows from keys before it (kn = ks); nullptr:
  // the default of CaseConfig
  double (*derived)(const CaseConfig&) = nullptr;
  const char* derived_text = "";  // that default as --keys shows it
  // whether the key belongs to a config (a key of one sample shape); nullptr: always. Where
  // it does not, it must be absent from the file and is neither validated nor written.
  bool (*applies)(const CaseConfig&) = nullptr;
  const char* applies_text = "";  // when it applies, for messages: sample.shape = "cylinder"
};
const std::vector<CaseKey>& case_keys();
const CaseKey* find_case_key(const std::string& key);  // nullptr when unknown
std::string describe(const CaseKey& k);                // "[lo, hi] unit", "1..100000"
std::string default_text(const CaseKey& k);            // "0.0", "= ks", "required"
// The value of a real or integer key as a double.
double number_of(const CaseKey& k, const CaseConfig& cfg);
// Sets a real or integer key (the verification cases build their configs from the case
// keys this way). Throws CaseError for an unknown key or one of another type; the value is
// not validated (a study may use what a case file may not, e.g. fixed walls).
void set_number(CaseConfig& cfg, const std::string& key, double value);

// " (did you mean 'x'?)" for the choice closest to `word` (at most two edits), else "".
std::string suggestion(const std::string& word, const std::vector<std::string>& choices);

// Problems of a config, each as "key: reason". Empty when valid. Does not check the
// time step against the stability bound (see stability.hpp).
std::vector<std::string> validation_errors(const CaseConfig& cfg);

// TOML text that parses back to the same config.
std::string case_to_toml(const CaseConfig& cfg);

}  // namespace rockdem
