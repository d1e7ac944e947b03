// case_file.hpp: reading, validating and writing case files (TOML).
//
// Every key is known: a typo is an error with a "did you mean" suggestion, as is a wrong
// type, a missing required value or an unphysical one. Messages name the file, the line
// and the key ("case.toml:12: material.ks: must be > 0 (got -1)").
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "rockdem/kernel/case_config.hpp"

namespace rockdem {

struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parse TOML text; `origin` names the file in messages. `overrides` are "section.key=value"
// (value in TOML syntax, e.g. model.rotation_slip="unbonded_only" or material.cohesion=100),
// applied before validation, so they are checked like the file (the command line's --set).
// Throws CaseError.
CaseConfig parse_case(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides = {});
// A regular file of at most 1 MiB; a directory, FIFO or device is refused before reading.
CaseConfig read_case_file(const std::string& path, const std::vector<std::string>& overrides = {});

// Where a key's value comes from, for messages about it: "--set KEY" when an override sets
// it, else "FILE:LINE", or FILE when the key is left at its default.
std::string where_key(const std::string& path, const std::vector<std::string>& overrides,
                      const std::string& key);

// The documented range of every real number of a case: dimensional values within 1e-6 to
// 1e6 times the paper's Table 2 value, so that no derived quantity (damping coefficients,
// the stability bound, the step count) overflows or loses its precision. `rockdem check
// --keys` prints them.
struct KeyRange {
  const char* key;
  const char* unit;             // SI; "" for dimensionless
  double lo, hi;
  bool lo_open, hi_open;        // whether the bound itself is excluded
  const char* meaning;
  double (*get)(const CaseConfig&);
};
const std::vector<KeyRange>& key_ranges();

// The keys whose value is one of a list of words: the readings of the paper's ambiguities.
// The choices are in the order of the enum they set; the first is the default.
struct ChoiceKey {
  const char* key;
  std::vector<const char*> choices;
  const char* meaning;
};
const std::vector<ChoiceKey>& choice_keys();
std::string describe(const KeyRange& k);  // "[lo, hi] unit"

// Problems of a config, each as "key: reason". Empty when valid. Does not check the
// time step against the stability bound (see stability.hpp).
std::vector<std::string> validation_errors(const CaseConfig& cfg);

// TOML text that parses back to the same config.
std::string case_to_toml(const CaseConfig& cfg);

}  // namespace rockdem
