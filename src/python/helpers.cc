// The helpers every binding file shares (python/bindings.h), and C++ errors as Python's.
#include <cmath>
#include <filesystem>

#include "python/bindings.h"
#include "run_store/output_dir.h"
#include "spec/prepare_exploration.h"
#include "spec/spec_node.h"

namespace curious::python {

[[noreturn]] void throw_file_not_found(const std::string& message) {
  PyErr_SetString(PyExc_FileNotFoundError, message.c_str());
  throw py::error_already_set();
}

void require_path(const std::string& path, const std::string& what) {
  if (path.empty()) throw std::invalid_argument(what + ": an empty path");
  if (!std::filesystem::exists(path)) throw_file_not_found(what + " '" + path + "' does not exist");
}

void check_state(const agent::StateSpace& space, int s, const char* what) {
  if (s < 0 || s >= space.num_states()) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(s) + " out of range [0, " +
                                std::to_string(space.num_states()) + ")");
  }
}

void check_state_action(const agent::StateSpace& space, int s, int a) {
  check_state(space, s);
  if (a < 0 || a >= space.num_actions(s)) {
    throw std::invalid_argument("action " + std::to_string(a) + " out of range [0, " +
                                std::to_string(space.num_actions(s)) + ") in state " +
                                std::to_string(s));
  }
}

std::vector<double> finite_vector(const py::array_t<double, py::array::forcecast>& array,
                                  const char* what) {
  if (array.ndim() != 1) throw std::invalid_argument(std::string(what) + ": expected a 1-D array");
  std::vector<double> values(array.data(), array.data() + array.size());
  for (double x : values) {
    if (!std::isfinite(x))
      throw std::invalid_argument(std::string(what) + ": a value is not finite");
  }
  return values;
}

std::string spec_path(const std::string& experiment_or_spec) {
  const std::string path = spec::spec_source_path(experiment_or_spec);
  if (path == experiment_or_spec) require_path(path, "spec file");
  return path;
}

spec::ExperimentSpec read_spec(const std::string& experiment_or_spec,
                               const std::vector<std::pair<std::string, std::string>>& set,
                               const std::string& robots_dir) {
  return spec::load_experiment_spec(spec_path(experiment_or_spec), {set, robots_dir});
}

void bind_errors(py::module_& m) {
  static py::exception<std::runtime_error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const experiments::RunDirectoryError& e) {
      // Said in Python's terms: the keywords of curious.explore.
      const bool partial = e.remedy == experiments::RunDirectoryError::Remedy::kResumeOrOverwrite;
      const std::string message =
          std::string(e.what()) + (partial ? ": continue it with resume=True, or pass "
                                             "overwrite=True to replace it"
                                           : ": choose another out or pass overwrite=True");
      error(message.c_str());
    } catch (const spec::SpecError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::exception& e) {
      error(e.what());
    }
  });
}

}  // namespace curious::python
