#include "bridgegen/yade_export.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <system_error>

#include "pendular/threads.hpp"

namespace bridge {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;

std::string range_error(const char* name, double value, const char* range) {
  return fmt::format("{} = {} is outside the allowed range {}", name, value, range);
}

// Initial guesses of the largest pressure u_c R2/γ per ratio, those of Yade's generator (from
// L. Scholtès' files, θ = 0). A ratio between two entries takes the lower entry's guess.
struct PressureGuess {
  double ratio;
  double pressure;
};
constexpr std::array<PressureGuess, 10> kPressureGuesses{{{1.0, 1493},
                                                          {1.1, 1567},
                                                          {1.25, 1781},
                                                          {1.5, 2137},
                                                          {1.75, 2469},
                                                          {2.0, 2849},
                                                          {3.0, 4274},
                                                          {4.0, 5644},
                                                          {5.0, 6987},
                                                          {10.0, 14370}}};

double pressure_guess(double ratio) {
  double guess = kPressureGuesses.front().pressure;
  for (const PressureGuess& g : kPressureGuesses) {
    if (g.ratio <= ratio) guess = g.pressure;
  }
  return std::floor(guess);
}

// Mean filling angle [degrees] of the bridge at contact under pressure u_c R2/γ, or a negative
// value when the solver finds no stable contact bridge there.
double contact_filling_angle(BridgeSolver& solver, double ratio, double theta, double pressure) {
  const BridgeParams params{ratio, theta, pressure / ratio};
  const BridgeResult result = solver.solve(params, 0.0);
  if (result.status != Status::kOk) return -1.0;
  return 0.5 * (result.quantities.delta1 + result.quantities.delta2) / kDegree;
}

}  // namespace

void YadeExportOptions::validate() const {
  if (!(theta_deg >= 0.0 && theta_deg <= 80.0)) {
    throw std::invalid_argument(range_error("theta", theta_deg, "[0, 80] (degrees)"));
  }
  if (ratios.empty()) throw std::invalid_argument("ratios is empty: give at least one ratio");
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    if (!(ratios[i] >= 1.0 && ratios[i] <= 1000.0)) {
      throw std::invalid_argument(range_error("ratios", ratios[i], "[1, 1000] (R2/R1)"));
    }
    if (i > 0 && !(ratios[i] > ratios[i - 1])) {
      throw std::invalid_argument(
          fmt::format("ratios = {} follows {}: the ratios must increase strictly (Yade "
                      "interpolates between consecutive files)",
                      ratios[i], ratios[i - 1]));
    }
  }
  if (!(distances >= 2 && distances <= 100000)) {
    throw std::invalid_argument(range_error("distances", distances, "[2, 100000]"));
  }
  if (!(pressures >= 3 && pressures <= 100000)) {
    throw std::invalid_argument(range_error("pressures", pressures, "[3, 100000]"));
  }
  if (!(first_pressure > 0.0 && first_pressure <= 1.0)) {
    throw std::invalid_argument(
        range_error("first_pressure", first_pressure, "(0, 1] (u_c R2/gamma)"));
  }
  if (!(contact_filling_angle > 0.0 && contact_filling_angle <= 45.0)) {
    throw std::invalid_argument(
        range_error("contact_filling_angle", contact_filling_angle, "(0, 45] (degrees)"));
  }
  if (suffix.find('/') != std::string::npos) {
    throw std::invalid_argument("suffix = '" + suffix + "' must not contain '/'");
  }
  if (!(threads >= 0 && threads <= pendular::kMaxThreads)) {
    throw std::invalid_argument(
        range_error("threads", threads, fmt::format("[0, {}]", pendular::kMaxThreads).c_str()));
  }
  solver.validate();
}

YadeRow to_yade_row(const tables::BridgeQuantities& q, double ratio, double distance,
                    double pressure) {
  const double r2 = ratio * ratio;
  YadeRow row;
  row.distance = distance;
  row.pressure = pressure;
  row.volume = q.volume / (r2 * ratio);
  row.force = q.force / (2.0 * kPi * ratio);
  row.delta1 = q.delta1 / kDegree;
  row.delta2 = q.delta2 / kDegree;
  // μ_Snw = ∫ (δ − n⊗n) dS: ∫ n⊗n dS = area − μ_Snw, component by component.
  row.nn11 = (q.area_nw - q.mu_snw_transverse) / r2;
  row.nn33 = (q.area_nw - q.mu_snw_axial) / r2;
  return row;
}

YadeGrid yade_grid(double ratio, const YadeExportOptions& options, BridgeSolver& solver) {
  const double theta = options.theta_deg * kDegree;
  YadeGrid grid;
  grid.ratio = ratio;

  const Rupture fold = solver.rupture({ratio, theta, 0.0});
  if (fold.status != Status::kOk) {
    throw std::runtime_error(
        fmt::format("r = {}, theta = {}: no rupture found at zero pressure: {}", ratio,
                    options.theta_deg, fold.reason));
  }
  grid.rupture_distance = fold.gap / ratio;
  grid.distances.resize(static_cast<std::size_t>(options.distances));
  for (int i = 0; i < options.distances; ++i) {
    grid.distances[static_cast<std::size_t>(i)] =
        grid.rupture_distance * i / (options.distances - 1);
  }
  grid.distances.back() = grid.rupture_distance;

  // The generator's search: its guess, then ×1.2 rounded down while the contact bridge is
  // wetter than the target; it stops early when no contact bridge exists at the next value.
  double pressure = pressure_guess(ratio);
  double angle = contact_filling_angle(solver, ratio, theta, pressure);
  if (angle < 0.0) {
    throw std::runtime_error(
        fmt::format("r = {}, theta = {}: no stable contact bridge at the initial pressure {}",
                    ratio, options.theta_deg, pressure));
  }
  while (angle > options.contact_filling_angle) {
    const double next = std::floor(1.2 * pressure);
    if (!(next / ratio <= 1e5)) break;  // the solver's suction range
    const double next_angle = contact_filling_angle(solver, ratio, theta, next);
    if (next_angle < 0.0) break;
    pressure = next;
    angle = next_angle;
  }
  grid.max_pressure = pressure;
  grid.contact_filling_angle = angle;

  const int n = options.pressures;
  grid.pressures.resize(static_cast<std::size_t>(n));
  grid.pressures[0] = 0.0;
  const double a = options.first_pressure;
  const double log_step = std::log10(pressure / a) / (n - 2);
  for (int k = 1; k < n; ++k) {
    grid.pressures[static_cast<std::size_t>(k)] = a * std::pow(10.0, (k - 1) * log_step);
  }
  grid.pressures.back() = pressure;
  return grid;
}

std::vector<YadeFile> export_yade(const YadeExportOptions& options,
                                  const ProgressCallback& progress) {
  options.validate();
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const double theta = options.theta_deg * kDegree;
  const long files = static_cast<long>(options.ratios.size());
  std::vector<YadeFile> out(options.ratios.size());

  // Grids: one task per ratio.
  std::vector<std::string> errors(out.size());
#pragma omp parallel num_threads(threads)
  {
    BridgeSolver solver(options.solver);
#pragma omp for schedule(dynamic, 1)
    for (long f = 0; f < files; ++f) {
      try {
        out[static_cast<std::size_t>(f)].grid =
            yade_grid(options.ratios[static_cast<std::size_t>(f)], options, solver);
      } catch (const std::exception& e) {
        errors[static_cast<std::size_t>(f)] = e.what();
      }
    }
  }
  for (const std::string& e : errors) {
    if (!e.empty()) throw std::runtime_error(e);
  }

  // Solutions: one task per (ratio, pressure) family, one rupture search each. found[f][k][i]
  // says whether rows[f][k][i] (pressure k, distance i) holds a bridge.
  const long per_file = options.pressures;
  const long families = files * per_file;
  const auto nd = static_cast<std::size_t>(options.distances);
  std::vector<std::vector<YadeRow>> rows(static_cast<std::size_t>(families),
                                         std::vector<YadeRow>(nd));
  std::vector<std::vector<char>> found(static_cast<std::size_t>(families),
                                       std::vector<char>(nd, 0));
  std::vector<long> failed(static_cast<std::size_t>(families), 0);
  std::vector<long> profiles(static_cast<std::size_t>(families), 0);
  long done = 0;
#pragma omp parallel num_threads(threads)
  {
    BridgeSolver solver(options.solver);
#pragma omp for schedule(dynamic, 1)
    for (long family = 0; family < families; ++family) {
      const auto fi = static_cast<std::size_t>(family);
      const YadeGrid& grid = out[static_cast<std::size_t>(family / per_file)].grid;
      const double ratio = grid.ratio;
      const double pressure = grid.pressures[static_cast<std::size_t>(family % per_file)];
      const BridgeParams params{ratio, theta, pressure / ratio};
      try {
        const Rupture fold = solver.rupture(params);
        profiles[fi] += fold.stats.profiles;
        if (fold.status != Status::kOk) {
          failed[fi] = options.distances;
        } else {
          for (std::size_t i = 0; i < nd; ++i) {
            const double gap = grid.distances[i] * ratio;
            if (gap > fold.gap * (1.0 + 1e-12)) break;
            // At the fold itself (the last distance at zero pressure) the gap's Newton search
            // has a zero derivative: take the fold's own profile.
            if (fold.gap - gap <= 1e-12 * std::max(1.0, fold.gap)) {
              const Profile p = solver.integrate_profile(params, fold.delta1);
              profiles[fi] += p.stats.profiles;
              if (p.status == Status::kOk) {
                rows[fi][i] = to_yade_row(p.quantities, ratio, grid.distances[i], pressure);
                found[fi][i] = 1;
              } else {
                ++failed[fi];
              }
              continue;
            }
            const BridgeResult result = solver.solve(params, gap, fold);
            profiles[fi] += result.stats.profiles;
            if (result.status == Status::kOk) {
              rows[fi][i] = to_yade_row(result.quantities, ratio, grid.distances[i], pressure);
              found[fi][i] = 1;
            } else if (result.status != Status::kNoBridge) {
              ++failed[fi];
            }
          }
        }
      } catch (const std::exception&) {
        failed[fi] = options.distances;
      }
      if (progress) {
#pragma omp critical(bridge_yade_progress)
        progress(++done, families);
      }
    }
  }

  // Blocks: per distance, the pressures with a bridge there, increasing. A distance without
  // any bridge is left out (Yade's reader needs at least one row per block).
  for (long f = 0; f < files; ++f) {
    YadeFile& file = out[static_cast<std::size_t>(f)];
    for (std::size_t i = 0; i < nd; ++i) {
      std::vector<YadeRow> block;
      for (long k = 0; k < per_file; ++k) {
        const auto fi = static_cast<std::size_t>(f * per_file + k);
        if (found[fi][i]) block.push_back(rows[fi][i]);
      }
      file.rows += static_cast<long>(block.size());
      if (!block.empty()) file.blocks.push_back(std::move(block));
    }
    for (long k = 0; k < per_file; ++k) {
      file.failed += failed[static_cast<std::size_t>(f * per_file + k)];
      file.profiles += profiles[static_cast<std::size_t>(f * per_file + k)];
    }
  }
  return out;
}

std::string yade_file_name(double ratio, const std::string& suffix) {
  return fmt::format("M(r={}){}", ratio, suffix);
}

void write_yade_file(const YadeFile& file, std::ostream& out) {
  fmt::print(out, "{}\n{}\n", file.grid.ratio, file.blocks.size());
  for (const std::vector<YadeRow>& block : file.blocks) {
    fmt::print(out, "{}\t0\t0\t0\t0\t0\t0\t0\n", block.size());
    for (const YadeRow& r : block) {
      fmt::print(out, "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n", r.distance, r.pressure, r.volume, r.force,
                 r.delta1, r.delta2, r.nn11, r.nn33);
    }
  }
}

std::vector<std::filesystem::path> write_yade_files(const std::vector<YadeFile>& files,
                                                    const std::filesystem::path& directory,
                                                    const std::string& suffix) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot create directory '{}': {}", directory.string(), ec.message()));
  }
  std::vector<std::filesystem::path> written;
  for (const YadeFile& file : files) {
    const std::filesystem::path path = directory / yade_file_name(file.grid.ratio, suffix);
    // A private temporary name per process, so that concurrent exports never interleave.
    const std::filesystem::path temporary =
        path.string() + fmt::format(".tmp.{}", static_cast<long>(getpid()));
    {
      std::ofstream out(temporary);
      if (!out) {
        throw std::runtime_error(fmt::format("cannot write '{}'", temporary.string()));
      }
      write_yade_file(file, out);
      out.flush();
      if (!out) {
        std::filesystem::remove(temporary, ec);
        throw std::runtime_error(fmt::format("error while writing '{}'", temporary.string()));
      }
    }
    std::filesystem::rename(temporary, path, ec);
    if (ec) {
      std::filesystem::remove(temporary, ec);
      throw std::runtime_error(
          fmt::format("cannot rename '{}' to '{}'", temporary.string(), path.string()));
    }
    written.push_back(path);
  }
  return written;
}

}  // namespace bridge
