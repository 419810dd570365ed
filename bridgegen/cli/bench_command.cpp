// `bridgegen bench`: cost per profile and per solve, error against tolerance,
// and a stress sweep over the extremes of the domain. Prints plain tables.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>

#include "bridgegen/batch.hpp"
#include "bridgegen/bridge_geometry.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "options.hpp"

namespace bridge::cli {

namespace {

using std::numbers::pi;
using Clock = std::chrono::steady_clock;

struct BenchArgs {
  int accuracy_points = 200;
  long stress_points = 0;
  double min_seconds = 0.3;
  unsigned seed = 12345;
  SolverOptions stress_options;  // integrator of the stress sweep
};

constexpr Integrator kIntegrators[] = {Integrator::kDop853, Integrator::kCvodes};

// Repeats `work` until `min_seconds` have passed; returns µs per call.
template <class Work>
double time_per_call_us(double min_seconds, Work&& work) {
  long calls = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  do {
    work();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < min_seconds);
  return 1e6 * elapsed / static_cast<double>(calls);
}

void timing_table(const BenchArgs& args) {
  fmt::print(
      "# Cost on one core, default tolerances (rel_tol 1e-12); solve = rupture search\n"
      "# plus Newton at d = d_rupt/2\n");
  fmt::print("{:>7} {:>6} {:>6} {:>8} | {:>10} {:>8} | {:>12} {:>12} {:>12} {:>9}\n", "integr", "r",
             "theta", "s", "profile_us", "steps", "profile+d_us", "rupture_us", "solve_us",
             "profiles");
  const BridgeParams cases[] = {{1, 0, 0},
                                {1, 0, 1},
                                {1, 10 * pi / 180, 25},
                                {5, 30 * pi / 180, 100},
                                {30, 60 * pi / 180, 1e3},
                                {100, 80 * pi / 180, 1e4}};
  for (const Integrator integrator : kIntegrators) {
    SolverOptions options;
    options.integrator = integrator;
    BridgeSolver solver(options);
    for (const BridgeParams& params : cases) {
      const Rupture fold = solver.rupture(params);
      const BridgeResult mid = solver.solve(params, 0.5 * fold.gap, fold);
      const double delta1 = mid.quantities.delta1;
      Profile profile;
      const double profile_us = time_per_call_us(
          args.min_seconds, [&] { profile = solver.integrate_profile(params, delta1); });
      const double derivative_us = time_per_call_us(
          args.min_seconds, [&] { solver.integrate_profile(params, delta1, true); });
      const double rupture_us = time_per_call_us(args.min_seconds, [&] { solver.rupture(params); });
      BridgeResult full;
      const double solve_us =
          time_per_call_us(args.min_seconds, [&] { full = solver.solve(params, 0.5 * fold.gap); });
      fmt::print(
          "{:>7} {:>6g} {:>6.0f} {:>8g} | {:>10.1f} {:>8} | {:>12.1f} {:>12.1f} {:>12.1f} {:>9}\n",
          to_string(integrator), params.ratio, params.theta * 180 / pi, params.suction, profile_us,
          profile.stats.steps, derivative_us, rupture_us, solve_us, full.stats.profiles);
    }
  }
}

// Random family parameters over the supported domain (log-uniform r and s).
BridgeParams random_params(std::mt19937_64& rng, double suction_min) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double ratio = std::exp(unit(rng) * std::log(100.0));
  const double theta = unit(rng) * 80.0 * pi / 180.0;
  const double suction = suction_min * std::exp(unit(rng) * std::log(1e4 / suction_min));
  return {ratio, theta, suction};
}

void accuracy_table(const BenchArgs& args) {
  fmt::print("\n# Error against tolerance: max relative error over {} random bridges\n",
             args.accuracy_points);
  fmt::print("# (r in [1,100], theta in [0,80], s in [1e-3,1e4], d uniform in (-0.01, d_rupt))\n");
  fmt::print("# reference: CVODES at rel_tol 1e-13, abs_tol 1e-15 (an independent method)\n");
  std::mt19937_64 rng(args.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SolverOptions reference_options;
  reference_options.integrator = Integrator::kCvodes;
  reference_options.rel_tol = 1e-13;
  reference_options.abs_tol = 1e-15;
  BridgeSolver reference(reference_options);
  std::vector<BatchPoint> points;
  std::vector<BridgeResult> exact;
  long skipped = 0;  // families without a fold, or the reference without a bridge
  while (static_cast<int>(points.size()) < args.accuracy_points) {
    const BridgeParams params = random_params(rng, 1e-3);
    const Rupture fold = reference.rupture(params);
    if (fold.status != Status::kOk) {
      ++skipped;
      continue;
    }
    const double gap = -0.01 + unit(rng) * (fold.gap + 0.01);
    BridgeResult result = reference.solve(params, gap, fold);
    if (result.status != Status::kOk) {
      ++skipped;
      continue;
    }
    points.push_back({params, gap});
    exact.push_back(result);
  }
  fmt::print("# {} drawn points skipped: no fold, or no bridge in the reference\n", skipped);
  fmt::print(
      "# 'bulk': d <= 0.99 d_rupt; 'near rupture': the rest, where d(delta1) is flat and\n"
      "# quantities vary like sqrt(d_rupt - d), so errors grow like sqrt(tolerance)\n");
  fmt::print("{:>7} {:>8} | {:>10} {:>10} {:>10} {:>10} {:>10} | {:>12} {:>12} | {:>9} {:>8}\n",
             "integr", "rel_tol", "force", "volume", "mu_snw_ax", "delta1", "d_rupt", "force(near)",
             "volume(near)", "solve_us", "profiles");
  for (const Integrator integrator : kIntegrators) {
    for (double tol : {1e-6, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12}) {
      SolverOptions options;
      options.integrator = integrator;
      options.rel_tol = tol;
      options.abs_tol = tol * 1e-2;
      BridgeSolver solver(options);
      double err_force = 0, err_volume = 0, err_snw = 0, err_delta = 0, err_rupture = 0;
      double near_force = 0, near_volume = 0;
      long profiles = 0;
      const auto start = Clock::now();
      for (std::size_t i = 0; i < points.size(); ++i) {
        const BridgeResult r = solver.solve(points[i].params, points[i].gap);
        profiles += r.stats.profiles;
        const auto& q = r.quantities;
        const auto& e = exact[i].quantities;
        auto rel = [](double a, double b) {
          return std::abs(a - b) / std::max(std::abs(b), 1e-300);
        };
        if (r.status != Status::kOk) {
          err_force = std::numeric_limits<double>::infinity();
          continue;
        }
        err_rupture = std::max(err_rupture, rel(q.rupture_gap, e.rupture_gap));
        if (points[i].gap > 0.99 * e.rupture_gap) {
          near_force = std::max(near_force, rel(q.force, e.force));
          near_volume = std::max(near_volume, rel(q.volume, e.volume));
          continue;
        }
        err_force = std::max(err_force, rel(q.force, e.force));
        err_volume = std::max(err_volume, rel(q.volume, e.volume));
        err_snw = std::max(err_snw, rel(q.mu_snw_axial, e.mu_snw_axial));
        err_delta = std::max(err_delta, rel(q.delta1, e.delta1));
      }
      const double us = 1e6 * std::chrono::duration<double>(Clock::now() - start).count() /
                        static_cast<double>(points.size());
      fmt::print(
          "{:>7} {:>8.0e} | {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} | {:>12.2e} "
          "{:>12.2e} "
          "| {:>9.1f} {:>8.1f}\n",
          to_string(integrator), tol, err_force, err_volume, err_snw, err_delta, err_rupture,
          near_force, near_volume, us,
          static_cast<double>(profiles) / static_cast<double>(points.size()));
    }
  }
}

// Extremes: s down to 1e-3 and up to 1e4, r to 100, θ to 80°, gaps within 1e-6
// of rupture, tiny overlaps, filling angles below 1°. Every point must end in
// a status with a reason and finite numbers.
void stress_sweep(const BenchArgs& args) {
  fmt::print("\n# Stress sweep: {} points over the extremes ({})\n", args.stress_points,
             to_string(args.stress_options.integrator));
  std::mt19937_64 rng(args.seed + 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  BridgeSolver solver(args.stress_options);
  long counts[4] = {0, 0, 0, 0};
  long non_finite = 0;
  long unexpected = 0;
  double worst_identity = 0;
  double worst_drift = 0;
  long tiny_filling = 0;
  std::string worst_where;
  const auto start = Clock::now();
  for (long i = 0; i < args.stress_points; ++i) {
    BridgeParams params = random_params(rng, 1e-3);
    const int kind = static_cast<int>(i % 5);
    if (kind == 4) params.suction = 0.0;  // the catenoid limit, exactly
    const Rupture fold = solver.rupture(params);
    double gap = 0;
    switch (kind) {
      case 0:
        gap = fold.gap * (1.0 - 1e-6 * unit(rng));
        break;  // at rupture
      case 1:
        gap = -1e-6 * unit(rng);
        break;  // tiny overlap
      case 2:
        gap = fold.gap * (1.0 - 1e-3 * unit(rng));
        break;  // δ1 near the fold
      default:
        gap = -0.05 + unit(rng) * (fold.gap + 0.05);
        break;  // anywhere
    }
    BridgeResult r;
    if (fold.status == Status::kOk) {
      r = solver.solve(params, gap, fold);
    } else {
      r.status = fold.status;
      r.reason = fold.reason;
    }
    ++counts[static_cast<int>(r.status)];
    // Gaps below d_rupt (kinds 0-2) must have a bridge: anything else is a bug.
    if (kind <= 2 && gap <= fold.gap && r.status != Status::kOk &&
        (kind != 1 || r.status != Status::kFillingAngleLimit)) {
      ++unexpected;
      fmt::print("  unexpected {}: r={:.6g} theta={:.4g} s={:.6g} d={:.6g}: {}\n",
                 to_string(r.status), params.ratio, params.theta * 180 / pi, params.suction, gap,
                 r.reason);
    }
    if (r.status != Status::kOk && r.reason.empty()) {
      fmt::print("  no reason given: r={} theta={} s={} d={}\n", params.ratio, params.theta,
                 params.suction, gap);
    }
    if (r.status == Status::kSolverFailure) {
      fmt::print("  failure: r={:.6g} theta={:.4g} s={:.6g} d={:.6g}: {}\n", params.ratio,
                 params.theta * 180 / pi, params.suction, gap, r.reason);
    }
    if (r.status != Status::kOk) continue;
    bool finite = true;
    for (const auto& info : tables::kQuantities) finite &= std::isfinite(r.quantities.*info.member);
    if (!finite) ++non_finite;
    if (r.quantities.delta1 < pi / 180) ++tiny_filling;
    const IdentityResidual res = identity_residual(params, gap, r.quantities);
    const double worst = std::max(std::abs(res.axial), std::abs(res.transverse));
    worst_drift = std::max(worst_drift, r.stats.force_drift);
    if (worst > worst_identity) {
      worst_identity = worst;
      worst_where = fmt::format("r={:.4g} theta={:.3g} s={:.4g} d={:.4g}", params.ratio,
                                params.theta * 180 / pi, params.suction, gap);
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  fmt::print("ok {} | no_bridge {} | filling_angle_limit {} | solver_failure {} | non-finite {}\n",
             counts[0], counts[1], counts[2], counts[3], non_finite);
  fmt::print("unexpected status below rupture: {}; filling angle below 1 degree: {}\n", unexpected,
             tiny_filling);
  fmt::print("worst identity residual {:.2e} at {}\n", worst_identity, worst_where);
  fmt::print("worst force drift {:.2e}; {:.1f} us per point\n", worst_drift,
             1e6 * seconds / std::max<long>(args.stress_points, 1));
}

}  // namespace

void register_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* command = app.add_subcommand(
      "bench", "Benchmark: us per profile and per solve, error against tolerance, stress sweep");
  command
      ->add_option("--accuracy-points", args->accuracy_points,
                   "random bridges in the error-vs-tolerance table, [0, 1e5] (0 skips it)")
      ->capture_default_str();
  command
      ->add_option("--stress", args->stress_points,
                   "points of the stress sweep, [0, 1e7] (0 skips it)")
      ->capture_default_str();
  command
      ->add_option("--min-seconds", args->min_seconds,
                   "time per timing measurement [s], [0, 3600] (0 skips the timing table)")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "random seed")->capture_default_str();
  add_solver_options(*command, args->stress_options);
  command->callback([args] {
    // Up front, before any table runs: a negative or NaN value would skip its table silently,
    // and inf seconds would never return. The upper bounds keep a typo from running for days.
    check_range("--min-seconds", args->min_seconds, 0, 3600, "[0, 3600] seconds");
    check_range("--accuracy-points", args->accuracy_points, 0, 1e5, "[0, 1e5]");
    check_range("--stress", static_cast<double>(args->stress_points), 0, 1e7, "[0, 1e7]");
    args->stress_options.validate();
    if (args->min_seconds > 0) timing_table(*args);
    if (args->accuracy_points > 0) accuracy_table(*args);
    if (args->stress_points > 0) stress_sweep(*args);
  });
}

}  // namespace bridge::cli
