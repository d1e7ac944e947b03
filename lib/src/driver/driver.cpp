#include "rockdem/driver/driver.hpp"

#include <omp.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/io/output.hpp"
#include "rockdem/io/run_writer.hpp"

namespace rockdem {

namespace {

// the energy the sample holds and has lost, J: the left side of the ledger (verification/10)
double held_and_lost(const CurveRow& r) {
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

const char* to_string(RunStatus status) {
  return status == RunStatus::completed ? "completed" : status == RunStatus::interrupted ? "interrupted" : "failed";
}

bool creates_energy(const CurveRow& r) {
  return r.l.wall_work > 0.0 && held_and_lost(r) - r.l.wall_work > r.l.wall_work;
}

namespace {

// The case's snapshot targets: the strains and the fractions of bonds broken rising, the
// fractions of the peak stress falling (the largest first)
struct SnapshotTargets {
  std::vector<double> strains, broken, drop;
  explicit SnapshotTargets(const CaseConfig& cfg)
      : strains(cfg.output.snapshot_strains), broken(cfg.output.snapshot_broken), drop(cfg.output.snapshot_drop) {
    std::sort(strains.begin(), strains.end());
    std::sort(broken.begin(), broken.end());
    std::sort(drop.begin(), drop.end(), std::greater<>());
  }
  // Whether a snapshot is due after a step at `strain`: a strain or a fraction of the bonds
  // broken passed (each booked in d), or the stress fell below the next fraction of the peak
  // since the last snapshot (`dropped`, then cleared)
  bool due(double strain, DriverState& d, long bonds_initial, bool& dropped) const {
    bool snap = false;
    while (d.next_snap < strains.size() && strain >= strains[d.next_snap] - 1e-12) ++d.next_snap, snap = true;
    while (d.next_broken_snap < broken.size() &&
           static_cast<double>(d.broken) >= broken[d.next_broken_snap] * static_cast<double>(bonds_initial))
      ++d.next_broken_snap, snap = true;
    if (dropped) dropped = false, snap = true;
    return snap;
  }
};

// The run folder opened by the process that writes it (`out`); the others learn whether it was
// refused (bad input, exit 2) or failed (an I/O error), so that every process ends alike.
void open_run_folder(const CaseConfig& cfg, const RunOptions& opt, Stepper& st, const DriverState& d,
                     std::optional<RunWriter>& out) {
  enum Opened { opened = 0, refused = 1, failed_to_open = 2 };
  int opening = opened;
  std::exception_ptr failed;
  if (st.writes()) try {
      out.emplace(opt.out_dir, cfg, d, opt.resume);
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
}

// A line of progress on stderr after a step: in a log at every 5% of the steps and at each
// snapshot, on a terminal at most once a second (Progress)
class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;
  ProgressLine(const CaseConfig& cfg, const RunOptions& opt, long first_step, Clock::time_point start)
      : cfg_(cfg), mode_(opt.progress), first_step_(first_step), start_(start), last_(start) {}
  void after_step(long at, bool snap, const DriverState& d, const Reference& ref) {
    const long steps = cfg_.total_steps();
    const bool twentieth = at * 20 / steps != (at - 1) * 20 / steps;
    const bool due = mode_ == Progress::log ? twentieth || snap : mode_ == Progress::terminal && at % 500 == 0;
    const auto now = due ? Clock::now() : last_;
    if (!due || (mode_ != Progress::log && now - last_ <= std::chrono::seconds(1))) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double eta = el / static_cast<double>(at - first_step_) * static_cast<double>(steps - at);
    const CurveRow& r = d.rows.back();
    const double kpa = r.o.force_top / stress_area(ref, cfg_.model.stress_area) / 1e3;
    if (mode_ == Progress::terminal)
      std::fprintf(stderr, "\rstrain %.5f  stress %8.1f kPa  broken %6ld  eta %5.0f s   ", r.o.strain_wall_gap, kpa,
                   d.broken, eta);
    else
      std::fprintf(stderr,
                   "rockdem: %s step %ld of %ld (%3ld%%)  strain %.5f  stress %.1f kPa  broken %ld  "
                   "elapsed %.1f s  eta %.1f s%s\n",
                   cfg_.name.c_str(), at, steps, at * 100 / steps, r.o.strain_wall_gap, kpa, d.broken, el, eta,
                   snap ? ("  snapshot " + d.snaps.back().elements_file).c_str() : "");
  }
  void end() const {
    if (mode_ == Progress::terminal) std::fprintf(stderr, "\n");
  }

 private:
  const CaseConfig& cfg_;
  Progress mode_;
  long first_step_;
  Clock::time_point start_, last_;
};

RunResult non_finite_result(const NonFinite& f, long at, const CaseConfig& cfg) {
  std::ostringstream m;
  m << describe(f) << " (t = " << format_double(static_cast<double>(at) * cfg.loading.dt) << " s)";
  return {RunStatus::failed_non_finite, m.str()};
}

RunResult energy_result(const CurveRow& r, long at) {
  std::ostringstream m;
  m << "energy balance violated at step " << at << " (strain " << format_double(r.o.strain_wall_gap)
    << "): kinetic + elastic + dissipated = " << format_double(held_and_lost(r)) << " J against wall work "
    << format_double(r.l.wall_work) << " J; the model is creating energy (model.rotation_slip or loading.time_step)";
  return {RunStatus::failed_energy, m.str()};
}

// After a non-finite value: the last good state, the latest checkpoint or the start when there
// is none yet, written as a snapshot and named in the result's message
void write_last_good_state(const CaseConfig& cfg, const RunOptions& opt, RunWriter& out, DriverState& d,
                           RunResult& result) {
  Simulation good = opt.initial_state ? opt.initial_state() : make_simulation(cfg);
  DriverState gd;
  gd.break_step.assign(good.pairs.bonds_initial, -1);
  if (std::ifstream(out.checkpoint_path()).good()) read_checkpoint(out.checkpoint_path(), good, gd);
  gd.snaps = d.snaps;
  out.snapshot(good, gd);
  d.snaps = gd.snaps;
  result.message += "; last good state (step " + std::to_string(good.step) + ") written as snapshot " +
                    d.snaps.back().elements_file;
}

}  // namespace

// The driver loop: steps, and when to record a row, a snapshot, a checkpoint or a line of
// progress; the files themselves are the RunWriter's, on the process that writes. A write that
// fails there stops every process at the end of the step (the processes agree on it with the
// step's other flags), and the error is thrown where it happened.
RunResult drive_run(const CaseConfig& cfg, const RunOptions& opt, Stepper& st, DriverState& d) {
  omp_set_num_threads(std::max(1, opt.threads));
  const StopSignals signals;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result;
  const long steps = cfg.total_steps();
  const SnapshotTargets targets(cfg);
  const long bonds_initial = static_cast<long>(d.break_step.size());
  if (opt.resume && opt.stop_at_step >= 0 && opt.stop_at_step <= st.step())
    throw RunRefused("--stop-at-step " + std::to_string(opt.stop_at_step) +
                     " is not after the checkpoint's step " + std::to_string(st.step()));
  std::optional<RunWriter> out;
  open_run_folder(cfg, opt, st, d, out);
  std::exception_ptr failed;  // a write that failed on this process
  const auto write = [&](auto&& what) {
    if (out && !failed) try {
        what();
      } catch (...) {
        failed = std::current_exception();
      }
  };
  const long resumed_at = opt.resume ? st.step() : -1;
  bool stop_asked = false;  // by on_row
  bool dropped = false;  // the last row's stress fell below the next fraction of the peak
  auto record = [&]() {
    d.rows.push_back(st.row());
    const double stress = d.rows.back().o.force_top / stress_area(st.reference(), cfg.model.stress_area);
    d.peak_stress = std::max(d.peak_stress, stress);
    while (d.next_drop_snap < targets.drop.size() && stress < targets.drop[d.next_drop_snap] * d.peak_stress)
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
    ProgressLine progress(cfg, opt, st.step(), t0);
    bool stop_next = false;  // asked for at the end of the last step
    while (st.step() < steps) {
      const StepOutcome step = st.advance(failed ? StepOutcome::write_failed : stop_next ? StepOutcome::stop_asked : 0);
      if (step.request == StepOutcome::write_failed) break;
      const long at = st.step();
      if (step.non_finite.found) {
        result = non_finite_result(step.non_finite, at, cfg);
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
          result = energy_result(d.rows.back(), at);
          snapshot();
          break;
        }
      }
      const bool snap = targets.due(st.nominal_strain(), d, bonds_initial, dropped);
      if (snap) snapshot();
      if (step.request == StepOutcome::stop_asked || stop_asked || at == opt.stop_at_step) {
        result = {RunStatus::interrupted, "interrupted at step " + std::to_string(at) +
                                              "; continue with: rockdem run --resume " + opt.out_dir};
        break;
      }
      write([&] { out->check_written(); });
      if (at % cfg.output.checkpoint_every == 0 && at < steps) {
        const Simulation& whole = st.whole();
        write([&] { out->checkpoint(whole, d); });
      }
      stop_next = g_stop != 0;
      if (out) progress.after_step(at, snap, d, st.reference());
    }
    if (out) progress.end();
    if (!st.agree(failed != nullptr) && result.status == RunStatus::interrupted) {
      const Simulation& whole = st.whole();
      write([&] { out->checkpoint(whole, d); });
    }
    const Simulation& last = st.whole();
    write([&] {
      out->commit_csvs();
      if (result.status == RunStatus::failed_non_finite) write_last_good_state(cfg, opt, *out, d, result);
      out->summary(last, d, result, opt,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (result.status == RunStatus::completed) std::remove(out->checkpoint_path().c_str());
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
                                            std::to_string(at) + ": rockdem run --resume " + opt.out_dir
                                      : "; no checkpoint was written yet: run the case again"));
  }
  return result;
}

}  // namespace rockdem
