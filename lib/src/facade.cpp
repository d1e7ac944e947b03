#include "rockdem/rockdem.hpp"

#include <omp.h>

#include <optional>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/io/resources.hpp"
#include "rockdem/driver/run.hpp"
#include "rockdem/io/run_folder.hpp"
#include "rockdem/model/simulation.hpp"
#include "rockdem/model/stability.hpp"

namespace rockdem {

CaseConfig read_case(const std::string& path, const std::vector<std::string>& overrides) {
  return read_case_file(path, overrides);
}

std::string case_text(const CaseConfig& c) { return case_to_toml(c); }

double time_step_bound(const CaseConfig& c) { return stable_time_step(c); }

namespace {
void check_runnable(const CaseConfig& c, bool allow_unstable) {
  if (const std::string m = memory_refusal(c); !m.empty()) throw CaseError("sample.grid: " + m);
  if (const std::string m = time_step_refusal(c, stable_time_step(c)); !m.empty() && !allow_unstable)
    throw CaseError(m);
}
void check_threads(int threads) {
  if (threads < 1 || threads > 1024) throw std::invalid_argument("threads: must be in 1..1024");
}
}  // namespace

SimulationHandle::SimulationHandle(const CaseConfig& c, int threads, bool allow_unstable) : threads_(threads) {
  check_threads(threads);
  check_runnable(c, allow_unstable);
  s_ = std::make_unique<Simulation>(make_simulation(c));
}
SimulationHandle::~SimulationHandle() = default;
SimulationHandle::SimulationHandle(SimulationHandle&&) noexcept = default;
SimulationHandle& SimulationHandle::operator=(SimulationHandle&&) noexcept = default;

void SimulationHandle::advance(long steps) {
  omp_set_num_threads(threads_);
  for (long k = 0; k < steps; ++k) {
    rockdem::advance(*s_);
    if (s_->non_finite.found) throw std::runtime_error(describe(s_->non_finite));
  }
}

Reading SimulationHandle::observe() const {
  const Observation o = rockdem::observe(*s_);
  const Ledger l = ledger(*s_);
  const CaseConfig& c = s_->cfg;
  Reading r;
  r.step = s_->step;
  r.time_s = s_->time();
  r.strain = c.model.strain_definition == StrainDefinition::wall_gap ? o.strain_wall_gap : o.strain_end_layers;
  r.stress_pa = o.force_top / stress_area(s_->ref, c.model.stress_area);
  r.force_top_n = o.force_top;
  r.force_bottom_n = o.force_bottom;
  r.intact_bonds = o.intact_bonds;
  r.contacts = o.contacts;
  r.kinetic_j = o.kinetic_translation + o.kinetic_rotation;
  r.elastic_j = o.elastic_stored;
  r.wall_work_j = l.wall_work;
  return r;
}

long SimulationHandle::step() const { return s_->step; }
std::size_t SimulationHandle::elements() const { return s_->el.size(); }
const double* SimulationHandle::positions() const { return s_->el.u.empty() ? nullptr : s_->el.u.data()->data(); }
const Simulation& SimulationHandle::internals() const { return *s_; }

void SimulationHandle::save(const std::string& path) const {
  DriverState d;
  d.break_step.assign(s_->pairs.bonds_initial, -1);
  write_checkpoint(path, *s_, d);
}

SimulationHandle SimulationHandle::load(const std::string& path, const CaseConfig& c, int threads) {
  SimulationHandle h(c, threads, true);
  DriverState d;
  d.break_step.assign(h.s_->pairs.bonds_initial, -1);
  read_checkpoint(path, *h.s_, d);
  return h;
}

RunSummary run_into_folder(const CaseConfig& c, const std::string& out_dir, int threads, bool force) {
  check_threads(threads);
  check_runnable(c, false);
  std::optional<FolderLock> lock;
  if (const std::string why = take_run_folder(out_dir, force, false, lock); !why.empty()) throw FolderRefused(why);
  RunOptions opt;
  opt.out_dir = out_dir;
  opt.threads = threads;
  const RunResult r = run_case(c, opt);
  RunSummary s;
  s.status = to_string(r.status);
  s.message = r.message;
  s.steps = r.steps;
  s.bonds_initial = r.bonds_initial;
  s.bonds_broken = r.bonds_broken;
  s.youngs_modulus_pa = r.youngs_modulus;
  s.peak_stress_pa = r.peak_stress;
  s.strain_at_peak = r.strain_at_peak;
  s.strain_at_drop = r.strain_at_drop;
  s.wall_seconds = r.wall_seconds;
  return s;
}

}  // namespace rockdem
