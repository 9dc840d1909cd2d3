#pragma once
/// @file What the capability files of the Python module share: JSON <-> Python conversion, the
/// runner that keeps Ctrl-C working while a long computation holds no GIL, a result holder that
/// keeps a report with its CLI JSON object, and one expose_* function per capability file.
///
/// The module is a thin layer over the library's entry points (dodeca/api/*.hpp): every number it
/// returns is computed there, and the `json` attribute of every result is the object the CLI's
/// `--json` prints for the same request.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "dodeca/cancel.hpp"
#include "dodeca/config/configuration.hpp"
#include "docstrings.hpp"

namespace dodeca::python {

namespace py = pybind11;

void expose_errors(py::module_& m);
void expose_configuration(py::module_& m);
void expose_model(py::module_& m);
void expose_allocate(py::module_& m);
void expose_structure(py::module_& m);
void expose_optimize(py::module_& m);
void expose_simulate(py::module_& m);
void expose_export(py::module_& m);

/// A Python value as JSON: dict, list, tuple, str, int, float, bool and None as in `json`;
/// numpy arrays and scalars through their `tolist()`. @throws InputError naming `path` (the
/// argument, or the place inside it) for anything else.
[[nodiscard]] nlohmann::json to_json(py::handle value, const std::string& path);

/// JSON as Python values (objects as dicts, arrays as lists, null as None).
[[nodiscard]] py::object from_json(const nlohmann::json& j);

/// The value at the JSON path `keys` of `j` as a Python value (None where a key is missing).
[[nodiscard]] py::object json_at(const nlohmann::json& j, const std::vector<std::string>& keys);

/// A library report with the CLI's JSON object of it, computed once.
template <class Report>
struct Result {
  Report report;
  nlohmann::json json;
};

/// Adds the read-only attribute `name` = the CLI JSON's value at `keys` (so that the attribute
/// is exactly what `--json` prints: NaN and infinity as None).
template <class Class>
void json_attribute(Class& cls, const char* name, std::vector<std::string> keys, const char* doc) {
  cls.def_property_readonly(
      name, [keys](const typename Class::type& r) { return json_at(r.json, keys); }, doc);
}

/// Adds the attribute `json`: the CLI's JSON object as a dict.
template <class Class>
void json_dict(Class& cls, const char* doc) {
  cls.def_property_readonly(
      "json", [](const typename Class::type& r) { return from_json(r.json); }, doc);
}

/// Time between two looks at Python's signal flags while a computation runs (a Ctrl-C is taken
/// within it; a finished computation returns at once).
inline constexpr std::chrono::milliseconds kSignalPollPeriod{50};

/// Runs `fn()` on a worker thread with the GIL released. The calling thread re-acquires the GIL
/// every kSignalPollPeriod to run Python's signal handlers (PyErr_CheckSignals, which only works
/// on the main thread): when one raises (Ctrl-C: KeyboardInterrupt) it requests `cancel` and the
/// computation ends with its best so far. `interrupted` receives that Python error (else it stays
/// empty). The library's exceptions propagate from fn as usual.
template <class F>
auto run_interruptible(const CancelToken& cancel, std::optional<py::error_already_set>& interrupted, F&& fn)
    -> decltype(fn()) {
  using R = decltype(fn());
  std::packaged_task<R()> task(std::forward<F>(fn));
  std::future<R> done = task.get_future();
  {
    py::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (done.wait_for(kSignalPollPeriod) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (!interrupted && PyErr_CheckSignals() != 0) {
        interrupted.emplace();  // takes the Python error out of the interpreter's state
        cancel.request();
      }
    }
    worker.join();
  }
  return done.get();
}

/// A progress callback for a library computation that calls the Python callable `progress` with
/// the GIL held, from whichever thread reports. An exception raised by the callable requests
/// `cancel` and is kept in `error` (the first one) to be raised when the computation has ended.
class PythonProgress {
 public:
  PythonProgress(py::object progress, CancelToken cancel) : progress_(std::move(progress)), cancel_(std::move(cancel)) {}

  /// Calls the callable with `arg()` (built with the GIL held).
  template <class MakeArg>
  void operator()(MakeArg&& arg) {
    if (progress_.is_none() || cancel_.requested()) return;
    py::gil_scoped_acquire acquire;
    try {
      progress_(arg());
    } catch (py::error_already_set& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_.emplace(std::move(e));
      cancel_.request();
    }
  }

  /// Raises the callable's first exception, if any (call with the GIL held).
  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }

 private:
  py::object progress_;
  CancelToken cancel_;
  std::mutex mutex_;
  std::optional<py::error_already_set> error_;
};

/// `text` followed by a blank line and `more` (for docstrings assembled from library comments).
[[nodiscard]] std::string paragraphs(std::initializer_list<std::string> parts);

/// A docstring's parameter list: "Parameters:" and one indented "name: doc" line per entry.
[[nodiscard]] std::string parameters(std::initializer_list<std::pair<std::string, std::string>> entries);

}  // namespace dodeca::python
