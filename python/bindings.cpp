// The compiled part of the Python module `snakesim` (docs/python.md): the
// scenario reader, the run, the sweep, the key list and the engine (System,
// Model, Data, kinematics, ABA, RNEA, CRBA, the right-hand side and one
// integrator step). The pure-Python package (python/snakesim/) wraps it.
//
// Arrays: Data's state and stage outputs (q, v, act, qacc, act_dot,
// qfrc_actuator, qfrc_passive, M) are NumPy views of the Data's own memory
// (no copy; writing into them writes the state). Assigning to them copies
// into that memory after checking dtype and shape. The trajectory, the
// model's parameter arrays and rnea's tau are copies (new arrays).
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/io/writers.hpp"
#include "snakesim/metrics/metrics.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"
#include "snakesim/studies/convergence.hpp"
#include "snakesim/studies/interrupt.hpp"
#include "snakesim/studies/search.hpp"
#include "snakesim/studies/study_table.hpp"
#include "snakesim/studies/sweep.hpp"
#include "snakesim/studies/taguchi_study.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
using namespace snakesim;

namespace {

// ---- arrays ------------------------------------------------------------------

// "(19,)" / "(19, 19)"
std::string shapeText(py::ssize_t rows, py::ssize_t cols = -1) {
  return cols < 0 ? "(" + std::to_string(rows) + ",)" : "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")";
}

std::string shapeOf(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// The argument as a float64 array of shape (n,): TypeError when it is not
// float64 (no silent casts from int or float32), ValueError when the shape
// differs. Lists of floats are accepted (they convert to float64).
py::array_t<double> checkedVector(const py::handle& obj, const char* name, py::ssize_t n) {
  py::array a = py::array::ensure(obj);
  if (!a) throw py::type_error(std::string(name) + ": expected a float64 array of shape " + shapeText(n));
  if (!a.dtype().is(py::dtype::of<double>()))
    throw py::type_error(std::string(name) + ": expected dtype float64 and shape " + shapeText(n) + ", got dtype " +
                         std::string(py::str(a.dtype())));
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + ": expected shape " + shapeText(n) + ", got " + shapeOf(a));
  return py::array_t<double>::ensure(a);
}

// Copies a checked vector into an Eigen vector of the same size (no allocation).
void assignVector(Eigen::VectorXd& dst, const py::handle& obj, const char* name) {
  const py::array_t<double> a = checkedVector(obj, name, dst.size());
  auto r = a.unchecked<1>();
  for (py::ssize_t i = 0; i < r.shape(0); ++i) dst[i] = r(i);
}

// A writable view of an Eigen vector owned by `owner` (kept alive by the view).
py::array vectorView(Eigen::VectorXd& v, const py::handle& owner) {
  return py::array_t<double>({v.size()}, {static_cast<py::ssize_t>(sizeof(double))}, v.data(), owner);
}

py::array matrixView(Eigen::MatrixXd& m, const py::handle& owner) {
  // column-major storage: Fortran-order strides
  const auto s = static_cast<py::ssize_t>(sizeof(double));
  return py::array_t<double>({m.rows(), m.cols()}, {s, s * m.rows()}, m.data(), owner);
}

template <class T>
py::array_t<double> copyOf(const std::vector<T>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  auto w = out.mutable_unchecked<1>();
  for (size_t i = 0; i < values.size(); ++i) w(static_cast<py::ssize_t>(i)) = static_cast<double>(values[i]);
  return out;
}

// ---- scenario ------------------------------------------------------------------

// snakesim.InputError (set when the module is made)
PyObject* g_input_error = nullptr;

// {key: value} -> overrides (values as YAML text, as --set takes them)
std::vector<Override> overridesOf(const py::dict& set, const char* source) {
  std::vector<Override> ovs;
  py::object to_yaml = py::module_::import("snakesim._yaml").attr("value_text");
  for (const auto& [k, v] : set) {
    Override ov;
    ov.key = py::str(k);
    ov.value = py::str(to_yaml(v));
    ov.source = source;
    ovs.push_back(std::move(ov));
  }
  return ovs;
}

// ---- run -----------------------------------------------------------------------

// Thrown from the progress callback when Python has a pending signal (Ctrl-C).
struct Interrupted {};

struct PyResult {
  RunResult r;
  std::string scenario_name;
};

py::dict trajectoryDict(const Table& t) {
  py::dict d;
  const size_t rows = t.rows(), cols = t.columns.size();
  for (size_t c = 0; c < cols; ++c) {
    py::array_t<double> a(static_cast<py::ssize_t>(rows));
    auto w = a.mutable_unchecked<1>();
    for (size_t r = 0; r < rows; ++r) w(static_cast<py::ssize_t>(r)) = t.values[r * cols + c];
    d[py::str(t.columns[c])] = a;
  }
  return d;
}

py::dict metricsDict(const Metrics& m, bool blank = false) {
  // summary.json's metrics: the one list (metricValues), with the CoM and
  // direction vectors after forward_distance_m; gait_cycles an int. blank:
  // every value NaN (a run that stopped early has no metrics, as summary.json)
  py::dict d;
  const double nan = std::nan("");
  for (const auto& [name, value] : metricValues(m)) {
    if (blank)
      d[py::str(name)] = nan;
    else if (name == "gait_cycles")
      d[py::str(name)] = m.gait_cycles;
    else
      d[py::str(name)] = value;
    if (name == "forward_distance_m") {
      d["com_start_m"] = blank ? py::make_tuple(nan, nan) : py::make_tuple(m.com_start_m.x(), m.com_start_m.y());
      d["com_end_m"] = blank ? py::make_tuple(nan, nan) : py::make_tuple(m.com_end_m.x(), m.com_end_m.y());
      d["forward_direction"] =
          blank ? py::make_tuple(nan, nan) : py::make_tuple(m.forward_direction.x(), m.forward_direction.y());
    }
  }
  return d;
}

PyResult runPy(const Scenario& sc, const py::object& progress) {
  const bool print = py::isinstance<py::bool_>(progress) && progress.cast<bool>();
  const bool call = !progress.is_none() && !py::isinstance<py::bool_>(progress);
  if (call && !PyCallable_Check(progress.ptr()))
    throw py::type_error("progress: expected True, False or a callable taking the fraction done");
  std::unique_ptr<System> system = buildSystem(sc);
  Data data = initialData(sc, *system);
  PyResult out;
  out.scenario_name = sc.name;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    // called 100 times a run: takes the GIL to see Ctrl-C and to call Python
    auto cb = [&](double f) {
      if (print) {
        std::fprintf(stderr, "\rrun: %3.0f%%", 100.0 * f);
        std::fflush(stderr);
      }
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) throw Interrupted{};
      if (call) {
        try {
          progress(f);
        } catch (py::error_already_set& e) {
          e.restore();  // the callback's exception is raised once the run has stopped
          throw Interrupted{};
        }
      }
    };
    try {
      out.r = runScenario(sc, *system, data, cb);
    } catch (const Interrupted&) {
      interrupted = true;
    }
    if (print) std::fprintf(stderr, "\r          \r");
  }
  if (interrupted) throw py::error_already_set();
  return out;
}

// ---- engine ------------------------------------------------------------------

// A System built from a scenario, with the integrator of its scenario for step().
struct PySystem {
  Scenario scenario;
  std::unique_ptr<System> system;
  std::unique_ptr<Integrator> integrator;
  std::mutex integrator_mutex;  // step() with the GIL released
  // The integrator's own state (an adaptive step size, SUNDIALS' history)
  // belongs to the Data it last stepped: that Data's stage serial after the
  // step (0: none yet, and a fresh integrator). Another Data, or one whose
  // state was written since, starts a fresh integrator, as a new run would.
  std::uint64_t stepped_serial = 0;
};

// Serial numbers of the states step() leaves (PySystem::stepped_serial).
std::atomic<std::uint64_t> g_stage_serial{0};

// Every model-sized array of a Data (model/data.hpp dataMismatch): ValueError
// naming the array and both sizes.
void checkData(const Model& model, const Data& data) {
  if (const std::string why = dataMismatch(model, data); !why.empty())
    throw py::value_error("data: Data does not fit the model: " + why);
}

void checkSystemData(const PySystem& s, const Data& data) {
  if (const std::string why = dataMismatch(s.system->model(), data); !why.empty())
    throw py::value_error("data: Data does not belong to this System: " + why);
}

// An engine function wrote stage outputs (qacc, kinematics, ...) that need
// not be those of the state: the next step() recomputes them.
void writtenByHand(Data& data) { data.stage.valid = false; }

// ---- pickling -------------------------------------------------------------------
//
// Data and Result are pickled as one stream of doubles (sizes included, as
// exact integers below 2^53) in the order visit() lists their members, so
// that writing and reading cannot disagree: every array of a Data (state,
// inputs, stage outputs, workspace, stage copy), every field of a Result.
// The stream is the bytes of this build's doubles: pickles travel between
// processes of one machine and build (multiprocessing), not between versions.

struct StreamWriter {
  std::vector<double> out;
  void size(Eigen::Index n) { out.push_back(static_cast<double>(n)); }
  void operator()(double& x) { out.push_back(x); }
  void operator()(bool& x) { out.push_back(x ? 1.0 : 0.0); }
  void operator()(int& x) { out.push_back(x); }
  void operator()(long& x) { out.push_back(static_cast<double>(x)); }
  void operator()(std::uint64_t& x) { out.push_back(static_cast<double>(x)); }
  void operator()(std::optional<double>& x) {
    out.push_back(x ? 1.0 : 0.0);
    out.push_back(x ? *x : 0.0);
  }
  void operator()(std::optional<int>& x) {
    out.push_back(x ? 1.0 : 0.0);
    out.push_back(x ? *x : 0);
  }
  template <int R, int C, int O, int MR, int MC>
  void operator()(Eigen::Matrix<double, R, C, O, MR, MC>& m) {
    if constexpr (R == Eigen::Dynamic || C == Eigen::Dynamic) {
      size(m.rows());
      size(m.cols());
    }
    for (Eigen::Index i = 0; i < m.size(); ++i) out.push_back(m.data()[i]);
  }
  void operator()(Transform2& x) {
    out.push_back(x.c);
    out.push_back(x.s);
    (*this)(x.r);
  }
  void operator()(char& x) { out.push_back(x); }
  void operator()(std::vector<double>& v) {
    size(static_cast<Eigen::Index>(v.size()));
    out.insert(out.end(), v.begin(), v.end());
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    size(static_cast<Eigen::Index>(v.size()));
    for (auto& e : v) (*this)(e);
  }
};

struct StreamReader {
  const double* p;
  const double* end;
  double next() {
    if (p == end) throw py::value_error("pickle: the state is shorter than this build's (another version?)");
    return *p++;
  }
  Eigen::Index size() {
    const double n = next();
    // a count, and no more than the entries left (a column count of an empty vector is 1)
    if (!(n >= 0.0 && n <= static_cast<double>(end - p) + 1.0 && n == std::floor(n)))
      throw py::value_error("pickle: a size in the state is not a count (another version?)");
    return static_cast<Eigen::Index>(n);
  }
  void operator()(double& x) { x = next(); }
  void operator()(bool& x) { x = next() != 0.0; }
  void operator()(int& x) { x = static_cast<int>(next()); }
  void operator()(long& x) { x = static_cast<long>(next()); }
  void operator()(std::uint64_t& x) { x = static_cast<std::uint64_t>(next()); }
  void operator()(std::optional<double>& x) {
    const bool has = next() != 0.0;
    const double v = next();
    x = has ? std::optional<double>(v) : std::nullopt;
  }
  void operator()(std::optional<int>& x) {
    const bool has = next() != 0.0;
    const int v = static_cast<int>(next());
    x = has ? std::optional<int>(v) : std::nullopt;
  }
  template <int R, int C, int O, int MR, int MC>
  void operator()(Eigen::Matrix<double, R, C, O, MR, MC>& m) {
    if constexpr (R == Eigen::Dynamic || C == Eigen::Dynamic) {
      const Eigen::Index rows = size(), cols = size();
      m.resize(rows, cols);
    }
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = next();
  }
  void operator()(Transform2& x) {
    x.c = next();
    x.s = next();
    (*this)(x.r);
  }
  void operator()(char& x) { x = static_cast<char>(next()); }
  template <class T>
  void operator()(std::vector<T>& v) {
    v.resize(static_cast<size_t>(size()));
    for (auto& e : v) (*this)(e);
  }
};

// Every member of a Data, in one order (model/data.hpp).
template <class IO>
void visitData(IO& io, Data& d) {
  io(d.time);
  io(d.q), io(d.v), io(d.act), io(d.memory);
  io(d.qfrc_actuator), io(d.qfrc_passive), io(d.f_ext);
  io(d.X_parent), io(d.X_world), io(d.V), io(d.qacc), io(d.act_dot), io(d.M);
  io(d.c), io(d.a), io(d.IA), io(d.pA), io(d.U), io(d.D_inv), io(d.u), io(d.f), io(d.Ic), io(d.prescribed);
  for (JointReference* r : {&d.ref, &d.ref_ctl}) io(r->phi), io(r->phi_dot), io(r->phi_ddot), io(r->tau);
  io(d.qacc_cmd), io(d.tau_hybrid);
  io(d.stage.valid), io(d.stage.serial), io(d.stage.time);
  io(d.stage.q), io(d.stage.v), io(d.stage.act), io(d.stage.memory);
}

// Every field of metrics/metrics.hpp's Metrics, in declaration order.
template <class IO>
void visitMetrics(IO& io, Metrics& m) {
  io(m.duration_s), io(m.com_start_m), io(m.com_end_m), io(m.com_displacement_m), io(m.forward_direction);
  io(m.forward_distance_m), io(m.average_speed_m_per_s), io(m.forward_velocity_m_per_s), io(m.energy_abs_J);
  io(m.energy_net_J), io(m.average_power_W), io(m.average_power_cycles_W), io(m.power_last_cycle_W);
  io(m.gait_cycles), io(m.energy_per_distance_J_per_m), io(m.energy_per_distance_printed_J_per_m);
  io(m.energy_per_distance_net_J_per_m), io(m.cost_of_transport), io(m.mean_square_torque_N2m2);
  io(m.mean_normal_slip_m_per_s), io(m.normal_slip_distance_m), io(m.locomotive_efficiency);
  io(m.joint_limit_energy_J), io(m.self_intersection_events), io(m.self_intersection_time_s), io(m.climbed);
  io(m.climb_time_s), io(m.stuck_time_s), io(m.climbing_speed_m_per_s);
}

py::bytes streamBytes(const std::vector<double>& v) {
  return py::bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

// The doubles of a pickled stream, checked to be whole doubles.
std::vector<double> streamOf(const py::bytes& b) {
  const std::string raw = b;
  if (raw.size() % sizeof(double) != 0) throw py::value_error("pickle: the state is not a stream of doubles");
  std::vector<double> v(raw.size() / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), raw.data(), raw.size());
  return v;
}

// "snakesim.Data 1" etc.: what a pickle holds, checked on load
constexpr const char* kDataPickle = "snakesim.Data 1";
constexpr const char* kResultPickle = "snakesim.Result 1";

// ---- sweep ----------------------------------------------------------------------

std::vector<GridAxis> gridOf(const py::dict& grid) {
  std::vector<GridAxis> axes;
  py::object to_yaml = py::module_::import("snakesim._yaml").attr("value_text");
  for (const auto& [k, v] : grid) {
    const std::string key = py::str(k);
    if (py::isinstance<py::str>(v)) {
      // "start:stop:step" or "[a, b]" as --grid takes it
      axes.push_back(parseGrid(key + "=" + v.cast<std::string>()));
      continue;
    }
    GridAxis a = parseGrid(key + "=[0]");  // checks the key as --grid does
    a.values.clear();
    for (const auto& e : py::reinterpret_borrow<py::iterable>(v)) a.values.push_back(py::str(to_yaml(e)));
    if (a.values.empty()) throw InputError("--grid", 0, key, "has no values");
    axes.push_back(std::move(a));
  }
  return axes;
}

py::dict sweepTable(const std::vector<GridAxis>& axes, const std::vector<std::vector<Override>>& case_values,
                    const std::vector<CaseResult>& cases) {
  const auto n = static_cast<py::ssize_t>(cases.size());
  py::dict d;
  py::array_t<long> idx(n);
  for (py::ssize_t i = 0; i < n; ++i) idx.mutable_at(i) = i;
  d["case"] = idx;
  py::object parse = py::module_::import("snakesim._yaml").attr("parse_value");
  py::object np = py::module_::import("numpy");
  for (size_t k = 0; k < axes.size(); ++k) {
    py::list values;
    for (const auto& cv : case_values) values.append(parse(cv[k].value));
    d[py::str(axes[k].key)] = np.attr("asarray")(values);
  }
  py::array_t<bool> completed(n);
  for (py::ssize_t i = 0; i < n; ++i) completed.mutable_at(i) = cases[i].completed;
  d["completed"] = completed;
  const auto& names = metricNames();
  for (size_t m = 0; m < names.size(); ++m) {
    py::array_t<double> a(n);
    for (py::ssize_t i = 0; i < n; ++i)
      a.mutable_at(i) = m < cases[i].metric_values.size() ? cases[i].metric_values[m]
                                                           : std::numeric_limits<double>::quiet_NaN();
    d[py::str(names[m])] = a;
  }
  py::list failures;
  for (const auto& c : cases) failures.append(c.failure);
  d["failure"] = np.attr("asarray")(failures, "dtype"_a = "object");
  return d;
}

// ---- Ctrl-C during a study ------------------------------------------------------

// Runs a study (sweep, taguchi, search, optimise) with the GIL released. On
// the main thread, with Python's own SIGINT handler in place, Ctrl-C asks the
// study to stop as under the CLI (studies/interrupt.hpp: no new case starts,
// cases in flight stop within 1 % of their run, a study folder is written as
// a consistent, resumable table), and the call then raises KeyboardInterrupt
// with the study's message. A Ctrl-C that comes as the study ends is given
// back to Python (PyErr_SetInterrupt). A user's own SIGINT handler, or a
// call from another thread, is left alone.
template <class F>
auto runStudy(F&& study) -> decltype(study()) {
  py::module_ signal = py::module_::import("signal");
  py::module_ threading = py::module_::import("threading");
  const bool ours = threading.attr("current_thread")().is(threading.attr("main_thread")()) &&
                    signal.attr("getsignal")(signal.attr("SIGINT")).is(signal.attr("default_int_handler"));
  std::optional<std::string> stopped;
  bool late_signal = false;
  decltype(study()) res{};
  {
    std::optional<ScopedStudySigint> sigint;
    if (ours) sigint.emplace();
    py::gil_scoped_release release;
    try {
      res = study();
    } catch (const StudyInterrupted& e) {
      stopped = e.what();
    }
    late_signal = ours && !stopped && studyInterruptSignal() != 0;
  }
  if (stopped) {
    PyErr_SetString(PyExc_KeyboardInterrupt, stopped->c_str());
    throw py::error_already_set();
  }
  if (late_signal) PyErr_SetInterrupt();
  return res;
}

// ---- taguchi, search, optimise ----------------------------------------------------

FolderMode folderModeOf(const std::string& mode) {
  if (mode == "fresh") return FolderMode::Fresh;
  if (mode == "resume") return FolderMode::Resume;
  if (mode == "force") return FolderMode::Force;
  throw py::value_error("folder mode: expected 'fresh', 'resume' or 'force', got '" + mode + "'");
}

// The metric and direction of search and optimise, checked as the CLI's searchOptions does.
SearchOptions searchOptionsOf(const std::string& maximise, const std::string& minimise, const py::dict& set,
                              const std::string& out, const std::string& mode) {
  if (maximise.empty() == minimise.empty())
    throw InputError("--maximise", 0, "", "give one of --maximise METRIC or --minimise METRIC");
  SearchOptions o;
  o.overrides = overridesOf(set, "--set");
  o.maximise = !maximise.empty();
  o.metric = o.maximise ? maximise : minimise;
  o.out_dir = out;
  o.folder_mode = folderModeOf(mode);
  return o;
}

py::dict searchOutcome(const SearchResult& r) {
  py::dict d;
  d["evaluations"] = r.cases.size();
  d["best"] = r.best;
  d["resumed"] = r.resumed;
  d["failed"] = r.failed;
  d["bracketed"] = r.bracketed;
  d["stop_reason"] = r.stop_reason;
  return d;
}

// ---- the fast call path of the engine's per-step functions ------------------------
//
// pybind11's dispatcher (overload resolution, a type caster per argument,
// keyword handling) costs about 0.2-0.3 us a call, as much as a tenth of an
// ABA pass on 16 links. aba and forward_kinematics are therefore plain
// CPython vectorcall functions: two positional arguments of exactly the
// Model and Data types take the C++ pointers straight from the pybind11
// instances; anything else (keywords, subclasses, wrong types, a Data of
// another model: dataMismatch, every array) goes to the pybind11 binding (kept
// as _aba, _forward_kinematics), which raises. Nothing is copied or allocated
// either way.
PyTypeObject* g_model_type = nullptr;
PyTypeObject* g_data_type = nullptr;

template <class T>
T* exactInstance(PyObject* obj, PyTypeObject* type) {
  if (Py_TYPE(obj) != type) return nullptr;
  auto* inst = reinterpret_cast<py::detail::instance*>(obj);
  return static_cast<T*>(inst->get_value_and_holder().value_ptr());
}

using EngineCall = void (*)(const Model&, Data&);
struct FastEngineFunction {
  EngineCall call;
  PyObject* checked;  // the pybind11 binding (a new reference, kept for the interpreter's life)
};
FastEngineFunction g_fast_aba{}, g_fast_fk{};

PyObject* fastEngineCall(const FastEngineFunction& f, PyObject* const* args, Py_ssize_t nargs, PyObject* kwnames) {
  if (nargs == 2 && kwnames == nullptr) {
    const Model* mo = exactInstance<Model>(args[0], g_model_type);
    Data* d = exactInstance<Data>(args[1], g_data_type);
    if (mo && d && dataMismatch(*mo, *d).empty()) {
      f.call(*mo, *d);  // noexcept in practice: the sizes are checked, nothing allocates
      writtenByHand(*d);
      Py_RETURN_NONE;
    }
  }
  return PyObject_Vectorcall(f.checked, args, static_cast<size_t>(nargs), kwnames);
}

PyObject* fastAba(PyObject*, PyObject* const* args, Py_ssize_t nargs, PyObject* kwnames) {
  return fastEngineCall(g_fast_aba, args, nargs, kwnames);
}
PyObject* fastForwardKinematics(PyObject*, PyObject* const* args, Py_ssize_t nargs, PyObject* kwnames) {
  return fastEngineCall(g_fast_fk, args, nargs, kwnames);
}

void abaCall(const Model& mo, Data& d) { aba(mo, d); }
void forwardKinematicsCall(const Model& mo, Data& d) { forwardKinematics(mo, d); }

}  // namespace

PYBIND11_MODULE(_snakesim, m) {
  m.doc() = "snakesim: simulator for planar snake robots (compiled part; use the snakesim package)";
  m.attr("__version__") = snakesimVersion();

  // snakesim.InputError(ValueError): file, line, key, problem
  // (never freed: it lives as long as the interpreter)
  auto* input_error = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  g_input_error = input_error->ptr();
  input_error->doc() =
      "Bad input: str(e) is 'FILE:LINE: KEY: what is wrong' as the CLI prints it. Attributes: file (str; '--set' or "
      "'--grid' for a value given in Python), line (int, 1-based; 0 when there is no line), key (dotted key path, '' "
      "if none), problem (the part after 'KEY: ').";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object cls = py::reinterpret_borrow<py::object>(g_input_error);
      py::object inst = cls(e.what());
      inst.attr("file") = e.file();
      inst.attr("line") = e.line();
      inst.attr("key") = e.key();
      inst.attr("problem") = e.problem();
      PyErr_SetObject(g_input_error, inst.ptr());
    }
  });

  // ---- Scenario -----------------------------------------------------------------
  py::class_<Scenario>(m, "Scenario",
                       "A validated scenario (robot, environment, gait, controller, integrator, run length). Make one "
                       "with snakesim.load(path, set={...}) or snakesim.scenario_from_dict({...}).")
      .def_readonly("name", &Scenario::name, "name (str)")
      .def_readonly("file", &Scenario::file, "the file it was read from ('<dict>' for scenario_from_dict)")
      .def_readonly("description", &Scenario::description, "description (str)")
      .def_property_readonly("links", [](const Scenario& s) { return s.robot.links; }, "number of links (int)")
      .def_property_readonly("duration", [](const Scenario& s) { return s.run.duration; }, "run.duration (s)")
      .def_property_readonly("dt", [](const Scenario& s) { return s.integrator.dt; },
                             "integrator.dt (s): the fixed step, or the first step of an adaptive method")
      .def_property_readonly("integrator", [](const Scenario& s) { return integratorName(s.integrator.type); },
                             "integrator.method (str)")
      .def_property_readonly("output_rate", [](const Scenario& s) { return s.run.output_rate; },
                             "output.rate (Hz): trajectory rows per simulated second; 0 = every step")
      .def_property_readonly("gait", [](const Scenario& s) { return s.gait.tag; }, "gait.type (str)")
      .def_property_readonly("controller", [](const Scenario& s) { return controllerTag(s); },
                             "controller.type that runs (its own, or the gait's default)")
      .def_property_readonly("control_oriented", [](const Scenario& s) { return s.water.control_oriented; },
                             "True for paper 001's control-oriented model (model: control_oriented)")
      .def("to_yaml", &resolvedYaml,
           "The resolved scenario as YAML text: every key with its value after defaults and overrides (numbers as "
           "shortest round-trip text). Loading it again gives the same scenario.")
      .def("describe", &describeScenario, "One line for people, as `snakesim run` prints it.")
      // by content: two scenarios are equal when their resolved texts are (the file they came from aside)
      .def(
          "__eq__",
          [](const Scenario& a, const py::object& b) -> py::object {
            if (!py::isinstance<Scenario>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            return py::bool_(resolvedYaml(a) == resolvedYaml(b.cast<const Scenario&>()));
          },
          py::is_operator())
      .def("__hash__", [](const Scenario& sc) { return py::hash(py::str(resolvedYaml(sc))); })
      // pickled as its resolved text and file, read back by the one scenario reader
      .def(py::pickle([](const Scenario& sc) { return py::make_tuple(resolvedYaml(sc), sc.file); },
                      [](const py::tuple& t) {
                        if (t.size() != 2) throw py::value_error("pickle: a Scenario state is (text, file)");
                        return parseScenario(t[0].cast<std::string>(), t[1].cast<std::string>(), {});
                      }))
      .def("__repr__", [](const Scenario& s) { return "<snakesim.Scenario " + describeScenario(s) + ">"; });

  m.def(
      "_input_error",
      [](const std::string& file, int line, const std::string& key, const std::string& problem) {
        // an InputError made in Python (snakesim.search's bracket message), formatted as the C++ one
        const InputError e(file, line, key, problem);
        py::object inst = py::reinterpret_borrow<py::object>(g_input_error)(e.what());
        inst.attr("file") = e.file();
        inst.attr("line") = e.line();
        inst.attr("key") = e.key();
        inst.attr("problem") = e.problem();
        return inst;
      },
      py::arg("file"), py::arg("line"), py::arg("key"), py::arg("problem"));
  m.def("_format_number", &formatNumber, py::arg("value"), "shortest round-trip text of a number, as the files have it");
  m.def(
      "_load",
      [](const std::string& path, const py::dict& set) {
        auto ovs = overridesOf(set, "--set");
        return loadScenario(path, ovs);
      },
      py::arg("path"), py::arg("set"));
  m.def(
      "_parse",
      [](const std::string& text, const std::string& file, const py::dict& set) {
        auto ovs = overridesOf(set, "--set");
        return parseScenario(text, file, ovs);
      },
      py::arg("text"), py::arg("file"), py::arg("set"));

  // ---- Result and run -------------------------------------------------------------
  py::class_<PyResult>(m, "Result", py::dynamic_attr(),
                       "What snakesim.run gives: trajectory (dict column -> 1-D float64 array of shape (rows,), the "
                       "columns of trajectory.csv with their units in docs/output_formats.md), metrics (dict as "
                       "summary.json's), completed, failure, failure_time, steps, evaluations, wall_time_s.")
      .def_property_readonly(
          "trajectory",
          [](py::object self) {
            // built once and kept on the object (the arrays are copies of the table)
            py::dict cache = self.attr("__dict__");
            if (!cache.contains("_trajectory")) cache["_trajectory"] = trajectoryDict(self.cast<PyResult&>().r.trajectory);
            return cache["_trajectory"];
          },
          "dict column name -> 1-D float64 NumPy array (rows,) (a copy, made on first access): time (s), base pose, "
          "CoM, joint angles phi_i (rad), rates, torques tau_i (N m), references, power (W), energies (J); see "
          "docs/output_formats.md")
      .def_property_readonly("columns", [](const PyResult& r) { return r.r.trajectory.columns; },
                             "trajectory column names in file order")
      .def_property_readonly("metrics", [](const PyResult& r) { return metricsDict(r.r.metrics, !r.r.completed); },
                             "dict of summary.json's metrics, SI units in the names (forward_velocity_m_per_s, "
                             "energy_per_distance_J_per_m, ...); NaN where summary.json has null (every value "
                             "of a run that stopped early)")
      .def_property_readonly("metrics_before_failure",
                             [](const PyResult& r) { return r.r.completed ? py::object(py::none())
                                                                           : py::object(metricsDict(r.r.metrics)); },
                             "for a run that stopped early: what the part before the failure gave (summary.json's "
                             "metrics_before_failure), for diagnosis, not results; None when completed")
      .def_property_readonly("completed", [](const PyResult& r) { return r.r.completed; },
                             "True when the run reached run.duration")
      .def_property_readonly("failure", [](const PyResult& r) { return r.r.failure; },
                             "why the run stopped early ('' when completed)")
      .def_property_readonly("failure_time", [](const PyResult& r) { return r.r.failure_time; },
                             "simulated time at which it stopped (s; 0 when completed)")
      .def_property_readonly("steps", [](const PyResult& r) { return r.r.steps; }, "integrator steps taken")
      .def_property_readonly("evaluations", [](const PyResult& r) { return r.r.evaluations; },
                             "right-hand side evaluations")
      .def_property_readonly("wall_time_s", [](const PyResult& r) { return r.r.wall_time_s; },
                             "wall time of the simulation loop (s)")
      // pickled as its table and every field (the stream of doubles above), for multiprocessing
      .def(py::pickle(
          [](PyResult& r) {
            StreamWriter w;
            w(r.r.completed), w(r.r.failure_time), w(r.r.trajectory.values), visitMetrics(w, r.r.metrics);
            w(r.r.steps), w(r.r.evaluations), w(r.r.rejected), w(r.r.wall_time_s);
            return py::make_tuple(kResultPickle, r.scenario_name, r.r.failure, r.r.trajectory.columns,
                                  streamBytes(w.out));
          },
          [](const py::tuple& t) {
            if (t.size() != 5 || !py::isinstance<py::str>(t[0]) || t[0].cast<std::string>() != kResultPickle)
              throw py::value_error(std::string("pickle: not a ") + kResultPickle + " state");
            PyResult r;
            r.scenario_name = t[1].cast<std::string>();
            r.r.failure = t[2].cast<std::string>();
            r.r.trajectory.columns = t[3].cast<std::vector<std::string>>();
            const std::vector<double> v = streamOf(t[4].cast<py::bytes>());
            StreamReader rd{v.data(), v.data() + v.size()};
            rd(r.r.completed), rd(r.r.failure_time), rd(r.r.trajectory.values), visitMetrics(rd, r.r.metrics);
            rd(r.r.steps), rd(r.r.evaluations), rd(r.r.rejected), rd(r.r.wall_time_s);
            if (rd.p != rd.end) throw py::value_error("pickle: the Result state is longer than this build's");
            return r;
          }))
      .def("__repr__", [](const PyResult& r) {
        return "<snakesim.Result " + r.scenario_name + (r.r.completed ? " completed" : " STOPPED: " + r.r.failure) +
               ", " + std::to_string(r.r.trajectory.rows()) + " rows>";
      });
  m.def("_run", &runPy, py::arg("scenario"), py::arg("progress"));

  // ---- sweep and keys ----------------------------------------------------------
  m.def(
      "_sweep",
      [](const py::object& scenario, const py::dict& grid, const py::dict& set, int jobs, const py::object& progress) {
        if (jobs < 0) throw py::value_error("jobs: expected an int >= 0 (0 = all cores), got " + std::to_string(jobs));
        if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
          throw py::type_error("progress: expected None or a callable taking the fraction done");
        std::vector<GridAxis> axes = gridOf(grid);
        std::vector<Override> ovs = overridesOf(set, "--set");
        // runSweep's checks (each grid value before any case; combinations as
        // their cases run), writing nothing
        SweepOptions opt;
        opt.grid = axes;
        opt.overrides = ovs;
        opt.jobs = jobs;
        // the share of the cases done, called with the GIL from the thread that runs the sweep
        if (!progress.is_none())
          opt.progress.fraction = [&progress](double f) {
            py::gil_scoped_acquire acquire;
            progress(f);
          };
        SweepResult res;
        if (py::isinstance<py::str>(scenario) || py::hasattr(scenario, "__fspath__")) {
          const std::string path = py::str(py::module_::import("os").attr("fspath")(scenario));
          res = runStudy([&] { return runSweep(path, opt); });
        } else {
          // a Scenario: its resolved YAML, each case made from it with the case's values
          const Scenario& sc = scenario.cast<const Scenario&>();
          const std::string text = resolvedYaml(sc);
          const std::string file = sc.file.empty() ? sc.name : sc.file;
          res = runStudy([&] { return runSweepText(text, file, opt); });
        }
        return sweepTable(axes, res.case_values, res.cases);
      },
      py::arg("scenario"), py::arg("grid"), py::arg("set"), py::arg("jobs"), py::arg("progress") = py::none());

  m.def(
      "_taguchi",
      [](const std::string& path, const std::vector<std::string>& factors, const std::string& response,
         const std::string& goal, std::optional<double> target, const std::string& array, const py::dict& set,
         int jobs, const std::string& out, const std::string& mode, const std::vector<std::string>& pool) {
        if (jobs < 0) throw py::value_error("jobs: expected an int >= 0 (0 = all cores), got " + std::to_string(jobs));
        if (goal != "smaller" && goal != "larger" && goal != "nominal")
          throw py::value_error("goal: expected 'smaller', 'larger' or 'nominal', got '" + goal + "'");
        TaguchiOptions opt;
        opt.overrides = overridesOf(set, "--set");
        for (const auto& f : factors) opt.factors.push_back(parseFactor(f));
        opt.response = response;
        opt.goal = goal == "larger" ? SnGoal::Larger : goal == "nominal" ? SnGoal::Nominal : SnGoal::Smaller;
        opt.target = target;
        opt.array = array;
        opt.pool = pool;
        opt.out_dir = out;
        opt.jobs = jobs;
        opt.folder_mode = folderModeOf(mode);
        const TaguchiResult res = runStudy([&] { return runTaguchi(path, opt); });
        py::dict d;
        d["analysed"] = res.analysed;
        d["analysis_note"] = res.analysis_note;
        d["completed"] = res.run.completed;
        d["failed"] = res.run.failed;
        d["resumed"] = res.run.resumed;
        d["runs"] = res.array.runs();
        d["cases"] = res.design.cases();
        d["confirmation_completed"] = res.confirmation.completed;
        d["confirmation_failure"] = res.confirmation.failure;
        return d;
      },
      py::arg("path"), py::arg("factors"), py::arg("response"), py::arg("goal"), py::arg("target"),
      py::arg("array"), py::arg("set"), py::arg("jobs"), py::arg("out"), py::arg("mode"), py::arg("pool"));
  m.def(
      "_search",
      [](const std::string& path, const std::string& key, double lo, double hi, double tol, const std::string& maximise,
         const std::string& minimise, const py::dict& set, const std::string& out, const std::string& mode) {
        SearchOptions o = searchOptionsOf(maximise, minimise, set, out, mode);
        o.key = parseOverride(key + "=0", "--key").key;
        if (!std::isfinite(lo) || !std::isfinite(hi))
          throw InputError("--bracket", 0, "", "expected a,b (two numbers); got '" + formatNumber(lo) + "," +
                                                   formatNumber(hi) + "'");
        o.bracket_lo = lo;
        o.bracket_hi = hi;
        o.tol = tol;
        const SearchResult res = runStudy([&] { return runGoldenSectionSearch(path, o); });
        // a bracket without an interior optimum: status["bracketed"] False, and
        // snakesim.search raises InputError once it has read the evaluations back
        return searchOutcome(res);
      },
      py::arg("path"), py::arg("key"), py::arg("lo"), py::arg("hi"), py::arg("tol"), py::arg("maximise"),
      py::arg("minimise"), py::arg("set"), py::arg("out"), py::arg("mode"));
  m.def(
      "_optimise",
      [](const std::string& path, const std::vector<std::string>& keys, const std::string& method,
         const std::vector<std::string>& constraints, int budget, unsigned long seed, const std::string& maximise,
         const std::string& minimise, const py::dict& set, const std::string& out, const std::string& mode) {
        SearchOptions o = searchOptionsOf(maximise, minimise, set, out, mode);
        const auto mth = optimiseMethodByName(method);
        if (!mth) throw InputError("--method", 0, method, "unknown method; one of bobyqa, neldermead, cobyla, crs2, isres");
        o.method = *mth;
        for (const auto& k : keys) o.keys.push_back(parseKeyBounds(k));
        for (const auto& c : constraints) o.constraints.push_back(parseConstraint(c));
        o.budget = budget;
        o.seed = seed;
        const SearchResult res = runStudy([&] { return runOptimisation(path, o); });
        return searchOutcome(res);
      },
      py::arg("path"), py::arg("keys"), py::arg("method"), py::arg("constraints"), py::arg("budget"), py::arg("seed"),
      py::arg("maximise"), py::arg("minimise"), py::arg("set"), py::arg("out"), py::arg("mode"));

  m.def("_keys", [] {
    py::list out;
    for (const KeyRow& r : scenarioKeys()) {
      py::dict d;
      d["key"] = r.key;
      d["when"] = r.when;
      d["type"] = r.type;
      d["unit"] = r.unit;
      d["default"] = r.default_value;
      d["meaning"] = r.meaning;
      d["source"] = r.source;
      out.append(d);
    }
    return out;
  });

  // ---- Model and Data ------------------------------------------------------------
  py::class_<Model>(m, "Model",
                    "Parameters of the planar tree (bodies, joints, inertias; never written by the dynamics). Get it "
                    "from System(scenario).model. The arrays are copies.")
      .def_readonly("nbody", &Model::nbody, "number of bodies (3 virtual base bodies, links, rotors)")
      .def_readonly("nv", &Model::nv, "number of dofs = positions = velocities (x, y, heading, then joints, rotors)")
      .def_readonly("nlink", &Model::nlink, "number of links")
      .def_readonly("na", &Model::na, "number of first-order states (force laws, controller) in Data.act")
      .def_property_readonly("njoint", &Model::njoint, "number of joints (nlink - 1)")
      .def_property_readonly("total_mass", &Model::totalMass, "total mass (kg)")
      .def_property_readonly("total_length", &Model::totalLength, "total length of the links (m)")
      .def_readonly("g", &Model::g, "magnitude of gravity (m/s^2)")
      .def_property_readonly("plane", [](const Model& mo) { return mo.plane == Plane::kVertical ? "vertical" : "horizontal"; },
                             "'horizontal' or 'vertical'")
      .def_property_readonly("mass", [](const Model& mo) { return copyOf(mo.mass); }, "(nbody,) body masses (kg), a copy")
      .def_property_readonly("inertia_com", [](const Model& mo) { return copyOf(mo.inertia_com); },
                             "(nbody,) rotational inertia about each body's CoM (kg m^2), a copy")
      .def_property_readonly("link_length", [](const Model& mo) { return copyOf(mo.link_length); },
                             "(nlink,) link lengths (m), a copy")
      .def_property_readonly("link_body", [](const Model& mo) { return mo.link_body; }, "body index of each link (list)")
      .def_property_readonly("joint_dof", [](const Model& mo) { return mo.joint_dof; },
                             "dof index of the joint between link i and i+1 (list, njoint)")
      .def_property_readonly("body_name", [](const Model& mo) { return mo.body_name; }, "body names (list)")
      .def("__repr__", [](const Model& mo) {
        return "<snakesim.Model " + std::to_string(mo.nlink) + " links, nbody " + std::to_string(mo.nbody) + ", nv " +
               std::to_string(mo.nv) + ", na " + std::to_string(mo.na) + ">";
      });

  py::class_<Data>(m, "Data",
                   "State, inputs, stage outputs and workspace for one Model. Array attributes are NumPy views of the "
                   "Data's memory (no copy): writing data.q[3] = 0.1 changes the state; assigning data.q = array "
                   "copies into it after checking dtype float64 and shape. A Data keeps a copy of the state its "
                   "outputs were made for, so step() sees any write to the state (stage_current). Pickles and "
                   "copies with every array.")
      .def(py::init([](const Model& mo) { return Data(mo); }), py::arg("model"),
           "A Data sized for the model (all zeros, time 0). System.initial_data() puts it in the scenario's initial state.")
      .def_readwrite("time", &Data::time, "simulated time (s)")
#define SNAKESIM_VEC(field, doc)                                                                        \
  .def_property(                                                                                        \
      #field, [](py::object self) { return vectorView(self.cast<Data&>().field, self); },               \
      [](Data& d, const py::handle& a) {                                                                \
        assignVector(d.field, a, #field);                                                               \
        writtenByHand(d);                                                                               \
      },                                                                                                \
      doc)
      SNAKESIM_VEC(q, "(nv,) float64 view: x, y (m), heading of link 0 (rad), then joint angles (rad)")
      SNAKESIM_VEC(v, "(nv,) float64 view: rates of q (m/s, rad/s)")
      SNAKESIM_VEC(act, "(na,) float64 view: first-order states of force laws and controllers")
      SNAKESIM_VEC(qacc, "(nv,) float64 view: accelerations (m/s^2, rad/s^2), written by aba() and forward()")
      SNAKESIM_VEC(act_dot, "(na,) float64 view: rates of act, written by System.forward()")
      SNAKESIM_VEC(qfrc_actuator, "(nv,) float64 view: generalised actuator forces (N m at joints)")
      SNAKESIM_VEC(qfrc_passive, "(nv,) float64 view: springs and dampers between dofs (N m)")
#undef SNAKESIM_VEC
      .def_property_readonly(
          "M", [](py::object self) { return matrixView(self.cast<Data&>().M, self); },
          "(nv, nv) float64 view (Fortran order) of the mass matrix (kg, kg m, kg m^2), written by crba()")
      .def_property_readonly("nv", [](const Data& d) { return d.q.size(); }, "number of dofs")
      .def_property_readonly("na", [](const Data& d) { return d.act.size(); }, "number of entries of act")
      .def_property_readonly("stage_current", [](const Data& d) { return stageCurrent(d); },
                             "True when the stage outputs (qacc, act_dot, ...) are those of the state (time, q, v, "
                             "act) as the last step() or initial_data() left them; False once any of these was "
                             "written (then the next step() recomputes them first)")
      // every array (model/data.hpp), so a copy or an unpickled Data is the same Data
      .def("__copy__", [](const Data& d) { return Data(d); })
      .def("__deepcopy__", [](const Data& d, const py::dict&) { return Data(d); }, py::arg("memo"))
      .def(py::pickle(
          [](Data& d) {
            StreamWriter w;
            visitData(w, d);
            return py::make_tuple(kDataPickle, streamBytes(w.out));
          },
          [](const py::tuple& t) {
            if (t.size() != 2 || !py::isinstance<py::str>(t[0]) || t[0].cast<std::string>() != kDataPickle)
              throw py::value_error(std::string("pickle: not a ") + kDataPickle + " state");
            const std::vector<double> v = streamOf(t[1].cast<py::bytes>());
            Data d(0, 0, 0);
            StreamReader rd{v.data(), v.data() + v.size()};
            visitData(rd, d);
            if (rd.p != rd.end) throw py::value_error("pickle: the Data state is longer than this build's");
            return d;
          }))
      .def("__repr__", [](const Data& d) {
        return "<snakesim.Data nv " + std::to_string(d.q.size()) + ", na " + std::to_string(d.act.size()) +
               ", time " + std::to_string(d.time) + " s>";
      });

  // ---- System ------------------------------------------------------------------
  py::class_<PySystem>(m, "System",
                       "The multibody system of a scenario (buildSystem): compiled model, force elements, gait and "
                       "controller. forward(data) is the right-hand side; snakesim.step advances a Data.")
      .def(py::init([](const Scenario& sc) {
             auto s = std::make_unique<PySystem>();
             s->scenario = sc;
             s->system = buildSystem(sc);
             s->integrator = makeIntegrator(sc.integrator, *s->system);
             return s;
           }),
           py::arg("scenario"),
           "Builds the system of a scenario. For model: control_oriented it is the chain only (snakesim.run runs "
           "paper 001's control-oriented model itself).")
      .def_property_readonly(
          "model", [](const PySystem& s) -> const Model& { return s.system->model(); },
          py::return_value_policy::reference_internal, "the compiled Model (a reference, kept alive by the System)")
      .def_property_readonly("scenario", [](const PySystem& s) { return s.scenario; }, "the scenario (a copy)")
      .def_property_readonly("trajectory_columns", [](const PySystem& s) { return s.system->trajectoryColumns(); },
                             "the columns run() records")
      .def("make_data", [](const PySystem& s) { return s.system->makeData(); },
           "A Data sized for this system (zeros, time 0).")
      .def(
          "initial_data",
          [](const PySystem& s) {
            Data d = initialData(s.scenario, *s.system);
            // what simulate() starts from: forward(), then the first accepted step
            prepareState(*s.system, d, true);
            return d;
          },
          "The Data run() starts from: the scenario's initial state (initial.pose, initial.joints, "
          "initial.base_velocity) at t = 0 with forward() evaluated and accepted there (event memory), so that step() "
          "from it gives run()'s trajectory bit for bit.")
      .def(
          "check", [](const PySystem& s, const Data& d) { checkSystemData(s, d); }, py::arg("data"),
          "Raises ValueError naming the first array of data whose size does not fit this System (a Data of another "
          "System), with both sizes; returns None when every array fits. Every call that takes a Data checks it.")
      .def(
          "forward",
          [](const PySystem& s, Data& d) {
            checkSystemData(s, d);
            s.system->forward(d);
            writtenByHand(d);
          },
          py::arg("data"),
          "The right-hand side at data.time, q, v, act: kinematics, force elements, gait reference, controller, "
          "accelerations. Writes data.qacc (m/s^2, rad/s^2), data.act_dot and the stage outputs; allocates nothing. "
          "The next step() makes the outputs current again itself (forward and the accepted step, as run()).")
      .def("__repr__", [](const PySystem& s) { return "<snakesim.System " + describeScenario(s.scenario) + ">"; });

  m.def(
      "step",
      [](PySystem& s, Data& d, double dt, int steps) {
        checkSystemData(s, d);
        if (s.scenario.water.control_oriented)
          throw py::value_error(
              "step: this System is the chain of a `model: control_oriented` scenario; run() simulates paper 001's "
              "control-oriented model instead, which step() does not advance");
        if (!(dt > 0.0)) throw py::value_error("dt: expected a step > 0 (s), got " + std::to_string(dt));
        if (steps < 1) throw py::value_error("steps: expected an int >= 1, got " + std::to_string(steps));
        double taken = 0.0;
        bool interrupted = false;
        auto advance = [&](bool check_signals) {
          std::lock_guard<std::mutex> lock(s.integrator_mutex);
          // a state written since its outputs were made (or a new Data): the
          // outputs as simulate() makes them before its first step, and a fresh
          // integrator (a new run from this state)
          const bool fresh = prepareState(*s.system, d);
          if (fresh || d.stage.serial != s.stepped_serial) s.integrator = makeIntegrator(s.scenario.integrator, *s.system);
          auto last_check = std::chrono::steady_clock::now();
          for (int i = 0; i < steps; ++i) {
            taken += s.integrator->step(*s.system, d, dt);
            s.system->acceptStep(d);  // event updates (data.memory), as simulate() does
            // Ctrl-C: looked at every 20 ms, after a whole step (the Data stays a consistent state)
            if (check_signals && (i & 63) == 63 && i + 1 < steps &&
                std::chrono::steady_clock::now() - last_check > std::chrono::milliseconds(20)) {
              last_check = std::chrono::steady_clock::now();
              py::gil_scoped_acquire acquire;
              if (PyErr_CheckSignals() != 0) {
                interrupted = true;
                break;
              }
            }
          }
          markStageCurrent(d);
          d.stage.serial = ++g_stage_serial;
          s.stepped_serial = d.stage.serial;
        };
        if (steps > 1) {
          {
            py::gil_scoped_release release;
            advance(true);
          }
          if (interrupted) throw py::error_already_set();  // KeyboardInterrupt, data at the last whole step
        } else {
          advance(false);
        }
        return taken;
      },
      py::arg("system"), py::arg("data"), py::arg("dt"), py::arg("steps") = 1,
      "step(system, data, dt, steps=1) -> float\n\n"
      "Advances data by `steps` steps of at most dt (s) each with the scenario's integrator (integrator.method; the "
      "integrator of makeIntegrator, one per System). Returns the simulated time advanced (s). A fixed-step method "
      "takes dt exactly. When the state (time, q, v, act) was written since the last step (or data is new, or its "
      "outputs were overwritten by forward, aba, ...), it first makes the outputs those of the state as run() does "
      "before its first step (forward and the accepted step) and starts the integrator afresh, so stepping by hand "
      "from system.initial_data() gives run()'s states bit for bit. The GIL is released when steps > 1, and "
      "Ctrl-C then stops it after the step in progress (KeyboardInterrupt; data holds the last whole step). "
      "Allocates nothing unless it starts the integrator afresh.");

  static const char* const kFkDoc =
      "forward_kinematics(model, data)\n--\n\nPosition and velocity stage from data.q, data.v: body poses and "
      "twists. O(nbody). Needed before aba, rnea, crba. Writes into data; allocates nothing; the GIL is kept (a call "
      "takes about a microsecond).";
  static const char* const kAbaDoc =
      "aba(model, data)\n--\n\nForward dynamics by the articulated-body algorithm, O(nbody) (paper 003 eqs "
      "26-33): accelerations (m/s^2, rad/s^2) from tau = data.qfrc_actuator + data.qfrc_passive (N m) at data.q, "
      "data.v. Needs forward_kinematics. Writes data.qacc in place; returns None (read data.qacc, a view: returning "
      "a new view each call would cost about 1 us). Allocates nothing; the GIL is kept (a call takes about 2 us).";
  m.def(
      "forward_kinematics",
      [](const Model& mo, Data& d) {
        checkData(mo, d);
        forwardKinematics(mo, d);
        writtenByHand(d);
      },
      py::arg("model"), py::arg("data"), kFkDoc);
  m.def(
      "aba",
      [](const Model& mo, Data& d) {
        checkData(mo, d);
        aba(mo, d);
        writtenByHand(d);
      },
      py::arg("model"), py::arg("data"), kAbaDoc);
  {
    // the fast call path (see fastEngineCall): plain vectorcall functions named aba and forward_kinematics
    g_model_type = reinterpret_cast<PyTypeObject*>(py::type::of<Model>().ptr());
    g_data_type = reinterpret_cast<PyTypeObject*>(py::type::of<Data>().ptr());
    // the pybind11 bindings just defined (named aba and forward_kinematics, so their errors say so) become the
    // checked path, kept as _aba and _forward_kinematics
    m.attr("_aba") = m.attr("aba");
    m.attr("_forward_kinematics") = m.attr("forward_kinematics");
    g_fast_aba = {&abaCall, py::object(m.attr("_aba")).release().ptr()};
    g_fast_fk = {&forwardKinematicsCall, py::object(m.attr("_forward_kinematics")).release().ptr()};
    // static storage: the method definitions live as long as the functions made from them
    static PyMethodDef aba_def{"aba", reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&fastAba)),
                               METH_FASTCALL | METH_KEYWORDS, kAbaDoc};
    static PyMethodDef fk_def{"forward_kinematics",
                              reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&fastForwardKinematics)),
                              METH_FASTCALL | METH_KEYWORDS, kFkDoc};
    py::object module_name = m.attr("__name__");
    m.attr("aba") = py::reinterpret_steal<py::object>(PyCFunction_NewEx(&aba_def, nullptr, module_name.ptr()));
    m.attr("forward_kinematics") =
        py::reinterpret_steal<py::object>(PyCFunction_NewEx(&fk_def, nullptr, module_name.ptr()));
  }
  m.def(
      "rnea",
      [](const Model& mo, Data& d, const py::handle& qacc) {
        checkData(mo, d);
        const py::array_t<double> a = checkedVector(qacc, "qacc", mo.nv);
        Eigen::VectorXd qa = Eigen::Map<const Eigen::VectorXd>(a.data(), mo.nv);
        Eigen::VectorXd tau(mo.nv);
        rnea(mo, d, qa, tau);
        writtenByHand(d);
        py::array_t<double> out(mo.nv);
        std::copy(tau.data(), tau.data() + mo.nv, out.mutable_data());
        return out;
      },
      py::arg("model"), py::arg("data"), py::arg("qacc"),
      "rnea(model, data, qacc) -> tau\n\nInverse dynamics (recursive Newton-Euler): tau = M(q) qacc + b(q, v) with "
      "gravity (N, N m). qacc: float64 array (nv,) (m/s^2, rad/s^2). Needs forward_kinematics. Returns a new array "
      "(nv,) (copies qacc in and tau out).");
  m.def(
      "crba",
      [](const Model& mo, py::object data) {
        Data& d = data.cast<Data&>();
        checkData(mo, d);
        crba(mo, d);
        writtenByHand(d);
        return matrixView(d.M, data);
      },
      py::arg("model"), py::arg("data"),
      "crba(model, data) -> data.M\n\nJoint-space mass matrix (nv, nv) by the composite-rigid-body algorithm, rigid "
      "plus added inertia (kg, kg m, kg m^2). Needs forward_kinematics. Returns data.M (a view, no copy).");
  m.def(
      "kinetic_energy",
      [](const Model& mo, const Data& d) {
        checkData(mo, d);
        return kineticEnergy(mo, d);
      },
      py::arg("model"), py::arg("data"), "Kinetic energy of the bodies plus added inertia (J). Needs forward_kinematics.");
  m.def(
      "center_of_mass",
      [](const Model& mo, const Data& d) {
        checkData(mo, d);
        const Vec2 c = centerOfMass(mo, d);
        return py::make_tuple(c.x(), c.y());
      },
      py::arg("model"), py::arg("data"), "Centre of mass (x, y) of the robot in world axes (m). Needs forward_kinematics.");

  m.def(
      "_time_aba",
      [](const Model& mo, Data& d, long calls) {
        // bench/python_bench.py: the same aba loop in C++, for the Python call's own share
        checkData(mo, d);
        const auto t0 = std::chrono::steady_clock::now();
        for (long i = 0; i < calls; ++i) aba(mo, d);
        writtenByHand(d);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / static_cast<double>(calls);
      },
      py::arg("model"), py::arg("data"), py::arg("calls"),
      "Seconds per aba(model, data) call in a C++ loop (for bench/python_bench.py).");

  // ---- force laws ------------------------------------------------------------------
  m.def(
      "muscle_force",
      py::vectorize([](double length, double pressure) { return muscleForce(MuscleForceModel{}, length, pressure); }),
      py::arg("length"), py::arg("pressure"),
      "muscle_force(length, pressure) -> tension (N)\n\nPaper 003 eq 37 with its fitted coefficients (eqs 35-36): "
      "the tension (N, >= 0) of a pneumatic muscle at length (m) and gauge pressure (Pa). NumPy arrays broadcast "
      "(float64 result); pressures above 210 kPa are clamped, below 1 kPa the muscle is deflated (0 N).");
  // ---- convergence (python/snakesim/_convergence.py; studies/convergence.hpp) ------
  m.def(
      "_convergence",
      [](const std::string& path, const std::vector<std::string>& metrics, const std::string& ladder,
         std::optional<double> dt, std::optional<double> rtol, int rungs, double tol, std::optional<double> floor,
         const std::string& reference, const py::dict& set, int jobs, const std::string& out, const std::string& mode) {
        ConvergenceOptions o;
        o.overrides = overridesOf(set, "--set");
        for (const auto& m : metrics) metricIndex(m, "--metrics");
        o.metrics = metrics;
        if (!ladder.empty() && ladder != "dt" && ladder != "rtol")
          throw InputError("--ladder", 0, ladder, "expected 'dt' or 'rtol'");
        if (!ladder.empty()) o.ladder = ladder == "dt" ? LadderKind::kStep : LadderKind::kTolerance;
        // a start given for the other ladder is refused, as the CLI does
        if (dt && rtol) throw InputError("--dt", 0, "", "give dt or rtol, not both");
        if (dt && o.ladder == LadderKind::kTolerance) throw InputError("--dt", 0, "", "is the start of a dt ladder");
        if (rtol && o.ladder == LadderKind::kStep) throw InputError("--rtol", 0, "", "is the start of an rtol ladder");
        if (dt) {
          if (!o.ladder) o.ladder_option = "--dt";
          o.ladder = LadderKind::kStep;
          o.start = dt;
        }
        if (rtol) {
          if (!o.ladder) o.ladder_option = "--rtol";
          o.ladder = LadderKind::kTolerance;
          o.start = rtol;
        }
        o.rungs = rungs;
        o.tol = tol;
        if (floor) o.floor = *floor;
        o.reference_dir = reference;
        o.jobs = jobs;
        o.out_dir = out;
        o.folder_mode = folderModeOf(mode);
        ConvergenceResult res;
        {
          py::gil_scoped_release release;
          res = runConvergence(path, o);
        }
        py::dict d;
        d["method"] = res.method;
        d["ladder"] = ladderName(res.ladder);
        d["cheapest"] = res.analysis.cheapest;
        d["note"] = res.note;
        d["resumed"] = res.resumed;
        return d;
      },
      py::arg("path"), py::arg("metrics"), py::arg("ladder"), py::arg("dt"), py::arg("rtol"), py::arg("rungs"),
      py::arg("tol"), py::arg("floor"), py::arg("reference"), py::arg("set"), py::arg("jobs"), py::arg("out"),
      py::arg("mode"));
}
