// pendular._core.Simulation: a dem scene run from Python, in pieces (a number of steps, or to the
// end of the current stage), with the state read between pieces and the suction changed.
// The same Runner as `dem run`: the same bits for the same scene and thread count.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/capillary_measure.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"

namespace py = pybind11;

namespace {

/// A read-only (n, 3) float64 copy of a per-sphere vector field: the engine may reorder or
/// reallocate its arrays at the next step, so no view into them outlives the call.
py::array_t<double> vec3_array(const std::vector<dem::Vec3>& v) {
  py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  double* p = out.mutable_data();
  for (std::size_t k = 0; k < v.size(); ++k) {
    p[3 * k] = v[k].x;
    p[3 * k + 1] = v[k].y;
    p[3 * k + 2] = v[k].z;
  }
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

py::array_t<double> read_only(std::vector<double> v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()), v.data());
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

class Simulation {
 public:
  Simulation(const std::string& scene_text, const std::string& source, const std::string& workdir,
             int threads, bool progress) {
    dem::Scene scene = dem::parse_scene(scene_text, source);
    dem::RunOptions options;
    options.output_dir = workdir;
    options.threads = threads;
    options.progress = progress;
    options.write_files = false;
    options.keep_rows = true;
    runner_ = std::make_unique<dem::Runner>(std::move(scene), options);
  }

  /// Runs `steps` steps (< 0: to the end of every stage), or to the end of the current stage.
  bool run(std::int64_t steps, bool stage) {
    py::gil_scoped_release release;
    runner_->set_stop_after_steps(steps);
    runner_->set_stop_at_stage_end(stage);
    return runner_->run();
  }

  py::dict series_row() const {
    const std::vector<double> values = runner_->current_row();
    py::dict out;
    const auto& columns = runner_->columns();
    for (std::size_t k = 0; k < columns.size(); ++k) out[py::str(columns[k].name)] = values[k];
    return out;
  }

  py::tuple series() const {
    std::vector<std::string> names;
    for (const auto& c : runner_->columns()) names.push_back(c.name);
    const auto& rows = runner_->rows();
    py::array_t<double> values(
        {static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(names.size())});
    double* p = values.mutable_data();
    for (const auto& r : rows)
      for (double v : r) *p++ = v;
    return py::make_tuple(names, values);
  }

  py::dict bridges() const {
    const std::vector<dem::BridgeSample> b = runner_->evaluate_bridges();
    const dem::Interactions& in = runner_->simulation().interactions();
    const std::size_t n = b.size();
    py::array_t<std::uint32_t> first(static_cast<py::ssize_t>(n)),
        second(static_cast<py::ssize_t>(n));
    std::vector<double> force(n), volume(n), gap(n), delta1(n), delta2(n);
    for (std::size_t k = 0; k < n; ++k) {
      first.mutable_data()[k] = b[k].first;
      second.mutable_data()[k] = b[k].second;
      force[k] = in.state[b[k].pair].bridge_force;
      const double r1 = b[k].r1;
      volume[k] = b[k].ok ? b[k].q.volume * r1 * r1 * r1 : std::nan("");
      gap[k] = b[k].gap * r1;
      delta1[k] = b[k].ok ? b[k].q.delta1 : std::nan("");
      delta2[k] = b[k].ok ? b[k].q.delta2 : std::nan("");
    }
    py::dict out;
    out["first"] = first;
    out["second"] = second;
    out["force"] = read_only(force);
    out["volume"] = read_only(volume);
    out["gap"] = read_only(gap);
    out["delta1"] = read_only(delta1);
    out["delta2"] = read_only(delta2);
    return out;
  }

  void set_suction(double suction) { runner_->set_suction(suction); }
  bool finished() const { return runner_->finished(); }
  std::uint64_t stage() const { return runner_->protocol().stage; }
  std::size_t stage_count() const { return runner_->scene().stages.size(); }
  std::int64_t step() const { return runner_->simulation().step_count(); }
  double time() const { return runner_->simulation().time(); }
  const dem::Particles& particles() const { return runner_->simulation().particles(); }

 private:
  std::unique_ptr<dem::Runner> runner_;
};

}  // namespace

void register_dem(py::module_& m) {
  // dem::SceneError derives from std::runtime_error: a scene error is a ValueError here, as it is
  // bad input (exit code 2 in `dem run`).
  py::register_exception<dem::SceneError>(m, "SceneError", PyExc_ValueError);
  py::class_<Simulation>(m, "Simulation")
      .def(py::init<const std::string&, const std::string&, const std::string&, int, bool>(),
           py::arg("scene_text"), py::arg("source"), py::arg("workdir"), py::arg("threads"),
           py::arg("progress"))
      .def("run", &Simulation::run, py::arg("steps"), py::arg("stage"))
      .def("series_row", &Simulation::series_row)
      .def("series", &Simulation::series)
      .def("bridges", &Simulation::bridges)
      .def("set_suction", &Simulation::set_suction, py::arg("suction"))
      .def_property_readonly("finished", &Simulation::finished)
      .def_property_readonly("stage", &Simulation::stage)
      .def_property_readonly("stage_count", &Simulation::stage_count)
      .def_property_readonly("step", &Simulation::step)
      .def_property_readonly("time", &Simulation::time)
      .def_property_readonly("positions",
                             [](const Simulation& s) { return vec3_array(s.particles().position); })
      .def_property_readonly("velocities",
                             [](const Simulation& s) { return vec3_array(s.particles().velocity); })
      .def_property_readonly("forces",
                             [](const Simulation& s) { return vec3_array(s.particles().force); })
      .def_property_readonly("radii",
                             [](const Simulation& s) { return read_only(s.particles().radius); });
}
