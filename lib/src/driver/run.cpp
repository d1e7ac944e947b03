#include "rockdem/driver/run.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/model/simulation.hpp"

namespace rockdem {

namespace {

// One process's run: the whole state, stepped by advance()
class SerialStepper final : public Stepper {
 public:
  explicit SerialStepper(Simulation& s) : s_(s) {}
  bool writes() const override { return true; }
  long step() const override { return s_.step; }
  double nominal_strain() const override { return s_.nominal_strain(); }
  const Reference& reference() const override { return s_.ref; }
  StepOutcome advance(int request) override {
    rockdem::advance(s_);
    return {s_.non_finite, static_cast<long>(s_.breaks.size()), request};
  }
  CurveRow row() override {
    const Observed now = observe(s_, observed_elements(s_, s_.ref, nullptr), one_process());
    return {s_.step, now.o, now.l};
  }
  std::vector<BreakRecord> breaks(Strains& at) override {
    at = strains(s_);
    std::vector<BreakRecord> out;
    for (const BreakEvent& b : s_.breaks) out.push_back({b, 0.5 * (s_.el.u_prev[b.i] + s_.el.u_prev[b.j])});
    return out;
  }
  const Simulation& whole() override { return s_; }
  int agree(int value) override { return value; }

 private:
  Simulation& s_;
};

}  // namespace

namespace {
void make_run_folder(const std::string& dir) {  // as the command line makes it
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the run folder (" + ec.message() + ")");
}
}  // namespace

RunResult run_simulation(Simulation& s, const std::vector<long>& break_step, const RunOptions& opt) {
  if (break_step.size() != s.pairs.bonds_initial)
    throw std::invalid_argument("run_simulation: one break step per initial bond");
  make_run_folder(opt.out_dir);
  DriverState d;
  d.break_step = break_step;
  for (const long b : break_step)
    if (b >= 0) ++d.broken, d.first_break = d.first_break < 0 ? b : std::min(d.first_break, b);
  // the snapshots already passed are not taken again
  std::vector<double> strains = s.cfg.output.snapshot_strains, broken = s.cfg.output.snapshot_broken;
  std::sort(strains.begin(), strains.end());
  std::sort(broken.begin(), broken.end());
  if (s.step > 0) {
    while (d.next_snap < strains.size() && s.nominal_strain() >= strains[d.next_snap] - 1e-12) ++d.next_snap;
    while (d.next_broken_snap < broken.size() &&
           static_cast<double>(d.broken) >= broken[d.next_broken_snap] * static_cast<double>(break_step.size()))
      ++d.next_broken_snap;
  }
  RunOptions o = opt;
  o.resume = false;
  if (!o.initial_state) o.initial_state = [start = s]() { return start; };
  SerialStepper stepper(s);
  return drive_run(s.cfg, o, stepper, d);
}

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
  if (!opt.resume) make_run_folder(opt.out_dir);
  Simulation s = make_simulation(cfg);
  DriverState d;
  d.break_step.assign(s.pairs.bonds_initial, -1);
  if (opt.resume) read_checkpoint(opt.out_dir + "/checkpoint.bin", s, d);
  SerialStepper stepper(s);
  return drive_run(cfg, opt, stepper, d);
}

}  // namespace rockdem
