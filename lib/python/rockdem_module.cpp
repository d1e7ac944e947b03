// The Python module `rockdem`: cases (validated as the command line validates them), runs
// into run folders, and a live simulation whose state numpy reads without copies.
//
//   case = rockdem.Case.from_toml("cases/case_a.toml"); case.set("walls.friction", 0.0)
//   sim = rockdem.Simulation(case, threads=2); sim.advance(1000); sim.positions[:3]
//   summary = rockdem.run(case, out="runs/a", threads=2, progress=print)
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "rockdem/io/case_file.hpp"
#include "rockdem/io/resources.hpp"
#include "rockdem/io/run.hpp"
#include "rockdem/io/run_folder.hpp"
#include "rockdem/kernel/sample.hpp"
#include "rockdem/kernel/simulation.hpp"
#include "rockdem/kernel/stability.hpp"
#include "rockdem/kernel/step_kernel.hpp"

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

// A Python value as TOML text, for Case.set and Case.from_dict.
std::string toml_text(py::handle v) {
  auto number = [](PyObject* x) {  // numpy scalars as Python's int or float
    if (!x) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(x);
  };
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v);
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return py::repr(v);  // the shortest text that reads back to x
  }
  if (py::isinstance<py::str>(v)) {
    std::string out = "\"";
    for (const unsigned char ch : v.cast<std::string>()) {
      if (ch == '"' || ch == '\\') out += '\\', out += static_cast<char>(ch);
      else if (ch < 0x20 || ch == 0x7f) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", ch);
        out += buf;
      } else out += static_cast<char>(ch);
    }
    return out + "\"";
  }
  if (py::isinstance<py::sequence>(v)) {  // lists, tuples, numpy arrays
    std::string out = "[";
    for (py::handle item : v) out += (out.size() > 1 ? ", " : "") + toml_text(item);
    return out + "]";
  }
  if (py::hasattr(v, "__index__")) return toml_text(number(PyNumber_Index(v.ptr())));
  if (py::hasattr(v, "__float__")) return toml_text(number(PyNumber_Float(v.ptr())));
  raise(g_case_error, "cannot write " + std::string(py::str(py::type::of(v))) + " as a case value");
}

struct Case {
  CaseConfig cfg;
};

Case case_from_text(const std::string& text, const std::string& origin,
                    const std::vector<std::string>& overrides) {
  try {
    return {parse_case(text, origin, overrides)};
  } catch (const CaseError& e) {
    raise(g_case_error, e.what());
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
                                                 double tolerance, bool allow_unstable) {
  if (threads < 1 || threads > 1024) raise(g_case_error, "threads: must be in 1..1024");
  auto ps = std::make_unique<PySimulation>();
  ps->threads = threads;
  if (centres.is_none()) {
    check_memory(c.cfg);
    check_time_step(c.cfg, stable_time_step(c.cfg), allow_unstable);
    ps->s = make_simulation(c.cfg);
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
  check_time_step(c.cfg, stability_bound(c.cfg, positions, bonds).dt, allow_unstable);
  const Sample& smp = c.cfg.sample;
  ps->s = make_simulation(c.cfg, positions, bonds,
                          bond_cohesions(bonds.size(), c.cfg.material.c, smp.weak_fraction, smp.weak_seed),
                          true);
  return ps;
}

// n steps with the GIL released; Ctrl-C (and any other pending signal) is looked at every
// 100 steps, between steps, and raised as Python raises it.
void advance_steps(PySimulation& ps, long n) {
  if (n < 0) raise(g_case_error, "advance: the number of steps must be >= 0");
  ps.take_back_pairs();
  constexpr long kChunk = 100;
  for (long done = 0; done < n;) {
    const long chunk = std::min(kChunk, n - done);
    {
      py::gil_scoped_release release;
      omp_set_num_threads(ps.threads);
      for (long k = 0; k < chunk && !ps.s.non_finite.found; ++k) advance(ps.s);
    }
    done += chunk;
    if (ps.s.non_finite.found) {
      const NonFinite& f = ps.s.non_finite;
      raise(g_run_failed, "non-finite " + f.quantity + " of element " + std::to_string(f.element) +
                              " at step " + std::to_string(f.step));
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

// A run into a run folder, as `rockdem run` makes it: the same checks of the folder, the same
// files, the same bytes. Returns summary.json as a dict.
py::object run(const Case& c, std::string out, int threads, py::object progress, bool force,
               bool allow_unstable) {
  const CaseConfig& cfg = c.cfg;
  if (threads < 1 || threads > 1024) raise(g_case_error, "threads: must be in 1..1024");
  check_memory(cfg);
  const double bound = stable_time_step(cfg);
  check_time_step(cfg, bound, allow_unstable);
  if (out.empty()) out = "runs/" + cfg.name;
  try {  // the step kernel first: a ROCKDEM_KERNEL this build or CPU lacks changes nothing
    step_kernel();
  } catch (const KernelError& e) {
    raise(g_case_error, e.what());
  }
  std::optional<FolderLock> lock;
  if (const std::string why = take_run_folder(out, force, false, lock); !why.empty()) raise(g_case_error, why);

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
    r = run_case(cfg, opt);
  } catch (const CheckpointError& e) {
    raise(g_case_error, e.what());
  } catch (const RunRefused& e) {
    raise(g_case_error, e.what());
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

}  // namespace

PYBIND11_MODULE(rockdem, m) {
  m.doc() = "The extended DEM of Matsuda & Iwase (2002): cases, runs and live state";
  static py::exception<CaseError> case_error(m, "CaseError", PyExc_ValueError);
  static py::exception<std::runtime_error> run_failed(m, "RunFailed", PyExc_RuntimeError);
  g_case_error = case_error.ptr();
  g_run_failed = run_failed.ptr();
  m.attr("BONDED") = static_cast<int>(PairState::bonded);
  m.attr("BROKEN") = static_cast<int>(PairState::broken);
  m.attr("CONTACT") = static_cast<int>(PairState::contact);

  py::class_<Case>(m, "Case", "A validated case: every key checked as `rockdem run` checks it")
      .def_static(
          "from_toml",
          [](const std::string& path) {
            try {
              return Case{read_case_file(path)};
            } catch (const CaseError& e) {
              raise(g_case_error, e.what());
            }
          },
          py::arg("path"), "Read a case file")
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            std::string top, sections;
            for (auto [k, v] : d) {
              const std::string key = py::str(k);
              if (!py::isinstance<py::dict>(v)) {
                top += key + " = " + toml_text(v) + "\n";
                continue;
              }
              sections += "\n[" + key + "]\n";
              for (auto [sk, sv] : v.cast<py::dict>()) sections += std::string(py::str(sk)) + " = " + toml_text(sv) + "\n";
            }
            try {
              return Case{parse_case(top + sections, "dict")};
            } catch (const CaseError& e) {
              // the lines are those of the text made from the dict: the key names the value
              std::string message = e.what();
              const auto digits = message.find_first_not_of("0123456789", 5);
              if (message.rfind("dict:", 0) == 0 && digits > 5 && message.compare(digits, 2, ": ") == 0)
                message.erase(4, digits - 4);
              raise(g_case_error, message);
            }
          },
          py::arg("d"), "A case from {'name': ..., 'sample': {...}, 'material': {...}, ...}")
      .def(
          "set",
          [](py::object self, const std::string& key, py::handle value) {
            Case& c = self.cast<Case&>();
            c = case_from_text(case_to_toml(c.cfg), "case", {key + "=" + toml_text(value)});
            return self;
          },
          py::arg("key"), py::arg("value"),
          "Set one value, e.g. set('walls.friction', 0.0), validated like `rockdem run --set`; "
          "returns the case")
      .def("to_toml", [](const Case& c) { return case_to_toml(c.cfg); })
      .def("to_dict", [](const Case& c) {
        return py::module_::import("tomllib").attr("loads")(case_to_toml(c.cfg));
      }, "The case as from_dict takes it: edit it, e.g. to change the sample's shape")
      .def_property_readonly("name", [](const Case& c) { return c.cfg.name; })
      .def_property_readonly("total_steps", [](const Case& c) { return c.cfg.total_steps(); })
      .def_property_readonly("stable_time_step", [](const Case& c) { return stable_time_step(c.cfg); },
                             "the stability bound of the time step, s")
      .def("__repr__", [](const Case& c) {
        return "<rockdem.Case '" + c.cfg.name + "', " + std::to_string(c.cfg.total_steps()) + " steps>";
      });

  py::class_<PySimulation>(m, "Simulation",
                           "A live simulation of a case: advance it and read its state as numpy "
                           "views (read-only, no copies)")
      .def(py::init(&make_py_simulation), py::arg("case"), py::arg("threads") = 1,
           py::arg("centres") = py::none(), py::arg("tolerance") = 1e-6,
           py::arg("allow_unstable") = false,
           "The case's sample, or elements at `centres` (an (n, 3) array, m) of the case's "
           "radius, bonded where two centres are 2 r0 apart within the relative `tolerance`")
      .def("advance", &advance_steps, py::arg("n") = 1, "Advance n steps (the GIL released)")
      .def("observe", [](const PySimulation& ps) {
        return row_dict(ps.s, CurveRow{ps.s.step, observe(ps.s), ledger(ps.s)});
      }, "The row of stress_strain.csv for the current state, as a dict")
      .def_property_readonly("step", [](const PySimulation& ps) { return ps.s.step; })
      .def_property_readonly("time", [](const PySimulation& ps) { return ps.s.time(); })
      .def_property_readonly("strain", [](const PySimulation& ps) { return ps.s.nominal_strain(); },
                             "nominal strain: strain rate times time")
      .def_property_readonly("bonds_initial", [](const PySimulation& ps) { return ps.s.pairs.bonds_initial; })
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

  m.def("run", &run, py::arg("case"), py::arg("out") = "", py::arg("threads") = 1,
        py::arg("progress") = py::none(), py::arg("force") = false, py::arg("allow_unstable") = false,
        "Run a case into the run folder `out` (default runs/<name>) as `rockdem run` does, calling "
        "progress(row) with each row of stress_strain.csv; returns summary.json as a dict. "
        "Ctrl-C ends the run with its checkpoint written and raises KeyboardInterrupt. One run at "
        "a time per process (SIGINT and SIGTERM are the run's while it runs)");
}
