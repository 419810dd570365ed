// pendular._core: the exact bridge solver (bridgegen) and the HDF5 tables (tables/) for Python.
//
// Every function takes flat, contiguous float64 arrays of one length (the Python layer,
// pendular/__init__.py, broadcasts and reshapes) and returns a dict of arrays under the
// project's field names plus "status" (the CLIs' status names). Bad values raise ValueError
// (std::invalid_argument) naming the parameter, the element and the allowed range, before any
// solving. Solves and lookups run without the GIL, in parallel (threads = 0: all cores).
#include <fmt/core.h>
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bridgegen/batch.hpp"
#include "bridgegen/bridge_solver.hpp"
#include "bridgegen/progress_bar.hpp"
#include "bridgegen/table_generator.hpp"
#include "pendular/threads.hpp"
#include "tables/field_mask.hpp"
#include "tables/fields.hpp"
#include "tables/interpolator.hpp"
#include "tables/table_file.hpp"
#include "tables/table_set.hpp"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

constexpr double kDegree = std::numbers::pi / 180.0;

int thread_count(int threads) {
  if (threads < 0 || threads > pendular::kMaxThreads)
    throw std::invalid_argument(
        fmt::format("threads = {} is out of range; allowed [0, {}] (0: all cores)", threads,
                    pendular::kMaxThreads));
  return threads == 0 ? omp_get_max_threads() : threads;
}

/// The inputs as spans of one length n (already broadcast by the Python layer).
struct Inputs {
  std::vector<Array> arrays;
  std::size_t n = 0;
  const double* operator[](std::size_t k) const { return arrays[k].data(); }
};

Inputs inputs(std::initializer_list<std::pair<const char*, Array>> named) {
  Inputs in;
  bool first = true;
  for (const auto& [name, a] : named) {
    if (a.ndim() != 1) throw std::invalid_argument(fmt::format("{} must be one-dimensional", name));
    if (first) in.n = static_cast<std::size_t>(a.shape(0));
    if (static_cast<std::size_t>(a.shape(0)) != in.n)
      throw std::invalid_argument(
          fmt::format("{} has {} elements, expected {}", name, a.shape(0), in.n));
    first = false;
    in.arrays.push_back(a);
  }
  return in;
}

/// "ratio = 0.5 is out of range ..." becomes "ratio[3] = 0.5 is ..." for arrays.
[[noreturn]] void rethrow_at(const std::invalid_argument& e, std::size_t index, std::size_t n) {
  if (n <= 1) throw e;
  std::string message = e.what();
  const auto eq = message.find(" = ");
  if (eq != std::string::npos) message.insert(eq, fmt::format("[{}]", index));
  throw std::invalid_argument(message);
}

/// Refuses what `bridgegen query` and `solve` refuse, naming the element: NaN, ratio, theta or
/// suction outside the solver's range, gap below -0.1 or not finite (BatchPoint::validate).
/// Inputs are ratio, theta [deg], suction, gap. A valid point the table does not cover is a
/// lookup status, not an error.
bridge::BatchPoint point_at(const Inputs& in, std::size_t k) {
  return {{in[0][k], in[1][k] * kDegree, in[2][k]}, in[3][k]};
}
void validate_points(const Inputs& in, std::size_t from = 0) {
  for (std::size_t k = from; k < in.n; ++k) {
    const bridge::BatchPoint point = point_at(in, k);
    if (point.in_range()) [[likely]]
      continue;
    try {
      point.validate();
    } catch (const std::invalid_argument& e) {
      rethrow_at(e, k, in.n);
    }
  }
}

py::array_t<double> new_array(std::size_t n) {
  return py::array_t<double>(static_cast<py::ssize_t>(n));
}

py::array status_array(const std::vector<std::string_view>& names) {
  py::list list;
  for (std::string_view s : names) list.append(py::str(s.data(), s.size()));
  return py::module_::import("numpy").attr("array")(list, "U");
}

/// One float64 array per quantity (NaN where the quantity is not known), filled by `get`.
template <class Get>
py::dict quantity_dict(std::size_t n, const Get& get) {
  py::dict out;
  for (const tables::QuantityInfo& info : tables::kQuantities) {
    py::array_t<double> a = new_array(n);
    double* p = a.mutable_data();
    for (std::size_t k = 0; k < n; ++k) p[k] = get(k, info);
    out[py::str(std::string(info.name))] = a;
  }
  return out;
}

bridge::SolverOptions solver_options(const std::string& integrator, double rel_tol,
                                     double abs_tol) {
  bridge::SolverOptions o;
  o.integrator = bridge::parse_integrator(integrator);
  o.rel_tol = rel_tol;
  o.abs_tol = abs_tol;
  o.validate();
  return o;
}

// --- solver -------------------------------------------------------------------------------

py::dict solve(const Array& ratio, const Array& theta_deg, const Array& suction, const Array& gap,
               int threads, const std::string& integrator, double rel_tol, double abs_tol) {
  const Inputs in =
      inputs({{"ratio", ratio}, {"theta", theta_deg}, {"suction", suction}, {"gap", gap}});
  const bridge::SolverOptions options = solver_options(integrator, rel_tol, abs_tol);
  const int nthreads = thread_count(threads);
  std::vector<bridge::BatchPoint> points(in.n);
  for (std::size_t k = 0; k < in.n; ++k) {
    points[k] = {{in[0][k], in[1][k] * kDegree, in[2][k]}, in[3][k]};
    try {
      points[k].validate();
    } catch (const std::invalid_argument& e) {
      rethrow_at(e, k, in.n);
    }
  }
  std::vector<bridge::BridgeResult> results;
  {
    py::gil_scoped_release release;
    results = bridge::solve_batch(points, options, nthreads);
  }
  py::dict out = quantity_dict(in.n, [&](std::size_t k, const tables::QuantityInfo& info) {
    const bridge::BridgeResult& r = results[k];
    const bool known = r.status == bridge::Status::kOk ||
                       (info.name == "rupture_gap" && r.status == bridge::Status::kNoBridge);
    return known ? r.quantities.*info.member : std::nan("");
  });
  std::vector<std::string_view> status(in.n);
  py::list reasons;
  py::array_t<long> profiles(static_cast<py::ssize_t>(in.n)), steps(static_cast<py::ssize_t>(in.n));
  py::array_t<double> drift = new_array(in.n);
  for (std::size_t k = 0; k < in.n; ++k) {
    status[k] = bridge::to_string(results[k].status);
    reasons.append(results[k].reason);
    profiles.mutable_data()[k] = results[k].stats.profiles;
    steps.mutable_data()[k] = results[k].stats.steps;
    drift.mutable_data()[k] = results[k].stats.force_drift;
  }
  out["status"] = status_array(status);
  out["reason"] = py::module_::import("numpy").attr("array")(reasons, "U");
  out["profiles"] = profiles;
  out["steps"] = steps;
  out["force_drift"] = drift;
  return out;
}

py::array_t<double> rupture_gap(const Array& ratio, const Array& theta_deg, const Array& suction,
                                int threads, const std::string& integrator, double rel_tol,
                                double abs_tol) {
  const Inputs in = inputs({{"ratio", ratio}, {"theta", theta_deg}, {"suction", suction}});
  const bridge::SolverOptions options = solver_options(integrator, rel_tol, abs_tol);
  const int nthreads = thread_count(threads);
  std::vector<bridge::BridgeParams> params(in.n);
  for (std::size_t k = 0; k < in.n; ++k) {
    params[k] = {in[0][k], in[1][k] * kDegree, in[2][k]};
    try {
      params[k].validate();
    } catch (const std::invalid_argument& e) {
      rethrow_at(e, k, in.n);
    }
  }
  py::array_t<double> out = new_array(in.n);
  double* gaps = out.mutable_data();
  {
    py::gil_scoped_release release;
    const long n = static_cast<long>(in.n);
#pragma omp parallel num_threads(nthreads)
    {
      bridge::BridgeSolver solver(options);
#pragma omp for schedule(dynamic, 4)
      for (long k = 0; k < n; ++k) {
        // The solver reports failures through its status; nothing may escape the region.
        try {
          const bridge::Rupture r = solver.rupture(params[static_cast<std::size_t>(k)]);
          gaps[k] = r.status == bridge::Status::kOk ? r.gap : std::nan("");
        } catch (...) {
          gaps[k] = std::nan("");
        }
      }
    }
  }
  return out;
}

py::dict family(double ratio, double theta_deg, double suction, int samples,
                const std::string& integrator, double rel_tol, double abs_tol) {
  const bridge::BridgeParams params{ratio, theta_deg * kDegree, suction};
  params.validate_imposed_suction();
  if (samples < bridge::BridgeSolver::kMinFamilySamples ||
      samples > bridge::BridgeSolver::kMaxFamilySamples)
    throw std::invalid_argument(
        fmt::format("samples = {} is out of range; allowed [2, 1e6]", samples));
  const bridge::SolverOptions options = solver_options(integrator, rel_tol, abs_tol);
  std::vector<bridge::FamilyPoint> points;
  {
    py::gil_scoped_release release;
    bridge::BridgeSolver solver(options);
    points = solver.family(params, samples);
  }
  const std::size_t n = points.size();
  const double fold_gap = points.empty() ? 0.0 : points.front().profile.quantities.rupture_gap;
  py::dict out = quantity_dict(n, [&](std::size_t k, const tables::QuantityInfo& info) {
    const bridge::Profile& p = points[k].profile;
    const bool known = p.status == bridge::Status::kOk || info.name == "rupture_gap";
    return known ? p.quantities.*info.member : std::nan("");
  });
  py::array_t<double> gap = new_array(n), slope = new_array(n);
  std::vector<std::string_view> branch(n), status(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bridge::Profile& p = points[k].profile;
    const bool ok = p.status == bridge::Status::kOk;
    gap.mutable_data()[k] = ok ? p.gap : std::nan("");
    slope.mutable_data()[k] = ok ? p.dgap_ddelta1 : std::nan("");
    branch[k] = ok && p.gap == fold_gap ? "fold" : points[k].stable ? "stable" : "unstable";
    status[k] = bridge::to_string(p.status);
  }
  out["gap"] = gap;
  out["dgap_ddelta1"] = slope;
  out["branch"] = status_array(branch);
  out["status"] = status_array(status);
  return out;
}

// --- tables -------------------------------------------------------------------------------

void generate_table(const std::string& path, const std::vector<double>& thetas,
                    const std::string& preset, const py::dict& overrides, int threads,
                    bool progress) {
  bridge::TableOptions o = bridge::TableOptions::preset(preset);
  o.theta_deg = thetas;
  for (const auto& [key, value] : overrides) {
    const std::string k = py::str(key);
    if (value.is_none()) continue;
    if (k == "ratio_max")
      o.ratio_max = value.cast<double>();
    else if (k == "ratio_nodes")
      o.ratio_nodes = value.cast<int>();
    else if (k == "suction_min")
      o.suction_min = value.cast<double>();
    else if (k == "suction_max")
      o.suction_max = value.cast<double>();
    else if (k == "suction_offset")
      o.suction_offset = value.cast<double>();
    else if (k == "suction_nodes")
      o.suction_nodes = value.cast<int>();
    else if (k == "gap_nodes")
      o.gap_nodes = value.cast<int>();
    else if (k == "gap_min")
      o.gap_min = value.cast<double>();
    else if (k == "overlap_factor")
      o.overlap_factor = value.cast<double>();
    else
      throw std::invalid_argument(fmt::format("generate_table() has no option '{}'", k));
  }
  o.threads = thread_count(threads);
  o.validate();
  py::gil_scoped_release release;
  std::unique_ptr<bridge::ProgressBar> bar;
  if (progress) bar = std::make_unique<bridge::ProgressBar>("pendular.generate_table");
  tables::TableSet set = bridge::generate_tables(o, [&](long done, long total) {
    if (bar) bar->update(done, total);
  });
  set.provenance.generator = "pendular (Python) generate_table";
  tables::write_table_file(path, set);
}

/// A table file with one interpolator per contact angle, built when first queried.
class Table {
 public:
  explicit Table(const std::string& path) : path_(path), set_(tables::read_table_file(path)) {
    interpolators_.resize(set_.size());
  }

  std::vector<double> thetas() const {
    std::vector<double> out;
    for (const auto& t : set_.tables()) out.push_back(t.theta() / kDegree);
    return out;
  }

  py::list ranges() {
    py::list out;
    for (std::size_t k = 0; k < set_.size(); ++k) {
      const tables::SceneRange r = interpolator(k).range();
      py::dict d;
      d["theta"] = set_.tables()[k].theta() / kDegree;
      d["ratio"] = py::make_tuple(r.ratio_min, r.ratio_max);
      d["suction"] = py::make_tuple(r.suction_min, r.suction_max);
      d["gap_min"] = set_.tables()[k].gap_min();
      out.append(d);
    }
    return out;
  }

  py::dict query(const Array& ratio, const Array& theta_deg, const Array& suction, const Array& gap,
                 const std::optional<std::vector<std::string>>& fields, int threads) {
    const Inputs in =
        inputs({{"ratio", ratio}, {"theta", theta_deg}, {"suction", suction}, {"gap", gap}});
    validate_points(in);
    tables::FieldMask mask = tables::FieldMask::all();
    if (fields) {
      if (fields->empty())
        throw std::invalid_argument(fmt::format(
            "fields = [] names no quantity; allowed: None (every quantity) or a non-empty list "
            "of names from {}",
            tables::FieldMask::all().names()));
      mask = {};
      for (std::size_t k = 0; k < fields->size(); ++k) {
        const std::optional<tables::Field> f = tables::field_from_name((*fields)[k]);
        if (!f)
          throw std::invalid_argument(
              fmt::format("fields[{}] = '{}' is not a quantity; allowed: {}", k, (*fields)[k],
                          tables::FieldMask::all().names()));
        mask = mask.with(*f);
      }
    }
    // rupture_gap belongs to the (ratio, suction) point, not to the gap: it is returned whatever
    // `fields` names (locating the point computes it anyway).
    mask = mask.with(tables::Field::kRuptureGap);
    const std::vector<std::size_t> table = table_of(in[1], in.n);
    std::vector<tables::BridgeQuantities> q(in.n);
    std::vector<tables::LookupStatus> st(in.n);
    const int nthreads = thread_count(threads);
    {
      py::gil_scoped_release release;
      const long n = static_cast<long>(in.n);
#pragma omp parallel for num_threads(nthreads) schedule(static, 1024)
      for (long k = 0; k < n; ++k) {
        const tables::Interpolator& t = *interpolators_[table[static_cast<std::size_t>(k)]];
        st[k] = t.lookup(in[0][k], in[2][k], in[3][k], mask, q[k]);
        if (st[k] == tables::LookupStatus::kNoBridge)
          t.rupture_gap(in[0][k], in[2][k], q[k].rupture_gap);
      }
    }
    py::dict out;
    for (std::size_t f = 0; f < tables::kQuantityCount; ++f) {
      const tables::QuantityInfo& info = tables::kQuantities[f];
      if (!mask.contains(tables::field_at(f))) continue;
      py::array_t<double> a = new_array(in.n);
      double* p = a.mutable_data();
      for (std::size_t k = 0; k < in.n; ++k) {
        const bool known = st[k] == tables::LookupStatus::kOk ||
                           (info.name == "rupture_gap" && st[k] == tables::LookupStatus::kNoBridge);
        p[k] = known ? q[k].*info.member : std::nan("");
      }
      out[py::str(std::string(info.name))] = a;
    }
    std::vector<std::string_view> status(in.n);
    for (std::size_t k = 0; k < in.n; ++k) status[k] = tables::status_name(st[k]);
    out["status"] = status_array(status);
    return out;
  }

  /// The force alone, through the interpolator's batched force path (NaN where no bridge).
  py::array_t<double> force(const Array& ratio, const Array& theta_deg, const Array& suction,
                            const Array& gap, int threads) {
    const Inputs in =
        inputs({{"ratio", ratio}, {"theta", theta_deg}, {"suction", suction}, {"gap", gap}});
    std::vector<std::size_t> table;
    try {
      table = table_of(in[1], in.n);
    } catch (const std::invalid_argument&) {
      validate_points(in);  // a refused point is named first, as query names it
      throw;
    }
    py::array_t<double> out = new_array(in.n);
    double* f = out.mutable_data();
    const int nthreads = thread_count(threads);
    constexpr long kChunk = 4096;
    const long n = static_cast<long>(in.n);
    const long chunks = (n + kChunk - 1) / kChunk;
    // The points are checked chunk by chunk while they are in cache (a separate pass over the
    // four arrays is a separate trip to memory); a lookup of a refused point is harmless
    // (its status says so) and its result is dropped with the error below.
    std::vector<char> refused(static_cast<std::size_t>(chunks), 0);
    const double *in_ratio = in[0], *in_theta = in[1], *in_suction = in[2], *in_gap = in[3];
    {
      py::gil_scoped_release release;
#pragma omp parallel num_threads(nthreads)
      {
        std::vector<tables::LookupStatus> st(kChunk);
#pragma omp for schedule(static)
        for (long c = 0; c < chunks; ++c) {
          const long b = c * kChunk, e = std::min(n, b + kChunk);
          bool all_in_range = true;
          for (long k = b; k < e; ++k)
            all_in_range &=
                bridge::BatchPoint{{in_ratio[k], in_theta[k] * kDegree, in_suction[k]}, in_gap[k]}
                    .in_range();
          if (!all_in_range) [[unlikely]]
            refused[static_cast<std::size_t>(c)] = 1;
          // Runs of one contact angle go through one batched call.
          for (long s = b; s < e;) {
            long t = s + 1;
            while (t < e &&
                   table[static_cast<std::size_t>(t)] == table[static_cast<std::size_t>(s)])
              ++t;
            interpolators_[table[static_cast<std::size_t>(s)]]->force(
                static_cast<int>(t - s), in[0] + s, in[2] + s, in[3] + s, f + s,
                st.data() + (s - b));
            for (long k = s; k < t; ++k)
              if (st[static_cast<std::size_t>(k - b)] != tables::LookupStatus::kOk)
                f[k] = std::nan("");
            s = t;
          }
        }
      }
    }
    const auto first = std::find(refused.begin(), refused.end(), 1);
    if (first != refused.end())
      validate_points(in, static_cast<std::size_t>(first - refused.begin()) * kChunk);
    return out;
  }

  const std::string& path() const {
    return path_;
  }

 private:
  const tables::Interpolator& interpolator(std::size_t k) {
    if (!interpolators_[k])
      interpolators_[k] = std::make_unique<tables::Interpolator>(set_.tables()[k]);
    return *interpolators_[k];
  }

  /// The table index of every point's θ (degrees); builds the interpolators needed, with the
  /// GIL held, so that the parallel lookups only read.
  std::vector<std::size_t> table_of(const double* theta_deg, std::size_t n) {
    std::vector<std::size_t> out(n);
    double last = std::nan("");
    std::size_t last_index = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!(theta_deg[k] == last)) {
        const tables::BridgeTable* t = set_.find(theta_deg[k] * kDegree, 1e-9);
        if (t == nullptr) {
          std::string available;
          for (double a : thetas())
            available += fmt::format("{}{}", available.empty() ? "" : ", ", a);
          throw std::invalid_argument(fmt::format(
              "theta{} = {} is not in the table {} (available: {} degrees)",
              n > 1 ? fmt::format("[{}]", k) : std::string(), theta_deg[k], path_, available));
        }
        last = theta_deg[k];
        last_index = static_cast<std::size_t>(t - set_.tables().data());
        interpolator(last_index);
      }
      out[k] = last_index;
    }
    return out;
  }

  std::string path_;
  tables::TableSet set_;
  std::vector<std::unique_ptr<tables::Interpolator>> interpolators_;
};

}  // namespace

void register_dem(py::module_& m);  // dem_bindings.cpp

PYBIND11_MODULE(_core, m) {
  m.doc() = "The exact Laplace-Young bridge solver and the bridge tables (C++ core of pendular).";
  // std::invalid_argument is ValueError (pybind11's default); table read errors
  // (std::runtime_error) are RuntimeError; both carry the library's message.
  m.def("solve", &solve, py::arg("ratio"), py::arg("theta"), py::arg("suction"), py::arg("gap"),
        py::arg("threads"), py::arg("integrator"), py::arg("rel_tol"), py::arg("abs_tol"));
  m.def("rupture_gap", &rupture_gap, py::arg("ratio"), py::arg("theta"), py::arg("suction"),
        py::arg("threads"), py::arg("integrator"), py::arg("rel_tol"), py::arg("abs_tol"));
  m.def("family", &family, py::arg("ratio"), py::arg("theta"), py::arg("suction"),
        py::arg("samples"), py::arg("integrator"), py::arg("rel_tol"), py::arg("abs_tol"));
  m.def("generate_table", &generate_table, py::arg("path"), py::arg("thetas"), py::arg("preset"),
        py::arg("overrides"), py::arg("threads"), py::arg("progress"));
  py::class_<Table>(m, "Table")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("thetas", &Table::thetas)
      .def_property_readonly("ranges", &Table::ranges)
      .def_property_readonly("path", &Table::path)
      .def("query", &Table::query, py::arg("ratio"), py::arg("theta"), py::arg("suction"),
           py::arg("gap"), py::arg("fields"), py::arg("threads"))
      .def("force", &Table::force, py::arg("ratio"), py::arg("theta"), py::arg("suction"),
           py::arg("gap"), py::arg("threads"));
  register_dem(m);
  // The bounds that pendular/_args.py checks before any work, from the C++ that enforces them.
  m.attr("threads_max") = pendular::kMaxThreads;
  m.attr("table_nodes") =
      py::make_tuple(bridge::TableOptions::kMinNodes, bridge::TableOptions::kMaxNodes);
  m.attr("family_samples") = py::make_tuple(bridge::BridgeSolver::kMinFamilySamples,
                                            bridge::BridgeSolver::kMaxFamilySamples);
  m.attr("field_names") = [] {
    py::list l;
    for (const auto& info : tables::kQuantities) l.append(std::string(info.name));
    return l;
  }();
}
