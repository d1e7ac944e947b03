// The Python module `rockdem`: cases (validated as the command line validates them), runs
// into run folders, and a live simulation whose state numpy reads without copies.
//
//   case = rockdem.Case.from_toml("cases/case_a.toml"); case.set("walls.friction", 0.0)
//   sim = rockdem.Simulation(case, threads=2); sim.advance(1000); sim.positions[:3]
//   summary = rockdem.run(case, out="runs/a", threads=2, progress=print)
#include <omp.h>
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <toml.hpp>

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <fstream>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include "rockdem/io/case_file.hpp"
#include "rockdem/io/checkpoint.hpp"
#include "rockdem/io/output.hpp"
#include "rockdem/io/resources.hpp"
#include "rockdem/driver/run.hpp"
#include "rockdem/io/run_folder.hpp"
#include "rockdem/model/sample.hpp"
#include "rockdem/model/simulation.hpp"
#include "rockdem/model/stability.hpp"
#include "rockdem/kernel/step_kernel.hpp"
#include "rockdem/io/version.hpp"

namespace py = pybind11;
using namespace rockdem;

namespace {

// Raised for bad input (a case, a sample, a run folder); a ValueError.
PyObject* g_case_error = nullptr;
// Raised when a run or advance() produced a non-finite value or created energy.
PyObject* g_run_failed = nullptr;

[[noreturn]] void raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

// A Python value as a TOML value, for Case.set and Case.from_dict: numpy's scalars as Python's
// numbers, sequences (lists, tuples, numpy arrays) as arrays; `key` names it in a refusal. A
// whole number beyond 64 bits is clamped to the limit, as toml11 reads such a literal, so the
// case reader refuses it as it refuses the literal.
toml::value case_value(py::handle v, const std::string& key) {
  auto number = [](PyObject* x) {
    if (!x) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(x);
  };
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow != 0) return overflow > 0 ? INT64_MAX : INT64_MIN;
    return static_cast<toml::integer>(x);
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::sequence>(v)) {
    toml::array items;
    for (py::handle item : v) items.push_back(case_value(item, key));
    return items;
  }
  if (py::hasattr(v, "__index__")) return case_value(number(PyNumber_Index(v.ptr())), key);
  if (py::hasattr(v, "__float__")) return case_value(number(PyNumber_Float(v.ptr())), key);
  raise(g_case_error, key + ": cannot write " + std::string(py::str(py::type::of(v))) +
                          " as a case value (a number, a string, a bool or a list of them)");
}

// toml11's writer, on one line (no width to wrap at)
constexpr std::size_t kOneLine = std::numeric_limits<std::size_t>::max();

// A value as the text of a --set override (its messages quote it): toml11's writer, floats to
// 15 significant digits where those read back to the same value (0.6, not 0.59999999999999998),
// else to 17, which always do.
std::string override_text(const toml::value& v) {
  const std::string text = toml::format(v, kOneLine, 15);
  std::istringstream in("v = " + text + "\n");
  if (toml::parse(in, "override").at("v") == v) return text;
  return toml::format(v, kOneLine, 17);
}

// A message in Python's words: the command line's options as the keyword arguments that
// take their place.
std::string pythonic(std::string m) {
  const std::pair<const char*, const char*> words[] = {
      {"use --force to replace it", "pass force=True to replace it"},
      {"--force replaces", "force=True replaces"},
      {"choose another --out", "choose another out="},
      {"use --allow-unstable", "pass allow_unstable=True"}};
  for (const auto& [cli, py] : words)
    for (std::size_t at; (at = m.find(cli)) != std::string::npos;) m.replace(at, std::strlen(cli), py);
  return m;
}

struct Case {
  CaseConfig cfg;
  std::string origin;  // where it came from: the file, or "dict"
};

// A message about the text a case was written to and read back from: its line numbers are of
// that text, not of the case's origin; the key names the value.
std::string without_line(std::string message, const std::string& origin) {
  if (message.rfind(origin + ":", 0) != 0) return message;
  const std::size_t from = origin.size() + 1;
  const auto digits = message.find_first_not_of("0123456789", from);
  if (digits > from && digits != std::string::npos && message.compare(digits, 2, ": ") == 0)
    message.erase(origin.size(), digits - origin.size());
  return message;
}

Case case_from_text(const std::string& text, const std::string& origin,
                    const std::vector<std::string>& overrides) {
  try {
    return {parse_case(text, origin, overrides), origin};
  } catch (const CaseError& e) {
    raise(g_case_error, without_line(e.what(), origin));
  }
}

// The checks of a case the command line makes before it runs: the memory its sample needs,
// and the time step against the stability bound `bound` of the sample it runs.
void check_memory(const CaseConfig& cfg) {
  if (const std::string m = memory_refusal(cfg); !m.empty()) raise(g_case_error, m);
}
void check_time_step(const CaseConfig& cfg, double bound, bool allow_unstable) {
  const std::string refusal = time_step_refusal(cfg, bound);
  if (!refusal.empty() && !allow_unstable) raise(g_case_error, refusal + "; pass allow_unstable=True to run anyway");
}

// The area and perimeter of the convex hull of the centres seen along z (Andrew's monotone
// chain), for the stress of a sample of given centres.
std::pair<double, double> hull_area_perimeter(const std::vector<Vec3>& x) {
  std::vector<std::pair<double, double>> p;
  for (const Vec3& v : x) p.emplace_back(v.x(), v.y());
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return {0.0, 0.0};
  auto cross = [](auto o, auto a, auto b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); h[k++] = p[i++])
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0; h[k++] = p[i])
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
  h.resize(k - 1);
  double area = 0.0, perimeter = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    area += a.first * b.second - b.first * a.second;
    perimeter += std::hypot(b.first - a.first, b.second - a.second);
  }
  return {0.5 * std::fabs(area), perimeter};
}

// The row of stress_strain.csv as a dict with the file's column names.
py::dict row_dict(const Simulation& s, const CurveRow& r) {
  const Observation& o = r.o;
  const double ae = s.ref.area_envelope, ac = s.ref.area_centres;
  py::dict d;
  d["step"] = r.step;
  d["time_s"] = static_cast<double>(r.step) * s.cfg.loading.dt;
  d["strain_wall_gap"] = o.strain_wall_gap;
  d["strain_end_layers"] = o.strain_end_layers;
  d["stress_top_envelope_pa"] = o.force_top / ae;
  d["stress_bottom_envelope_pa"] = o.force_bottom / ae;
  d["stress_top_centres_pa"] = o.force_top / ac;
  d["stress_bottom_centres_pa"] = o.force_bottom / ac;
  d["intact_bonds"] = o.intact_bonds;
  d["contacts"] = o.contacts;
  d["kinetic_translation_j"] = o.kinetic_translation;
  d["kinetic_rotation_j"] = o.kinetic_rotation;
  d["elastic_stored_j"] = o.elastic_stored;
  d["wall_work_j"] = r.l.wall_work;
  d["viscous_dissipated_j"] = r.l.viscous;
  d["friction_dissipated_j"] = r.l.friction;
  d["break_released_j"] = r.l.released;
  d["max_rotation_deg"] = o.max_rotation_deg;
  d["force_top_n"] = o.force_top;
  d["force_bottom_n"] = o.force_bottom;
  if (s.cfg.loading.test != LabTest::compression) {  // the laboratory's columns (MODEL.md)
    const double axial = s.cfg.model.strain_definition == StrainDefinition::wall_gap ? o.strain_wall_gap : o.strain_end_layers;
    d["strain_lateral_x"] = o.strain_lateral_x;
    d["strain_lateral_y"] = o.strain_lateral_y;
    d["strain_volumetric"] = axial + o.strain_lateral_x + o.strain_lateral_y;
    d["stress_lateral_pa"] = o.stress_lateral;
  }
  return d;
}

// The pair arrays numpy views of sim.pairs() point into. The simulation's pair list changes
// length at contact searches, so before a step changes it, advance() moves the buffers that
// views point into here (and continues on copies): a view shows the pairs as they were when it
// was taken, and its memory stays valid for as long as it lives.
struct LentPairs {
  py::object sim;  // keeps the simulation alive while the views still point into it
  std::vector<int> i, j;
  std::vector<PairState> state;
  Array<double> fn;
  Array<Vec3> fs;
};

struct PySimulation {
  Simulation s;
  int threads = 1;
  std::weak_ptr<LentPairs> lent;
  std::vector<long> break_step;  // per initial bond, the step it broke at; -1 while intact
  double bound = 0.0;            // the stable time step bound of this sample, s
  // a sample of given centres: them at t = 0 and the bonding tolerance (empty: the case's)
  std::vector<Vec3> centres;
  double tolerance = 0.0;
  // one caller at a time: a second thread's advance() waits for the first's to end, so that
  // two threads advancing one simulation step it as one thread would (recursive: a callback
  // of advance() may read the simulation)
  std::recursive_mutex busy;

  void take_back_pairs() {
    const std::shared_ptr<LentPairs> l = lent.lock();
    if (!l) return;
    Pairs& p = s.pairs;
    l->i = std::move(p.i), p.i = l->i;
    l->j = std::move(p.j), p.j = l->j;
    l->state = std::move(p.state), p.state = l->state;
    l->fn = std::move(p.fn), p.fn = l->fn;
    l->fs = std::move(p.fs), p.fs = l->fs;
    lent.reset();
  }
};

// Holds a simulation's lock; waits for it with the GIL released (the holder may need the GIL).
struct Busy {
  std::unique_lock<std::recursive_mutex> lock;
  explicit Busy(PySimulation& ps) : lock(ps.busy, std::defer_lock) {
    if (lock.try_lock()) return;
    py::gil_scoped_release release;
    lock.lock();
  }
};

// A read-only numpy array over `data` that keeps `base` alive.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, py::handle base) {
  std::vector<py::ssize_t> strides(shape.size(), sizeof(T));
  for (std::size_t k = shape.size() - 1; k-- > 0;) strides[k] = strides[k + 1] * shape[k + 1];
  py::array a = shape[0] == 0 ? py::array(py::dtype::of<T>(), shape, strides)
                              : py::array(py::dtype::of<T>(), shape, strides, data, base);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}
py::array vec3_view(const Array<Vec3>& v, py::handle base) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
  return view(v.empty() ? nullptr : v.data()->data(), {static_cast<py::ssize_t>(v.size()), 3}, base);
}

py::dict pairs_of(py::object self) {
  PySimulation& ps = self.cast<PySimulation&>();
  const Busy busy(ps);
  std::shared_ptr<LentPairs> l = ps.lent.lock();
  if (!l) {
    l = std::make_shared<LentPairs>();
    l->sim = self;
    ps.lent = l;
  }
  py::capsule base(new std::shared_ptr<LentPairs>(l),
                   [](void* p) { delete static_cast<std::shared_ptr<LentPairs>*>(p); });
  const Pairs& p = ps.s.pairs;
  const auto n = static_cast<py::ssize_t>(p.size());
  py::dict d;
  d["i"] = view(p.i.data(), {n}, base);
  d["j"] = view(p.j.data(), {n}, base);
  static_assert(sizeof(PairState) == 1, "pair states are bytes");
  d["state"] = view(reinterpret_cast<const std::uint8_t*>(p.state.data()), {n}, base);
  d["fn"] = view(p.fn.data(), {n}, base);
  d["fs"] = vec3_view(p.fs, base);
  return d;
}

std::unique_ptr<PySimulation> make_py_simulation(const Case& c, int threads, py::object centres,
                                                 double tolerance, py::object area, bool allow_unstable) {
  if (threads < 1 || threads > 1024) raise(g_case_error, "threads: must be in 1..1024");
  auto ps = std::make_unique<PySimulation>();
  ps->threads = threads;
  if (centres.is_none()) {
    if (!area.is_none()) raise(g_case_error, "area: only with centres (the case's sample has its own areas)");
    check_memory(c.cfg);
    ps->bound = stable_time_step(c.cfg);
    check_time_step(c.cfg, ps->bound, allow_unstable);
    ps->s = make_simulation(c.cfg);
    ps->break_step.assign(ps->s.pairs.bonds_initial, -1);
    return ps;
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(centres);
  if (!a || a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) < 2)
    raise(g_case_error, "centres: must be an (n, 3) array of element centres, n >= 2, in m");
  if (!(tolerance > 0.0 && tolerance < 0.5)) raise(g_case_error, "tolerance: must be in (0, 0.5)");
  std::vector<Vec3> positions(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t e = 0; e < a.shape(0); ++e) {
    positions[e] = Vec3(a.at(e, 0), a.at(e, 1), a.at(e, 2));
    if (!positions[e].allFinite()) raise(g_case_error, "centres: element " + std::to_string(e) + " is not finite");
  }
  std::vector<std::pair<int, int>> bonds;
  try {
    bonds = touching_pairs(positions, c.cfg.material.r0, tolerance);
  } catch (const std::invalid_argument& e) {
    raise(g_case_error, std::string("centres: ") + e.what());
  }
  ps->bound = stability_bound(c.cfg, positions, bonds).dt;
  check_time_step(c.cfg, ps->bound, allow_unstable);
  const Sample& smp = c.cfg.sample;
  ps->s = make_simulation(c.cfg, positions, bonds,
                          bond_cohesions(bonds.size(), c.cfg.material.c, smp.weak_fraction, smp.weak_seed),
                          true);
  ps->break_step.assign(ps->s.pairs.bonds_initial, -1);
  // the stress area: the user's, or the convex hull of the centres seen along z (the centres'
  // area) and that hull grown by r0 (the envelope's: area + perimeter r0 + pi r0^2)
  Reference& ref = ps->s.ref;
  if (!area.is_none()) {
    const double given = area.cast<double>();
    if (!(given > 0.0 && std::isfinite(given))) raise(g_case_error, "area: must be a cross-section > 0, in m^2");
    ref.area_envelope = ref.area_centres = given;
  } else {
    const double r0 = c.cfg.material.r0;
    const auto [hull, perimeter] = hull_area_perimeter(positions);
    if (!(hull > 0.0))
      raise(g_case_error, "centres: their convex hull seen along z has no area (the centres lie on a line); "
                          "give the stress area with area=");
    ref.area_centres = hull;
    ref.area_envelope = hull + perimeter * r0 + M_PI * r0 * r0;
  }
  ps->centres = std::move(positions);
  ps->tolerance = tolerance;
  return ps;
}

// Up to n steps with the GIL released; Ctrl-C (and any other pending signal) is looked at
// every 100 steps, between steps, and raised as Python raises it. `until(sim)`, where given,
// is called every `every` steps and ends the advance when it returns true. Returns the steps
// made. A second thread's advance waits for this one to end.
long advance_steps(py::object self, long n, py::object until, long every) {
  PySimulation& ps = self.cast<PySimulation&>();
  if (n < 0) raise(g_case_error, "advance: the number of steps must be >= 0");
  if (every < 1) raise(g_case_error, "advance: every must be >= 1");
  if (!until.is_none() && !PyCallable_Check(until.ptr())) raise(PyExc_TypeError, "advance: until must be callable");
  const Busy busy(ps);
  constexpr long kChunk = 100;
  for (long done = 0; done < n;) {
    ps.take_back_pairs();  // before the pairs change (until() may have taken views)
    const long to_check = until.is_none() ? kChunk : every - done % every;
    const long chunk = std::min({kChunk, n - done, to_check});
    {
      py::gil_scoped_release release;
      omp_set_num_threads(ps.threads);
      for (long k = 0; k < chunk && !ps.s.non_finite.found; ++k) {
        advance(ps.s);
        for (const BreakEvent& b : ps.s.breaks) ps.break_step[b.pair] = b.step;
      }
    }
    done += chunk;
    if (ps.s.non_finite.found) raise(g_run_failed, describe(ps.s.non_finite));
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!until.is_none() && done % every == 0) {
      const int stop = PyObject_IsTrue(until(self).ptr());
      if (stop < 0) throw py::error_already_set();
      if (stop) return done;
    }
  }
  return n;
}

// centres.csv of a run folder of a sample of given centres: the centres at t = 0, the
// bonding tolerance and the stress areas, from which Simulation.from_checkpoint rebuilds it.
void write_centres(const std::string& dir, const PySimulation& ps) {
  AtomicFile f(dir + "/centres.csv");
  f.stream() << "# " << provenance_line(ps.s.cfg) << "; tolerance=" << format_double(ps.tolerance)
             << "; area_envelope_m2=" << format_double(ps.s.ref.area_envelope)
             << "; area_centres_m2=" << format_double(ps.s.ref.area_centres) << "\nx,y,z\n";
  for (const Vec3& x : ps.centres)
    f.stream() << format_double(x.x()) << ',' << format_double(x.y()) << ',' << format_double(x.z()) << '\n';
  f.commit();
}

// A run into a run folder, as `rockdem run` makes it: the same checks of the folder, the same
// files, the same bytes. `go` runs it once the folder is taken. Returns summary.json as a dict.
py::object run_into(const CaseConfig& cfg, std::string out, int threads, py::object progress, bool force,
                    bool allow_unstable, double bound,
                    const std::function<RunResult(const RunOptions&)>& go,
                    const std::function<void(const std::string&)>& first = nullptr) {
  if (threads < 1 || threads > 1024) raise(g_case_error, "threads: must be in 1..1024");
  if (out.empty()) out = "runs/" + cfg.name;
  try {  // the step kernel first: a ROCKDEM_KERNEL this build or CPU lacks changes nothing
    step_kernel();
  } catch (const KernelError& e) {
    raise(g_case_error, e.what());
  }
  std::optional<FolderLock> lock;
  if (const std::string why = take_run_folder(out, force, false, lock); !why.empty())
    raise(g_case_error, pythonic(why));
  if (first) first(out);

  RunOptions opt{out, threads, Progress::silent, false, -1, !allow_unstable, bound};
  std::unique_ptr<py::error_already_set> progress_error;  // what the callable raised, if it did
  if (!progress.is_none()) {
    opt.on_row = [&](const Simulation& s, const CurveRow& r) {
      py::gil_scoped_acquire gil;
      try {
        progress(row_dict(s, r));
        return true;
      } catch (py::error_already_set& e) {
        progress_error = std::make_unique<py::error_already_set>(std::move(e));
        return false;
      }
    };
  }
  RunResult r;
  try {
    py::gil_scoped_release release;
    r = go(opt);
  } catch (const CheckpointError& e) {
    raise(g_case_error, pythonic(e.what()));
  } catch (const RunRefused& e) {
    raise(g_case_error, pythonic(e.what()));
  }
  if (progress_error) throw std::move(*progress_error);
  if (r.status == RunStatus::interrupted) raise(PyExc_KeyboardInterrupt, r.message);
  if (r.status != RunStatus::completed)
    raise(g_run_failed, r.message + "; last state written to " + out);
  std::ifstream in(out + "/summary.json");
  std::stringstream text;
  text << in.rdbuf();
  return py::module_::import("json").attr("loads")(text.str());
}

// This simulation, from its state now to the case's final strain, into a run folder.
py::object write_run_folder(py::object self, std::string out, py::object progress, bool force,
                            bool allow_unstable) {
  PySimulation& ps = self.cast<PySimulation&>();
  const Busy busy(ps);
  ps.take_back_pairs();
  check_time_step(ps.s.cfg, ps.bound, allow_unstable);
  auto first = [&](const std::string& dir) {
    if (!ps.centres.empty()) write_centres(dir, ps);
  };
  py::object summary = run_into(ps.s.cfg, out, ps.threads, progress, force, allow_unstable, ps.bound,
                                [&](const RunOptions& opt) {
                                  RunResult r = run_simulation(ps.s, ps.break_step, opt);
                                  return r;
                                }, first);
  return summary;
}

py::object run(const Case& c, std::string out, int threads, py::object progress, bool force,
               bool allow_unstable, py::object centres, double tolerance, py::object area) {
  if (!centres.is_none()) {
    py::object sim = py::cast(make_py_simulation(c, threads, centres, tolerance, area, allow_unstable));
    return write_run_folder(sim, out, progress, force, allow_unstable);
  }
  if (!area.is_none()) raise(g_case_error, "area: only with centres (the case's sample has its own areas)");
  const CaseConfig& cfg = c.cfg;
  if (threads < 1 || threads > 1024) raise(g_case_error, "threads: must be in 1..1024");
  check_memory(cfg);
  const double bound = stable_time_step(cfg);
  check_time_step(cfg, bound, allow_unstable);
  return run_into(cfg, out, threads, progress, force, allow_unstable, bound,
                  [&](const RunOptions& opt) { return run_case(cfg, opt); });
}

// The checkpoint format of run folders (checkpoint.hpp): the state, the break steps, the
// case's fingerprint and the digest of the content.
void save(PySimulation& ps, const std::string& path) {
  const Busy busy(ps);
  DriverState d;
  d.break_step = ps.break_step;
  try {
    write_checkpoint(path, ps.s, d);
  } catch (const std::exception& e) {
    raise(PyExc_OSError, e.what());
  }
}

void restore(PySimulation& ps, const std::string& path) {
  DriverState d;
  d.break_step.assign(ps.s.pairs.bonds_initial, -1);
  const std::size_t n = ps.s.el.size();
  Simulation s = ps.s;
  try {
    read_checkpoint(path, s, d);
  } catch (const CheckpointError& e) {
    raise(g_case_error, std::string(e.what()) +
                            (s.el.size() != n ? " (or of another sample: it holds " + std::to_string(s.el.size()) +
                                                    " elements, this one " + std::to_string(n) + ")"
                                              : ""));
  }
  ps.s = std::move(s);
  ps.break_step = std::move(d.break_step);
}

std::unique_ptr<PySimulation> load(const std::string& path, const Case& c, int threads, py::object centres,
                                   double tolerance, py::object area, bool allow_unstable) {
  auto ps = make_py_simulation(c, threads, centres, tolerance, area, allow_unstable);
  restore(*ps, path);
  return ps;
}

// A run folder's case, sample (centres.csv where it has one) and checkpoint.
std::unique_ptr<PySimulation> from_checkpoint(const std::string& dir, int threads, bool allow_unstable) {
  Case c;
  try {
    c = {read_case_file(dir + "/case.toml"), dir + "/case.toml"};
  } catch (const CaseError& e) {
    raise(g_case_error, e.what());
  }
  if (!std::filesystem::exists(dir + "/checkpoint.bin"))
    raise(g_case_error, dir + ": no checkpoint.bin (a completed run removes it; an interrupted run leaves it)");
  py::object centres = py::none(), area = py::none();
  double tolerance = 1e-6, area_envelope = 0.0, area_centres = 0.0;
  if (std::ifstream in(dir + "/centres.csv"); in) {
    std::string line;
    std::getline(in, line);
    auto value = [&](const std::string& name) {
      const auto at = line.find("; " + name + "=");
      if (at == std::string::npos) raise(g_case_error, dir + "/centres.csv: no " + name + " on its first line");
      return std::stod(line.substr(at + name.size() + 3));
    };
    tolerance = value("tolerance"), area_envelope = value("area_envelope_m2"), area_centres = value("area_centres_m2");
    std::getline(in, line);
    std::vector<double> xyz;
    for (double v; std::getline(in, line);) {
      std::istringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) {
        std::size_t used = 0;
        try {
          v = std::stod(cell, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != cell.size() || used == 0) raise(g_case_error, dir + "/centres.csv: '" + cell + "' is not a number");
        xyz.push_back(v);
      }
    }
    if (xyz.size() % 3 != 0) raise(g_case_error, dir + "/centres.csv: rows of three numbers x,y,z expected");
    py::array_t<double> a({static_cast<py::ssize_t>(xyz.size() / 3), static_cast<py::ssize_t>(3)});
    std::copy(xyz.begin(), xyz.end(), a.mutable_data());
    centres = a;
    area = py::float_(1.0);  // replaced below by the two areas the run had
  }
  auto ps = make_py_simulation(c, threads, centres, tolerance, area, allow_unstable);
  if (!centres.is_none()) ps->s.ref.area_envelope = area_envelope, ps->s.ref.area_centres = area_centres;
  restore(*ps, dir + "/checkpoint.bin");
  return ps;
}

// The current state as a snapshot of a run folder: elements_NNNN.vtu, cracks_NNNN.vtu and
// pairs_NNNN.csv in `dir` (made when absent), NNNN the first index whose files are not there.
py::list write_snapshot_files(PySimulation& ps, const std::string& dir) {
  const Busy busy(ps);
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) raise(PyExc_OSError, dir + ": cannot create the folder (" + ec.message() + ")");
  int index = 0;
  auto name = [](const char* what, int k, const char* ext) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s_%04d.%s", what, k, ext);
    return std::string(buf);
  };
  while (fs::exists(dir + "/" + name("elements", index, "vtu")) || fs::exists(dir + "/" + name("cracks", index, "vtu")) ||
         fs::exists(dir + "/" + name("pairs", index, "csv")))
    ++index;
  SnapshotRecord r;
  try {
    py::gil_scoped_release release;
    r = write_snapshot(dir, index, ps.s, ps.break_step);
  } catch (const std::exception& e) {
    raise(PyExc_OSError, e.what());
  }
  py::list files;
  files.append(dir + "/" + r.elements_file);
  files.append(dir + "/" + r.cracks_file);
  files.append(dir + "/" + name("pairs", index, "csv"));
  return files;
}

}  // namespace

PYBIND11_MODULE(rockdem, m) {
  m.doc() = "The extended DEM of Matsuda & Iwase (2002): cases, runs and live state";
  static py::exception<CaseError> case_error(m, "CaseError", PyExc_ValueError);
  static py::exception<std::runtime_error> run_failed(m, "RunFailed", PyExc_RuntimeError);
  g_case_error = case_error.ptr();
  g_run_failed = run_failed.ptr();
  case_error.attr("__doc__") = "Bad input: a case, a sample, a run folder (a ValueError); the message names file, line and key";
  run_failed.attr("__doc__") = "A run or advance() that produced a non-finite value or created energy";
  m.attr("BONDED") = static_cast<int>(PairState::bonded);
  m.attr("BROKEN") = static_cast<int>(PairState::broken);
  m.attr("CONTACT") = static_cast<int>(PairState::contact);

  py::class_<Case>(m, "Case", "A validated case: every key checked as `rockdem run` checks it")
      .def_static(
          "from_toml",
          [](const std::string& path) {
            try {
              return Case{read_case_file(path), path};
            } catch (const CaseError& e) {
              raise(g_case_error, e.what());
            }
          },
          py::arg("path"), "Read a case file")
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            toml::value root = toml::table{};
            for (auto [k, v] : d) {
              const std::string key = py::str(k);
              if (!py::isinstance<py::dict>(v)) {
                root[key] = case_value(v, key);
                continue;
              }
              toml::value section = toml::table{};
              for (auto [sk, sv] : v.cast<py::dict>()) {
                const std::string name = py::str(sk);
                section[name] = case_value(sv, key + "." + name);
              }
              root[key] = std::move(section);
            }
            // read as a case file is; the lines are those of toml11's text: the key names the value
            return case_from_text(toml::format(root, kOneLine), "dict", {});
          },
          py::arg("d"), "A case from {'name': ..., 'sample': {...}, 'material': {...}, ...}")
      .def(
          "set",
          [](py::object self, const std::string& key, py::handle value) {
            Case& c = self.cast<Case&>();
            std::vector<std::string> overrides{key + "=" + override_text(case_value(value, key))};
            // a shorter run drops the snapshot strains beyond its end, with a warning
            std::vector<double> kept, dropped;
            if (key == "loading.final_strain" && (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value))) {
              const double final_strain = value.cast<double>();
              for (const double e : c.cfg.output.snapshot_strains) (e > final_strain ? dropped : kept).push_back(e);
              if (!dropped.empty())
                overrides.push_back("output.snapshot_strains=" + override_text(toml::array(kept.begin(), kept.end())));
            }
            Case edited = case_from_text(case_to_toml(c.cfg), c.origin, overrides);
            edited.origin = c.origin;
            c = std::move(edited);
            if (!dropped.empty()) {
              std::string list;
              for (const double e : dropped) list += (list.empty() ? "" : ", ") + std::string(py::repr(py::float_(e)));
              const std::string warning = "loading.final_strain = " + std::string(py::repr(value)) +
                                          ": the snapshot strains beyond it dropped from output.snapshot_strains: " + list;
              if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) < 0) throw py::error_already_set();
            }
            return self;
          },
          py::arg("key"), py::arg("value"),
          "Set one value, e.g. set('walls.friction', 0.0), validated like `rockdem run --set`; "
          "returns the case. A word key takes its word ('unbonded_only'). Setting loading.final_strain "
          "below some of output.snapshot_strains drops those, with a UserWarning")
      .def(
          "get",
          [](const Case& c, const std::string& key) -> py::object {
            const CaseKey* k = find_case_key(key);
            if (!k) {
              std::vector<std::string> all;
              for (const CaseKey& ck : case_keys()) all.push_back(ck.key);
              raise(g_case_error, key + ": unknown key" + suggestion(key, all));
            }
            if (k->applies && !k->applies(c.cfg)) return py::none();
            py::dict d = py::module_::import("tomllib").attr("loads")(case_to_toml(c.cfg));
            const auto dot = key.find('.');
            if (dot == std::string::npos) return d[py::str(key)];
            return d[py::str(key.substr(0, dot))].cast<py::dict>()[py::str(key.substr(dot + 1))];
          },
          py::arg("key"),
          "The value of one key, e.g. get('walls.friction') -> 0.6, as to_dict() holds it; None for "
          "a key of another sample shape")
      .def("to_toml", [](const Case& c) { return case_to_toml(c.cfg); }, "The case as the text of a case file")
      .def("to_dict", [](const Case& c) {
        return py::module_::import("tomllib").attr("loads")(case_to_toml(c.cfg));
      }, "The case as from_dict takes it: edit it, e.g. to change the sample's shape")
      .def_property_readonly("name", [](const Case& c) { return c.cfg.name; }, "the case's name")
      .def_property_readonly("total_steps", [](const Case& c) { return c.cfg.total_steps(); },
                             "the steps to loading.final_strain")
      .def_property_readonly("stable_time_step", [](const Case& c) { return stable_time_step(c.cfg); },
                             "the stability bound of the time step, s")
      .def("__repr__", [](const Case& c) {
        return "<rockdem.Case '" + c.cfg.name + "', " + std::to_string(c.cfg.total_steps()) + " steps>";
      });

  py::class_<PySimulation>(m, "Simulation",
                           "A live simulation of a case: advance it and read its state as numpy "
                           "views (read-only, no copies)")
      .def(py::init(&make_py_simulation), py::arg("case"), py::arg("threads") = 1,
           py::arg("centres") = py::none(), py::arg("tolerance") = 1e-6, py::arg("area") = py::none(),
           py::arg("allow_unstable") = false,
           "The case's sample, or elements at `centres` (an (n, 3) array, m) of the case's "
           "radius, bonded where two centres are 2 r0 apart within the relative `tolerance`. The "
           "stress of such a sample divides the wall force by `area` (m^2) where given, else by "
           "the convex hull of the centres seen along z (the centres' area) and that hull grown "
           "by the radius (the envelope's area)")
      .def("advance", &advance_steps, py::arg("n") = 1, py::arg("until") = py::none(), py::arg("every") = 1,
           "Advance n steps (the GIL released); with until, a callable until(sim), stop as soon as it "
           "returns true, looked at every `every` steps. Returns the steps made. Two threads "
           "advancing one simulation take turns: the same steps and bits as one thread")
      .def("observe", [](PySimulation& ps) {
        const Busy busy(ps);
        return row_dict(ps.s, CurveRow{ps.s.step, observe(ps.s), ledger(ps.s)});
      }, "The row of stress_strain.csv for the current state, as a dict; force_top_n and "
         "force_bottom_n are the walls' forces, N")
      .def("save", &save, py::arg("path"),
           "Write the state to `path` in the checkpoint format of run folders (with the case's "
           "fingerprint and a digest of the content)")
      .def_static("load", &load, py::arg("path"), py::arg("case"), py::arg("threads") = 1,
                  py::arg("centres") = py::none(), py::arg("tolerance") = 1e-6, py::arg("area") = py::none(),
                  py::arg("allow_unstable") = false,
                  "The simulation save() wrote, for the case (and centres) it was made of: a checkpoint "
                  "of another case, damaged or cut short is refused (CaseError)")
      .def_static("from_checkpoint", &from_checkpoint, py::arg("run_dir"), py::arg("threads") = 1,
                  py::arg("allow_unstable") = false,
                  "The state of an interrupted run folder's checkpoint.bin, of its case.toml (and "
                  "centres.csv for a sample of given centres)")
      .def("write_run_folder", &write_run_folder, py::arg("out"), py::arg("progress") = py::none(),
           py::arg("force") = false, py::arg("allow_unstable") = false,
           "Run this simulation from its state now to the case's final strain into the run folder "
           "`out`, as rockdem.run writes it (a sample of given centres adds centres.csv); returns "
           "summary.json as a dict. The curve starts at the current step")
      .def("write_snapshot", &write_snapshot_files, py::arg("dir"),
           "Write the current state as elements_NNNN.vtu, cracks_NNNN.vtu and pairs_NNNN.csv into "
           "`dir`, NNNN the first free index; returns the three paths")
      .def_property_readonly("step", [](const PySimulation& ps) { return ps.s.step; }, "steps done since t = 0")
      .def_property_readonly("time", [](const PySimulation& ps) { return ps.s.time(); }, "simulated time, s")
      .def_property_readonly("strain", [](const PySimulation& ps) { return ps.s.nominal_strain(); },
                             "nominal strain: strain rate times time")
      .def_property_readonly("bonds_initial", [](const PySimulation& ps) { return ps.s.pairs.bonds_initial; },
                             "bonds at t = 0 (the first entries of pairs())")
      .def_property_readonly("positions", [](py::object self) {
        return vec3_view(self.cast<PySimulation&>().s.el.u, self);
      }, "element centres at t, (n, 3), m")
      .def_property_readonly("velocities", [](py::object self) {
        return vec3_view(self.cast<PySimulation&>().s.el.v, self);
      }, "element velocities at t - dt/2, (n, 3), m/s")
      .def_property_readonly("rotations", [](py::object self) {
        return vec3_view(self.cast<PySimulation&>().s.el.phi, self);
      }, "accumulated rotation vectors at t, (n, 3), rad")
      .def_property_readonly("angular_velocities", [](py::object self) {
        return vec3_view(self.cast<PySimulation&>().s.el.omega, self);
      }, "angular velocities at t - dt/2, (n, 3), rad/s")
      .def("pairs", &pairs_of,
           "The pairs as a dict of views: i, j, state (BONDED, BROKEN, CONTACT), fn (N, "
           "compression positive), fs ((n, 3), N); the first bonds_initial are the t = 0 bonds. "
           "They show the pairs when taken: the list changes at contact searches");

  const std::string full_version = version();  // "0.1.0 (git <describe>)"
  m.attr("__version__") = full_version.substr(0, full_version.find(' '));
  m.attr("version") = full_version;
  // read_run() and its classes (read_run.py), defined in the module's namespace
  py::exec(
#include "read_run_py.inc"
      , m.attr("__dict__"));
  m.def("run", &run, py::arg("case"), py::arg("out") = "", py::arg("threads") = 1,
        py::arg("progress") = py::none(), py::arg("force") = false, py::arg("allow_unstable") = false,
        py::arg("centres") = py::none(), py::arg("tolerance") = 1e-6, py::arg("area") = py::none(),
        "Run a case (or a sample of its elements at `centres`, as Simulation takes them) into the run folder `out` (default runs/<name>) as `rockdem run` does, calling "
        "progress(row) with each row of stress_strain.csv; returns summary.json as a dict. "
        "Ctrl-C ends the run with its checkpoint written and raises KeyboardInterrupt. One run at "
        "a time per process (SIGINT and SIGTERM are the run's while it runs)");
}
