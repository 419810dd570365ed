// GSL's root finder, minimiser and quadrature as the analytic references call them: results
// against closed forms, and every failure reported as an exception with GSL's reason (GSL's
// own handler would abort the process; a callable's exception must not cross GSL's C frames).

#include "gsl_numerics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace bridge::detail {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

constexpr double kEps = std::numeric_limits<double>::epsilon();

struct RootCase {
  const char* name;
  double (*f)(double);
  double lo, hi, root;
};

class GslRootTest : public testing::TestWithParam<RootCase> {};

TEST_P(GslRootTest, BrentFindsTheRootToAFewUlps) {
  const RootCase& c = GetParam();
  const double found = find_root(c.f, c.lo, c.hi, {});
  EXPECT_NEAR(found, c.root, 8.0 * kEps * std::abs(c.root));
}

INSTANTIATE_TEST_SUITE_P(
    Gsl, GslRootTest,
    testing::Values(
        RootCase{"SqrtTwo", [](double x) { return x * x - 2.0; }, 0.0, 2.0, std::numbers::sqrt2},
        RootCase{"CosineAtHalfPi", [](double x) { return std::cos(x); }, 1.0, 2.0,
                 0.5 * std::numbers::pi},
        // Dottie number: cos x = x (a transcendental root, no closed form but a
        // well-known value).
        RootCase{"Dottie", [](double x) { return std::cos(x) - x; }, 0.0, 1.0, 0.73908513321516064},
        RootCase{"ZeroAtTheLowerEnd", [](double x) { return x - 1.0; }, 1.0, 3.0, 1.0}),
    [](const testing::TestParamInfo<RootCase>& param) { return std::string(param.param.name); });

TEST(GslRoot, BracketWithoutSignChangeIsAnErrorNamingTheCall) {
  EXPECT_THAT([] { find_root([](double x) { return x * x + 1.0; }, -1.0, 1.0, {}); },
              ThrowsMessage<GslError>(
                  HasSubstr("gsl_root_fsolver_set: invalid argument supplied by user")));
}

TEST(GslRoot, NonFiniteValueIsAnErrorNotAnAbort) {
  // Finite at the ends, NaN inside: GSL reports GSL_EBADFUNC through its return code.
  const auto f = [](double x) {
    return std::abs(x) < 0.9 ? std::numeric_limits<double>::quiet_NaN() : x;
  };
  EXPECT_THAT([&] { find_root(f, -1.0, 1.0, {}); },
              ThrowsMessage<GslError>(HasSubstr("gsl_root_fsolver_iterate")));
}

TEST(GslRoot, ExceptionOfTheCallableReachesTheCallerUnchanged) {
  // Throws on the first evaluation inside GSL (find_root evaluates both ends itself first).
  const auto solve = [] {
    int calls = 0;
    const auto f = [&calls](double x) {
      if (++calls > 2) throw std::domain_error("model undefined here");
      return x;
    };
    find_root(f, -1.0, 2.0, {});
  };
  EXPECT_THAT(solve, ThrowsMessage<std::domain_error>(HasSubstr("model undefined here")));
}

TEST(GslRoot, IterationLimitIsAnError) {
  SearchTolerance tol;
  tol.rel_tol = 0.0;
  tol.abs_tol = 0.0;  // cannot be met
  tol.max_iterations = 5;
  EXPECT_THAT([&] { find_root([](double x) { return std::exp(x) - 2.0; }, 0.0, 1.0, tol); },
              ThrowsMessage<GslError>(HasSubstr("exceeded max number of iterations")));
}

TEST(GslMaximum, BrentFindsTheMaximumOfAParabola) {
  SearchTolerance tol;
  tol.abs_tol = 1e-12;
  tol.rel_tol = 4.0 * std::sqrt(kEps);
  const Maximum max =
      find_maximum([](double x) { return 3.0 - (x - 0.3) * (x - 0.3); }, 0.0, 0.25, 1.0, tol);
  // A smooth maximum is located to ~sqrt(ε) and its value to ε.
  EXPECT_NEAR(max.x, 0.3, 1e-7);
  EXPECT_NEAR(max.value, 3.0, 4.0 * kEps * 3.0);
}

TEST(GslMaximum, FlatTopKeepsTheGuess) {
  // f(guess) equal to an end value: no strict bracket, the guess is the answer.
  const Maximum max = find_maximum([](double) { return 1.0; }, 0.0, 0.5, 1.0, {});
  EXPECT_EQ(max.x, 0.5);
  EXPECT_EQ(max.value, 1.0);
}

TEST(GslQuadrature, TwentyFourPointRuleIsExactForPolynomialsToDegree47) {
  const GaussLegendreTable rule(24);
  // ∫_0^2 x^47 dx = 2^48 / 48.
  const double value = integrate_fixed([](double x) { return std::pow(x, 47); }, 0.0, 2.0, rule);
  const double exact = std::ldexp(1.0, 48) / 48.0;
  EXPECT_NEAR(value / exact, 1.0, 64.0 * kEps);
  // And ∫_0^π sin = 2 (entire integrand, as the arc volumes).
  EXPECT_NEAR(integrate_fixed([](double x) { return std::sin(x); }, 0.0, std::numbers::pi, rule),
              2.0, 8.0 * kEps);
}

TEST(GslCheck, MessageNamesTheCallAndGslReason) {
  EXPECT_THAT([] { gsl_check(GSL_EDOM, "gsl_example"); },
              ThrowsMessage<GslError>(HasSubstr("gsl_example: input domain error (GSL error 1)")));
  EXPECT_NO_THROW(gsl_check(GSL_SUCCESS, "gsl_example"));
}

}  // namespace
}  // namespace bridge::detail
