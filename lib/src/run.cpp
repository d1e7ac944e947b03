#include "rockdem/run.hpp"

#include <omp.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "rockdem/case_file.hpp"
#include "rockdem/checkpoint.hpp"
#include "rockdem/curve_analysis.hpp"
#include "rockdem/output.hpp"
#include "rockdem/simulation.hpp"
#include "rockdem/stability.hpp"
#include "rockdem/version.hpp"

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

double area_of(const Simulation& s, StressArea a) {
  return a == StressArea::envelope ? s.ref.area_envelope : s.ref.area_centres;
}

void csv_header(std::ostream& o, const CaseConfig& cfg) {
  o << "# " << provenance_line(cfg) << "\n"
    << "step,time_s,strain_wall_gap,strain_end_layers,stress_top_envelope_pa,"
       "stress_bottom_envelope_pa,stress_top_centres_pa,stress_bottom_centres_pa,intact_bonds,"
       "contacts,kinetic_translation_j,kinetic_rotation_j,elastic_stored_j,wall_work_j,"
       "viscous_dissipated_j,friction_dissipated_j,break_released_j,max_rotation_deg\n";
}

void csv_row(std::ostream& o, const Simulation& s, const Row& r) {
  const auto& ob = r.o;
  const double ae = s.ref.area_envelope, ac = s.ref.area_centres;
  const double t = static_cast<double>(r.step) * s.cfg.loading.dt;
  o << r.step << ',' << format_double(t) << ',' << format_double(ob.strain_wall_gap) << ','
    << format_double(ob.strain_end_layers) << ',' << format_double(ob.force_top / ae) << ','
    << format_double(ob.force_bottom / ae) << ',' << format_double(ob.force_top / ac) << ','
    << format_double(ob.force_bottom / ac) << ',' << ob.intact_bonds << ',' << ob.contacts << ','
    << format_double(ob.kinetic_translation) << ',' << format_double(ob.kinetic_rotation) << ','
    << format_double(ob.elastic_stored) << ',' << format_double(r.l.wall_work) << ','
    << format_double(r.l.viscous) << ',' << format_double(r.l.friction) << ','
    << format_double(r.l.released) << ',' << format_double(ob.max_rotation_deg) << '\n';
}

std::string json_number(double x) { return std::isfinite(x) ? format_double(x) : "null"; }

std::string json_string(const std::string& s) {  // quoted, with JSON's escapes
  std::string out = "\"";
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') out += std::string("\\") + ch;
    else if (u < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(u));
      out += esc;
    } else out += ch;
  }
  return out + "\"";
}

struct Headline {
  CurveFeatures f;
  double max_rotation_deg = 0.0, first_break_strain = -1.0;
};

Headline headline(const std::vector<Row>& rows, const Simulation& s, StrainDefinition sd,
                  StressArea sa, long first_break_step) {
  std::vector<double> strain, stress;
  const double area = area_of(s, sa);
  for (const Row& r : rows) {
    strain.push_back(sd == StrainDefinition::wall_gap ? r.o.strain_wall_gap : r.o.strain_end_layers);
    stress.push_back(r.o.force_top / area);
  }
  Headline h;
  h.f = analyse_curve(strain, stress);
  const double until = h.f.strain_at_drop >= 0.0 ? h.f.strain_at_drop : strain.back();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (strain[k] <= until) h.max_rotation_deg = std::max(h.max_rotation_deg, rows[k].o.max_rotation_deg);
    if (first_break_step >= 0 && h.first_break_strain < 0.0 && rows[k].step >= first_break_step)
      h.first_break_strain = strain[k];
  }
  return h;
}

}  // namespace

bool creates_energy(const CurveRow& r) {
  return r.l.wall_work > 0.0 && held_and_lost(r) - r.l.wall_work > r.l.wall_work;
}

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
  omp_set_num_threads(std::max(1, opt.threads));
  const StopSignals signals;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result;
  const std::string& dir = opt.out_dir;
  const std::string checkpoint = dir + "/checkpoint.bin";
  Simulation s = make_simulation(cfg);
  const long steps = cfg.total_steps();
  DriverState d;
  std::vector<double> targets = cfg.output.snapshot_strains;
  std::sort(targets.begin(), targets.end());
  std::vector<double> broken_targets = cfg.output.snapshot_broken;
  std::sort(broken_targets.begin(), broken_targets.end());

  std::unique_ptr<AtomicFile> curve, breaks;
  if (opt.resume) {
    read_checkpoint(checkpoint, s, d);
    curve = std::make_unique<AtomicFile>(dir + "/stress_strain.csv", d.curve_bytes);
    breaks = std::make_unique<AtomicFile>(dir + "/breaks.csv", d.breaks_bytes);
  } else {
    AtomicFile f(dir + "/case.toml");
    f.stream() << "# as run by " << provenance_line(cfg) << "\n" << case_to_toml(cfg);
    f.commit();
    d.break_step.assign(s.pairs.bonds_initial, -1);
    curve = std::make_unique<AtomicFile>(dir + "/stress_strain.csv");
    breaks = std::make_unique<AtomicFile>(dir + "/breaks.csv");
    csv_header(curve->stream(), cfg);
    breaks->stream() << "# " << provenance_line(cfg) << "\n"
                     << "step,time_s,strain_wall_gap,strain_end_layers,i,j,x,y,z,fn_n,fs_n,cohesion_n\n";
  }
  std::vector<Row>& rows = d.rows;
  auto record = [&]() {
    rows.push_back({s.step, observe(s), s.ledger});
    csv_row(curve->stream(), s, rows.back());
  };
  auto save = [&]() {
    curve->stream().flush();
    breaks->stream().flush();
    d.curve_bytes = static_cast<std::uint64_t>(curve->stream().tellp());
    d.breaks_bytes = static_cast<std::uint64_t>(breaks->stream().tellp());
    write_checkpoint(checkpoint, s, d);
  };
  if (!opt.resume) record();
  auto last_print = t0;
  const long first_step = s.step;
  while (s.step < steps) {
    advance(s);
    if (s.non_finite.found) {
      std::ostringstream m;
      m << "non-finite " << s.non_finite.quantity << " of element " << s.non_finite.element
        << " at step " << s.non_finite.step << " (t = " << format_double(s.time()) << " s)";
      result = {RunStatus::failed_non_finite, m.str()};
      break;
    }
    if (!s.breaks.empty()) {
      const Strains o = strains(s);  // strains of this step for the events
      for (const BreakEvent& b : s.breaks) {
        d.break_step[b.pair] = b.step;
        if (d.first_break < 0) d.first_break = b.step;
        ++d.broken;
        const Vec3 mid = 0.5 * (s.el.u_prev[b.i] + s.el.u_prev[b.j]);
        breaks->stream() << b.step << ',' << format_double(b.step * cfg.loading.dt) << ','
                         << format_double(o.wall_gap) << ','
                         << format_double(o.end_layers) << ',' << b.i << ',' << b.j << ','
                         << format_double(mid.x()) << ',' << format_double(mid.y()) << ','
                         << format_double(mid.z()) << ',' << format_double(b.fn) << ','
                         << format_double(b.fs) << ',' << format_double(b.cohesion) << '\n';
      }
    }
    if (s.step % cfg.output.sample_every == 0 || s.step == steps) {
      record();
      if (opt.energy_watchdog && creates_energy(rows.back())) {
        const Row& r = rows.back();
        const Observation& o = r.o;
        std::ostringstream m;
        m << "energy balance violated at step " << s.step << " (strain "
          << format_double(o.strain_wall_gap) << "): kinetic + elastic + dissipated = "
          << format_double(held_and_lost(r)) << " J against wall work "
          << format_double(r.l.wall_work)
          << " J; the model is creating energy (model.rotation_slip or loading.time_step)";
        result = {RunStatus::failed_energy, m.str()};
        d.snaps.push_back(write_snapshot(dir, static_cast<int>(d.snaps.size()), s, d.break_step));
        write_pvd(dir, d.snaps, cfg);
        break;
      }
    }
    bool snap = false;
    while (d.next_snap < targets.size() && s.nominal_strain() >= targets[d.next_snap] - 1e-12)
      ++d.next_snap, snap = true;
    while (d.next_broken_snap < broken_targets.size() &&
           static_cast<double>(d.broken) >= broken_targets[d.next_broken_snap] * static_cast<double>(s.pairs.bonds_initial))
      ++d.next_broken_snap, snap = true;
    if (snap) {
      d.snaps.push_back(write_snapshot(dir, static_cast<int>(d.snaps.size()), s, d.break_step));
      write_pvd(dir, d.snaps, cfg);
    }
    if (g_stop || s.step == opt.stop_at_step) {
      result = {RunStatus::interrupted, "interrupted at step " + std::to_string(s.step) +
                                            "; continue with: rockdem run --resume " + dir};
      break;
    }
    if (s.step % cfg.output.checkpoint_every == 0 && s.step < steps) save();
    if (opt.progress && s.step % 500 == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_print > std::chrono::seconds(1)) {
        last_print = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const Row& r = rows.back();
        std::fprintf(stderr, "\rstrain %.5f  stress %8.1f kPa  broken %6ld  eta %5.0f s   ",
                     r.o.strain_wall_gap, r.o.force_top / area_of(s, cfg.model.stress_area) / 1e3,
                     d.broken, el / static_cast<double>(s.step - first_step) * static_cast<double>(steps - s.step));
      }
    }
  }
  if (opt.progress) std::fprintf(stderr, "\n");
  if (result.status == RunStatus::interrupted) save();
  curve->commit();
  breaks->commit();
  if (result.status == RunStatus::failed_non_finite) {
    // the last good state: the latest checkpoint, or the start when there is none yet
    Simulation good = make_simulation(cfg);
    DriverState gd;
    gd.break_step.assign(good.pairs.bonds_initial, -1);
    if (std::ifstream(checkpoint).good()) read_checkpoint(checkpoint, good, gd);
    d.snaps.push_back(write_snapshot(dir, static_cast<int>(d.snaps.size()), good, gd.break_step));
    write_pvd(dir, d.snaps, cfg);
    result.message += "; last good state (step " + std::to_string(good.step) + ") written as snapshot " +
                      d.snaps.back().elements_file;
  }
  if (result.status == RunStatus::completed) std::remove(checkpoint.c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long first_break = d.first_break, broken = d.broken;

  const Headline h = headline(rows, s, cfg.model.strain_definition, cfg.model.stress_area, first_break);
  AtomicFile f(dir + "/summary.json");
  std::ostream& o = f.stream();
  o << "{\n  \"name\": " << json_string(cfg.name) << ",\n"
    << "  \"status\": \"" << (result.status == RunStatus::completed     ? "completed"
                               : result.status == RunStatus::interrupted ? "interrupted"
                                                                         : "failed") << "\",\n"
    << "  \"message\": " << json_string(result.message) << ",\n"
    << "  \"version\": \"" << version() << "\",\n"
    << "  \"elements\": " << s.el.size() << ",\n"
    << "  \"bonds_initial\": " << s.pairs.bonds_initial << ",\n"
    << "  \"steps\": " << s.step << ",\n"
    << "  \"time_step_s\": " << json_number(cfg.loading.dt) << ",\n"
    << "  \"stable_time_step_bound_s\": "
    << json_number(opt.stable_time_step_bound > 0.0 ? opt.stable_time_step_bound
                                                    : stable_time_step(cfg))
    << ",\n"
    << "  \"youngs_modulus_pa\": " << json_number(h.f.youngs_modulus) << ",\n"
    << "  \"youngs_modulus_fit\": \"least squares over pre-peak points with 10-50% of peak stress\",\n"
    << "  \"peak_stress_pa\": " << json_number(h.f.peak_stress) << ",\n"
    << "  \"strain_at_peak\": " << json_number(h.f.strain_at_peak) << ",\n"
    << "  \"strain_at_drop\": " << json_number(h.f.strain_at_drop) << ",\n"
    << "  \"first_break_strain\": " << json_number(h.first_break_strain) << ",\n"
    << "  \"bonds_broken_final\": " << broken << ",\n"
    << "  \"max_rotation_deg\": " << json_number(h.max_rotation_deg) << ",\n"
    << "  \"wall_seconds\": " << json_number(wall) << ",\n"
    << "  \"threads\": " << std::max(1, opt.threads) << ",\n"
    << "  \"contact_searches\": " << s.searches << ",\n"
    << "  \"seed\": " << cfg.sample.weak_seed << ",\n"
    << "  \"weak_fraction\": " << json_number(cfg.sample.weak_fraction) << ",\n"
    << "  \"area_envelope_m2\": " << json_number(s.ref.area_envelope) << ",\n"
    << "  \"area_centres_m2\": " << json_number(s.ref.area_centres) << ",\n"
    << "  \"gap0_m\": " << json_number(s.ref.gap0) << ",\n"
    << "  \"options\": {\"rotation_slip\": \"" << to_string(cfg.model.rotation_slip)
    << "\", \"rotation_constraint\": \"" << to_string(cfg.model.rotation_constraint)
    << "\", \"strain_definition\": \"" << to_string(cfg.model.strain_definition)
    << "\", \"stress_area\": \"" << to_string(cfg.model.stress_area)
    << "\", \"wall_stiffness_factor\": " << json_number(cfg.walls.stiffness_factor)
    << ", \"wall_friction\": " << json_number(cfg.walls.mu)
    << ", \"integrator\": \"leapfrog\", \"moment_of_inertia\": \"2/5 m0 r0^2\"},\n"
    << "  \"by_definition\": {";
  bool first = true;
  for (StrainDefinition sd : {StrainDefinition::wall_gap, StrainDefinition::end_layers})
    for (StressArea sa : {StressArea::envelope, StressArea::centres}) {
      const Headline hd = headline(rows, s, sd, sa, first_break);
      o << (first ? "\n" : ",\n") << "    \"" << to_string(sd) << "/" << to_string(sa) << "\": {"
        << "\"youngs_modulus_pa\": " << json_number(hd.f.youngs_modulus)
        << ", \"peak_stress_pa\": " << json_number(hd.f.peak_stress)
        << ", \"strain_at_peak\": " << json_number(hd.f.strain_at_peak)
        << ", \"strain_at_drop\": " << json_number(hd.f.strain_at_drop)
        << ", \"first_break_strain\": " << json_number(hd.first_break_strain) << "}";
      first = false;
    }
  o << "\n  }\n}\n";
  f.commit();
  return result;
}

}  // namespace rockdem
