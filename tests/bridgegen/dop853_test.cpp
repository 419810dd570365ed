// Tests of the DOP853 integrator on problems with closed-form solutions: global
// error against tolerance, the located event, and failures reported as such.

#include "dop853.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace bridge::detail {
namespace {

using std::numbers::pi;
using State2 = std::array<double, 2>;

// u = (cos t, −sin t)... as (x, v) with x' = v, v' = −x, started at (1, 0).
struct Oscillator {
  bool operator()(double /*t*/, const State2& u, State2& du) const noexcept {
    du = {u[1], -u[0]};
    return true;
  }
};

// Event x − level crossing upwards, and its rate dx/dt = v.
struct Level {
  double level = 0;
  double value(const State2& u) const noexcept { return u[0] - level; }
  double rate(const State2& /*u*/, const State2& du) const noexcept { return du[0]; }
};

struct NoEvent {
  double value(const State2& /*u*/) const noexcept { return -1.0; }
  double rate(const State2& /*u*/, const State2& /*du*/) const noexcept { return 0.0; }
};

auto keep_going = [](double /*t*/, const State2& /*u*/) noexcept { return true; };

class OscillatorTolerance : public testing::TestWithParam<double> {};

// Ten periods: the global error stays within a small multiple of the
// tolerance (the local error per step is controlled to rel_tol). A factor 50
// covers the accumulation over ~100 steps; a wrong coefficient gives O(h^k)
// errors of order 1e-3 and more.
TEST_P(OscillatorTolerance, GlobalErrorFollowsTolerance) {
  const double tol = GetParam();
  Dop853<2> stepper({tol, tol, 100000});
  Oscillator rhs;
  NoEvent event;
  State2 u{1.0, 0.0};
  const double t_end = 20.0 * pi;
  const Dop853Result r = stepper.integrate(rhs, event, keep_going, 0.0, t_end, u);
  ASSERT_EQ(r.stop, Dop853Stop::kEndTime);
  EXPECT_DOUBLE_EQ(r.t, t_end);
  EXPECT_NEAR(u[0], 1.0, 50 * tol);
  EXPECT_NEAR(u[1], 0.0, 50 * tol);
  // An 8th-order method: tenfold tighter tolerance costs ~10^(1/8) = 1.33x steps.
  Dop853<2> tighter({tol / 10, tol / 10, 100000});
  State2 v{1.0, 0.0};
  const Dop853Result r10 = tighter.integrate(rhs, event, keep_going, 0.0, t_end, v);
  const double growth = static_cast<double>(r10.steps) / static_cast<double>(r.steps);
  EXPECT_GT(growth, 1.1);
  EXPECT_LT(growth, 1.6);
}

INSTANTIATE_TEST_SUITE_P(Dop853, OscillatorTolerance, testing::Values(1e-6, 1e-9, 1e-12),
                         [](const testing::TestParamInfo<double>& param_info) {
                           return "tol1em" + std::to_string(static_cast<int>(
                                                 -std::log10(param_info.param) + 0.5));
                         });

// The tableau itself: row sums give the nodes, and the quadrature conditions
// Σ b_j c_j^(q−1) = 1/q hold to q = 8 for the solution, to q = 5 for the
// embedded b − e5 and to q = 3 for the 3rd-order weights bhh. A mistyped digit breaks one of
// them far above rounding (the oscillator test sees only some combinations).
TEST(Dop853, TableauSatisfiesOrderConditions) {
  using namespace dop853;
  for (int i = 0; i < kStages; ++i) {
    double row = 0.0;
    for (int j = 0; j < i; ++j) row += kA[i][j];
    EXPECT_NEAR(row, kC[i], 1e-14) << "row " << i;
  }
  std::array<double, kStages> b5{};
  std::array<double, kStages> b3{};
  for (int j = 0; j < kStages; ++j) {
    b5[j] = kB[j] - kE5[j];
  }
  b3[0] = kBhh[0];  // the 3rd-order weights sit on stages 0, 8 and 11 only
  b3[8] = kBhh[1];
  b3[11] = kBhh[2];
  auto moment = [](const std::array<double, kStages>& w, int q) {
    double sum = 0.0;
    for (int j = 0; j < kStages; ++j) sum += w[j] * std::pow(kC[j], q - 1);
    return sum;
  };
  std::array<double, kStages> b{};
  std::copy(std::begin(kB), std::end(kB), b.begin());
  for (int q = 1; q <= 8; ++q) EXPECT_NEAR(moment(b, q), 1.0 / q, 1e-13) << "b, q = " << q;
  for (int q = 1; q <= 5; ++q) EXPECT_NEAR(moment(b5, q), 1.0 / q, 1e-13) << "b5, q = " << q;
  for (int q = 1; q <= 3; ++q) EXPECT_NEAR(moment(b3, q), 1.0 / q, 1e-13) << "b3, q = " << q;
  // A second-level condition: Σ b_i a_ij c_j = 1/6.
  double tree = 0.0;
  for (int i = 0; i < kStages; ++i) {
    for (int j = 0; j < i; ++j) tree += kB[i] * kA[i][j] * kC[j];
  }
  EXPECT_NEAR(tree, 1.0 / 6.0, 1e-13);
}

// x = cos t rises through 0.5 first at t = 2π − π/3 (it starts at 1, falls).
TEST(Dop853, LocatesTheUpwardCrossing) {
  Dop853<2> stepper({1e-12, 1e-14, 100000});
  Oscillator rhs;
  Level event{0.5};
  State2 u{1.0, 0.0};
  const Dop853Result r = stepper.integrate(rhs, event, keep_going, 0.0, 100.0, u);
  ASSERT_EQ(r.stop, Dop853Stop::kEvent);
  EXPECT_NEAR(r.t, 2 * pi - pi / 3, 1e-11);
  EXPECT_NEAR(u[0], 0.5, 1e-14);
  EXPECT_NEAR(u[1], std::sin(pi / 3), 1e-11);
}

// The observer stops the run after an accepted step.
TEST(Dop853, ObserverCanStop) {
  Dop853<2> stepper({1e-10, 1e-12, 100000});
  Oscillator rhs;
  NoEvent event;
  State2 u{1.0, 0.0};
  auto stop_below_zero = [](double /*t*/, const State2& v) noexcept { return v[0] >= 0.0; };
  const Dop853Result r = stepper.integrate(rhs, event, stop_below_zero, 0.0, 100.0, u);
  EXPECT_EQ(r.stop, Dop853Stop::kObserverStop);
  EXPECT_LT(u[0], 0.0);
  EXPECT_GT(r.t, pi / 2);
  EXPECT_LT(r.t, pi);
}

// A right-hand side that fails beyond x > 1.5 while x grows: the step size
// collapses and the run ends as a reported failure, not a hang or a NaN.
TEST(Dop853, DomainFailureIsReported) {
  struct Growth {
    bool operator()(double /*t*/, const State2& u, State2& du) const noexcept {
      if (u[0] > 1.5) return false;
      du = {1.0, 0.0};
      return true;
    }
  } rhs;
  Dop853<2> stepper({1e-10, 1e-12, 100000});
  NoEvent event;
  State2 u{1.0, 0.0};
  const Dop853Result r = stepper.integrate(rhs, event, keep_going, 0.0, 10.0, u);
  EXPECT_EQ(r.stop, Dop853Stop::kStepUnderflow);
  EXPECT_NEAR(u[0], 1.5, 1e-9);
  EXPECT_TRUE(std::isfinite(r.t));
}

TEST(Dop853, StepLimitIsReported) {
  Dop853<2> stepper({1e-12, 1e-14, 10});
  Oscillator rhs;
  NoEvent event;
  State2 u{1.0, 0.0};
  const Dop853Result r = stepper.integrate(rhs, event, keep_going, 0.0, 1000.0, u);
  EXPECT_EQ(r.stop, Dop853Stop::kStepLimit);
  EXPECT_EQ(r.steps, 10);
}

}  // namespace
}  // namespace bridge::detail
