#include "rockdem/io/run.hpp"

#include <omp.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/io/output.hpp"
#include "rockdem/io/run_writer.hpp"
#include "rockdem/io/stepper.hpp"
#include "rockdem/kernel/simulation.hpp"

namespace rockdem {

namespace {

using Row = CurveRow;

// the energy the sample holds and has lost, J: the left side of the ledger (verification/10)
double held_and_lost(const Row& r) {
  return r.o.kinetic_translation + r.o.kinetic_rotation + r.o.elastic_stored + r.l.viscous +
         r.l.friction + r.l.released;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// Installs the handlers for the life of a run and puts the previous ones back.
struct StopSignals {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  StopSignals() : old_int(std::signal(SIGINT, on_stop_signal)), old_term(std::signal(SIGTERM, on_stop_signal)) { g_stop = 0; }
  ~StopSignals() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
};


}  // namespace

bool creates_energy(const CurveRow& r) {
  return r.l.wall_work > 0.0 && held_and_lost(r) - r.l.wall_work > r.l.wall_work;
}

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

// The driver loop: steps, and when to record a row, a snapshot, a checkpoint or a line of
// progress; the files themselves are the RunWriter's, on the process that writes. A write that
// fails there stops every process at the end of the step (the processes agree on it with the
// step's other flags), and the error is thrown where it happened.
RunResult drive_run(const CaseConfig& cfg, const RunOptions& opt, Stepper& st, DriverState& d) {
  omp_set_num_threads(std::max(1, opt.threads));
  const StopSignals signals;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result;
  const std::string& dir = opt.out_dir;
  const long steps = cfg.total_steps();
  std::vector<double> targets = cfg.output.snapshot_strains;
  std::sort(targets.begin(), targets.end());
  std::vector<double> broken_targets = cfg.output.snapshot_broken;
  std::sort(broken_targets.begin(), broken_targets.end());
  std::vector<double> drop_targets = cfg.output.snapshot_drop;  // falling: the largest first
  std::sort(drop_targets.begin(), drop_targets.end(), std::greater<>());
  const std::string checkpoint = dir + "/checkpoint.bin";
  const long bonds_initial = static_cast<long>(d.break_step.size());
  if (opt.resume && opt.stop_at_step >= 0 && opt.stop_at_step <= st.step())
    throw RunRefused("--stop-at-step " + std::to_string(opt.stop_at_step) +
                     " is not after the checkpoint's step " + std::to_string(st.step()));
  std::optional<RunWriter> out;
  std::exception_ptr failed;  // a write that failed on this process
  const auto write = [&](auto&& what) {
    if (out && !failed) try {
        what();
      } catch (...) {
        failed = std::current_exception();
      }
  };
  // the folder opened by the process that writes it; the others learn whether it was refused
  // (bad input, exit 2) or failed (an I/O error), so that every process ends alike
  enum Opened { opened = 0, refused = 1, failed_to_open = 2 };
  int opening = opened;
  if (st.writes()) try {
      out.emplace(dir, cfg, d, opt.resume);
    } catch (const RunRefused&) {
      failed = std::current_exception(), opening = refused;
    } catch (const CheckpointError&) {
      failed = std::current_exception(), opening = refused;
    } catch (...) {
      failed = std::current_exception(), opening = failed_to_open;
    }
  if (const int agreed = st.agree(opening)) {
    if (failed) std::rethrow_exception(failed);
    if (agreed == refused) throw RunRefused("the run folder was refused by the process that writes it");
    throw std::runtime_error("the process that writes the run folder could not open it");
  }
  const long resumed_at = opt.resume ? st.step() : -1;
  bool stop_asked = false;  // by on_row
  bool dropped = false;  // the last row's stress fell below the next fraction of the peak
  auto record = [&]() {
    d.rows.push_back(st.row());
    const double stress = d.rows.back().o.force_top / stress_area(st.reference(), cfg.model.stress_area);
    d.peak_stress = std::max(d.peak_stress, stress);
    while (d.next_drop_snap < drop_targets.size() && stress < drop_targets[d.next_drop_snap] * d.peak_stress)
      ++d.next_drop_snap, dropped = true;
    write([&] { out->row(st.reference(), d.rows.back()); });
    if (opt.on_row && !opt.on_row(st.whole(), d.rows.back())) stop_asked = true;
  };
  auto snapshot = [&]() {
    const Simulation& whole = st.whole();
    write([&] { out->snapshot(whole, d); });
  };
  // On an I/O error the CSVs' temporaries stay as they are when there is a checkpoint: with
  // it they let a resume continue the run. Without one they are removed.
  try {
    if (!opt.resume) record();
    auto last_print = t0;
    const long first_step = st.step();
    bool stop_next = false;  // asked for at the end of the last step
    while (st.step() < steps) {
      const StepOutcome step = st.advance(failed ? StepOutcome::write_failed : stop_next ? StepOutcome::stop_asked : 0);
      if (step.request == StepOutcome::write_failed) break;
      const long at = st.step();
      if (step.non_finite.found) {
        std::ostringstream m;
        m << describe(step.non_finite) << " (t = "
          << format_double(static_cast<double>(at) * cfg.loading.dt) << " s)";
        result = {RunStatus::failed_non_finite, m.str()};
        break;
      }
      if (step.breaks > 0) {
        Strains strains{};
        const std::vector<BreakRecord> events = st.breaks(strains);
        if (out) write([&] { out->breaks(events, strains, d); });
        else d.broken += step.breaks;
      }
      if (at % cfg.output.sample_every == 0 || at == steps) {
        record();
        if (opt.energy_watchdog && creates_energy(d.rows.back())) {
          const Row& r = d.rows.back();
          std::ostringstream m;
          m << "energy balance violated at step " << at << " (strain "
            << format_double(r.o.strain_wall_gap) << "): kinetic + elastic + dissipated = "
            << format_double(held_and_lost(r)) << " J against wall work "
            << format_double(r.l.wall_work)
            << " J; the model is creating energy (model.rotation_slip or loading.time_step)";
          result = {RunStatus::failed_energy, m.str()};
          snapshot();
          break;
        }
      }
      bool snap = false;
      while (d.next_snap < targets.size() && st.nominal_strain() >= targets[d.next_snap] - 1e-12)
        ++d.next_snap, snap = true;
      while (d.next_broken_snap < broken_targets.size() &&
             static_cast<double>(d.broken) >=
                 broken_targets[d.next_broken_snap] * static_cast<double>(bonds_initial))
        ++d.next_broken_snap, snap = true;
      if (dropped) dropped = false, snap = true;
      if (snap) snapshot();
      if (step.request == StepOutcome::stop_asked || stop_asked || at == opt.stop_at_step) {
        result = {RunStatus::interrupted, "interrupted at step " + std::to_string(at) +
                                              "; continue with: rockdem run --resume " + dir};
        break;
      }
      write([&] { out->check_written(); });
      if (at % cfg.output.checkpoint_every == 0 && at < steps) {
        const Simulation& whole = st.whole();
        write([&] { out->checkpoint(whole, d); });
      }
      stop_next = g_stop != 0;
      // a line of progress: in a log at every 5% of the steps and at each snapshot, on a
      // terminal at most once a second
      const bool twentieth = at * 20 / steps != (at - 1) * 20 / steps;
      const bool due = out && (opt.progress == Progress::log ? twentieth || snap
                                                             : opt.progress == Progress::terminal && at % 500 == 0);
      const auto now = due ? std::chrono::steady_clock::now() : last_print;
      if (due && (opt.progress == Progress::log || now - last_print > std::chrono::seconds(1))) {
        last_print = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double eta = el / static_cast<double>(at - first_step) * static_cast<double>(steps - at);
        const Row& r = d.rows.back();
        const double kpa = r.o.force_top / stress_area(st.reference(), cfg.model.stress_area) / 1e3;
        if (opt.progress == Progress::terminal)
          std::fprintf(stderr, "\rstrain %.5f  stress %8.1f kPa  broken %6ld  eta %5.0f s   ",
                       r.o.strain_wall_gap, kpa, d.broken, eta);
        else
          std::fprintf(stderr,
                       "rockdem: %s step %ld of %ld (%3ld%%)  strain %.5f  stress %.1f kPa  broken %ld  "
                       "elapsed %.1f s  eta %.1f s%s\n",
                       cfg.name.c_str(), at, steps, at * 100 / steps, r.o.strain_wall_gap, kpa,
                       d.broken, el, eta,
                       snap ? ("  snapshot " + d.snaps.back().elements_file).c_str() : "");
      }
    }
    if (out && opt.progress == Progress::terminal) std::fprintf(stderr, "\n");
    if (!st.agree(failed != nullptr) && result.status == RunStatus::interrupted) {
      const Simulation& whole = st.whole();
      write([&] { out->checkpoint(whole, d); });
    }
    const Simulation& last = st.whole();
    write([&] {
      out->commit_csvs();
      if (result.status == RunStatus::failed_non_finite) {
        // the last good state: the latest checkpoint, or the start when there is none yet
        Simulation good = opt.initial_state ? opt.initial_state() : make_simulation(cfg);
        DriverState gd;
        gd.break_step.assign(good.pairs.bonds_initial, -1);
        if (std::ifstream(checkpoint).good()) read_checkpoint(checkpoint, good, gd);
        gd.snaps = d.snaps;
        out->snapshot(good, gd);
        d.snaps = gd.snaps;
        result.message += "; last good state (step " + std::to_string(good.step) + ") written as snapshot " +
                          d.snaps.back().elements_file;
      }
      out->summary(last, d, result, opt,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (result.status == RunStatus::completed) std::remove(checkpoint.c_str());
    });
    if (st.agree(failed != nullptr)) {
      if (failed) std::rethrow_exception(failed);
      throw std::runtime_error("the process that writes the run folder stopped the run");
    }
  } catch (const std::exception& e) {
    if (!out) throw;
    const long at = out->checkpoint_step() >= 0 ? out->checkpoint_step() : resumed_at;
    if (at >= 0) out->keep_partial();  // else the temporaries go: nothing could resume from them
    throw std::runtime_error(std::string(e.what()) +
                             (at >= 0 ? "; the run can continue from its checkpoint at step " +
                                            std::to_string(at) + ": rockdem run --resume " + dir
                                      : "; no checkpoint was written yet: run the case again"));
  }
  return result;
}

}  // namespace rockdem
