// The inline exp and log of the lookups (tables/src/fast_math.hpp, internal):
// within 1 ulp of glibc's, special values passed to it, SIMD lanes bit for bit
// equal to the scalar form, and the tables checked in long double.

#include "fast_math.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace tables::fast_math {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Distance in ulps between two finite doubles of the same sign.
std::uint64_t ulps(double a, double b) {
  auto key = [](double x) {
    const auto i = std::bit_cast<std::int64_t>(x);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = key(a) - key(b);
  return static_cast<std::uint64_t>(d < 0 ? -d : d);
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// The FMA flavours are only ever compiled inside FMA functions (as in the kernels).
#if defined(__x86_64__)
[[gnu::target("avx2,fma")]] double exp_fma(double x) {
  return exp<true>(x);
}
[[gnu::target("avx2,fma")]] double log_fma(double x) {
  return log<true>(x);
}
[[gnu::target("avx2,fma")]] void lanes_avx2(const double* x, double* out, int n) {
  exp_lanes_avx2(x, out, n);
}
/// log4_core_avx2 of x[0..n) (n a multiple of 4) and its domain mask (1 = in the domain).
[[gnu::target("avx2,fma")]] void log_lanes_avx2(const double* x, double* out, int* in_domain,
                                                int n) {
  for (int i = 0; i < n; i += 4) {
    const __m256d v = _mm256_loadu_pd(x + i);
    _mm256_storeu_pd(out + i, log4_core_avx2(v));
    const int mask = _mm256_movemask_pd(log_domain_avx2(v));
    for (int k = 0; k < 4; ++k) in_domain[i + k] = (mask >> k) & 1;
  }
}
// GCC 12's AVX-512 intrinsics warn on their own _mm512_undefined_*() (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
[[gnu::target("avx2,fma,avx512f")]] void lanes_avx512(const double* x, double* out, int n) {
  exp_lanes_avx512(x, out, n);
}
/// log8_core_avx512 of x[0..n) (n a multiple of 8) and its domain mask (1 = in the domain).
[[gnu::target("avx2,fma,avx512f")]] void log_lanes_avx512(const double* x, double* out,
                                                          int* in_domain, int n) {
  for (int i = 0; i < n; i += 8) {
    const __m512d v = _mm512_loadu_pd(x + i);
    _mm512_storeu_pd(out + i, log8_core_avx512(v));
    const unsigned mask = log_domain_avx512(v);
    for (int k = 0; k < 8; ++k) in_domain[i + k] = (mask >> k) & 1;
  }
}
#pragma GCC diagnostic pop
#endif

/// Arguments of exp: uniform over the whole fast range, over the range of
/// ln-interpolated bridge quantities, and near 0.
std::vector<double> exp_arguments(int count) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> wide(-708.0, 708.0), usual(-40.0, 40.0),
      small(-1e-3, 1e-3);
  std::vector<double> x;
  for (int i = 0; i < count; ++i) {
    x.push_back(i % 3 == 0 ? wide(rng) : i % 3 == 1 ? usual(rng) : small(rng));
  }
  for (double v : {0.0, -0.0, 1e-300, -1e-300, 708.0, -708.0, 0x1.62e42fefa39efp-1, 1.0, -1.0}) {
    x.push_back(v);
  }
  return x;
}

/// Positive normal arguments of log: every binade, and around 1.
std::vector<double> log_arguments(int count) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0), exponent(-1021.0, 1023.0),
      near_one(-1e-2, 1e-2);
  std::vector<double> x;
  for (int i = 0; i < count; ++i) {
    if (i % 2 == 0) {
      x.push_back(std::ldexp(mantissa(rng), static_cast<int>(exponent(rng))));
    } else {
      x.push_back(1.0 + near_one(rng) * (i % 4 == 1 ? 1.0 : 1e-8));
    }
  }
  for (double v : {1.0, 2.0, 0.5, 0x1.6p-1, 0x1.6p0, 0x1p-1022, 0x1.fffffffffffffp1023, 10.0}) {
    x.push_back(v);
  }
  return x;
}

TEST(FastMath, ExpWithinOneUlpOfLibm) {
  const bool fma = cpu_has_avx2_fma();
  for (double x : exp_arguments(300000)) {
    const double expected = std::exp(x);
    EXPECT_LE(ulps(exp<false>(x), expected), 1u) << x;
#if defined(__x86_64__)
    if (fma) {
      EXPECT_LE(ulps(exp_fma(x), expected), 1u) << x;
    }
#endif
  }
  // Outside [-708, 708] (and NaN) std::exp itself answers.
  for (double x : {709.5, -709.5, -745.0, -800.0, 800.0, kInf, -kInf, kNaN}) {
    EXPECT_TRUE(same_bits(exp<false>(x), std::exp(x))) << x;
#if defined(__x86_64__)
    if (fma) {
      EXPECT_TRUE(same_bits(exp_fma(x), std::exp(x))) << x;
    }
#endif
  }
  EXPECT_EQ(exp<false>(0.0), 1.0);
}

TEST(FastMath, LogWithinOneUlpOfLibmAndExactAtOne) {
  const bool fma = cpu_has_avx2_fma();
  for (double x : log_arguments(300000)) {
    const double expected = std::log(x);
    EXPECT_LE(ulps(log<false>(x), expected), 1u) << x;
#if defined(__x86_64__)
    if (fma) {
      EXPECT_LE(ulps(log_fma(x), expected), 1u) << x;
    }
#endif
  }
  // log(1) = 0 exactly: the first node of a ln r axis maps to exactly 0.
  EXPECT_TRUE(same_bits(log<false>(1.0), 0.0));
#if defined(__x86_64__)
  if (fma) {
    EXPECT_TRUE(same_bits(log_fma(1.0), 0.0));
  }
#endif
  // Zero, negative, subnormal, inf and NaN go to std::log.
  for (double x : {0.0, -1.0, 0x1p-1074, 0x1.8p-1030, kInf, kNaN}) {
    EXPECT_TRUE(same_bits(log<false>(x), std::log(x))) << x;
#if defined(__x86_64__)
    if (fma) {
      EXPECT_TRUE(same_bits(log_fma(x), std::log(x))) << x;
    }
#endif
  }
}

TEST(FastMath, LanesGiveTheScalarBits) {
  std::vector<double> x = exp_arguments(4000);
  // Out-of-range lanes among in-range ones take the scalar fallback.
  x.insert(x.begin() + 5, {800.0, kNaN, -750.0});
  x.resize(x.size() / 16 * 16);
  std::vector<double> out(x.size());
#if defined(__SSE2__)
  exp_lanes_sse2(x.data(), out.data(), static_cast<int>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_TRUE(same_bits(out[i], exp<false>(x[i]))) << "SSE2 lane " << i << ": " << x[i];
  }
#endif
#if defined(__x86_64__)
  if (cpu_has_avx2_fma()) {
    lanes_avx2(x.data(), out.data(), static_cast<int>(x.size()));
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_TRUE(same_bits(out[i], exp_fma(x[i]))) << "AVX2 lane " << i << ": " << x[i];
    }
  }
  if (cpu_has_avx512f()) {
    for (int n : {16, 12, 8, 4}) {  // 8-lane blocks, then a 4-lane rest
      for (std::size_t i = 0; i + 16 <= x.size(); i += 16) {
        lanes_avx512(x.data() + i, out.data() + i, n);
        for (int k = 0; k < n; ++k) {
          EXPECT_TRUE(same_bits(out[i + k], exp_fma(x[i + k])))
              << "AVX-512 lane " << i + k << ": " << x[i + k];
        }
      }
    }
  } else {
    GTEST_LOG_(INFO) << "no AVX-512F: its lanes are not checked on this CPU";
  }
#endif
}

#if defined(__x86_64__)
using LogLanes = void (*)(const double*, double*, int*, int);

/// A lane log (`width` lanes per vector) against log<true>: its bits in every lane, over every
/// binade, around 1 and at the domain's edges, and its domain mask exactly log's fast-path test
/// (0, subnormals, inf, NaN and negatives out), also lane by lane among in-domain values.
void expect_scalar_log_bits(LogLanes lanes, int width) {
  std::vector<double> x = log_arguments(40000);
  for (double v : {0x1p-1022, std::nextafter(0x1p-1022, 1.0), std::nextafter(0x1.6p-1, 0.0),
                   std::nextafter(0x1.6p0, 0.0), std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0),
                   std::nextafter(0x1.fffffffffffffp1023, 0.0)})
    x.push_back(v);
  while (x.size() % width != 0) x.push_back(1.0);  // whole vectors, the edge values kept
  std::vector<double> out(x.size());
  std::vector<int> in_domain(x.size());
  lanes(x.data(), out.data(), in_domain.data(), static_cast<int>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(in_domain[i], 1) << x[i];
    ASSERT_TRUE(same_bits(out[i], log_fma(x[i]))) << "lane " << i << ": " << x[i];
  }
  // Each outside value in every lane position, among in-domain values.
  const std::vector<double> outside = {0.0,       -0.0, 0x1p-1074,  0x0.fffffffffffffp-1022,
                                       0x1p-1030, -1.0, -0x1p-1022, kInf,
                                       -kInf,     kNaN, -kNaN};
  std::vector<double> mixed;
  for (double o : outside) {
    for (int lane = 0; lane < width; ++lane) {
      for (int k = 0; k < width; ++k) mixed.push_back(k == lane ? o : x[mixed.size() % 1000]);
    }
  }
  std::vector<double> o(mixed.size());
  std::vector<int> m(mixed.size());
  lanes(mixed.data(), o.data(), m.data(), static_cast<int>(mixed.size()));
  for (std::size_t i = 0; i < mixed.size(); ++i) {
    const bool inside = mixed[i] >= 0x1p-1022 && mixed[i] <= 0x1.fffffffffffffp1023;
    ASSERT_EQ(m[i], inside ? 1 : 0) << "lane " << i % width << ": " << mixed[i];
    if (inside) {
      ASSERT_TRUE(same_bits(o[i], log_fma(mixed[i]))) << "lane " << i % width;
    }
  }
}
#endif

// The lane logs of the batched lookups' axes: 4 lanes (AVX2) and 8 (AVX-512).
TEST(FastMath, LogLanesGiveTheScalarBits) {
#if defined(__x86_64__)
  if (!cpu_has_avx2_fma()) GTEST_SKIP() << "no AVX2+FMA on this CPU";
  expect_scalar_log_bits(log_lanes_avx2, 4);
#else
  GTEST_SKIP() << "x86-64 only";
#endif
}

TEST(FastMath, Log8LanesGiveTheScalarBits) {
#if defined(__x86_64__)
  if (!cpu_has_avx512f()) GTEST_SKIP() << "no AVX-512F on this CPU";
  expect_scalar_log_bits(log_lanes_avx512, 8);
#else
  GTEST_SKIP() << "x86-64 only";
#endif
}

TEST(FastMath, TablesMatchLongDouble) {
  for (int j = 0; j < 128; ++j) {
    const auto hi_bits = data::kExp[j].shifted_bits + (static_cast<std::uint64_t>(j) << 45);
    const double hi = std::bit_cast<double>(hi_bits);
    const long double exact = std::exp2l(j / 128.0L);
    // hi is 2^(j/128) rounded (0.5 ulp = 2^-53 relative), hi (1 + tail) is it to ~1e-19.
    EXPECT_LE(std::fabs(static_cast<long double>(hi) - exact) / exact, 0x1p-53L * 1.0001L) << j;
    EXPECT_LE(std::fabs(hi * (1.0L + data::kExp[j].tail) - exact) / exact, 1e-18L) << j;
  }
  for (int i = 0; i < 128; ++i) {
    const data::LogEntry& e = data::kLog[i];
    const long double c = 1.0L / e.invc;
    EXPECT_LE(std::fabs(static_cast<long double>(e.chi) + e.clo - c) / c, 1e-18L) << i;
    const long double logc = -std::log(static_cast<long double>(e.invc));
    EXPECT_LE(std::fabs(e.logc - logc), 0x1p-53L * std::fabs(logc) * 1.0001L + 1e-30L) << i;
    // The cell's z range is [lo, lo + width): invc is about 1 / its centre.
    const double lo = i < 80 ? 0.6875 + i / 256.0 : 1.0 + (i - 80) / 128.0;
    const double width = i < 80 ? 1.0 / 256.0 : 1.0 / 128.0;
    EXPECT_LE(std::fabs(lo * e.invc - 1.0), 2 * width) << i;
    EXPECT_LE(std::fabs((lo + width) * e.invc - 1.0), 2 * width) << i;
  }
  EXPECT_EQ(data::kLog[79].invc, 1.0);
  EXPECT_EQ(data::kLog[80].invc, 1.0);
  EXPECT_EQ(data::kLog[80].logc, 0.0);
}

}  // namespace
}  // namespace tables::fast_math
