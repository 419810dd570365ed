// The C++ side of bench/python/bench_pendular.py: ns per force lookup through the batched path
// (Interpolator::force over arrays, as dem and pendular.Table.force call it) on points read from
// a raw float64 file (n ratios, then n suctions, then n gaps), one thread.
//   force_points_bench TABLE.h5 THETA_DEG POINTS.bin REPEATS
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "tables/interpolator.hpp"
#include "tables/table_file.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    fmt::print(stderr, "usage: {} TABLE.h5 THETA_DEG POINTS.bin REPEATS\n", argv[0]);
    return 2;
  }
  try {
    const tables::TableSet set = tables::read_table_file(argv[1]);
    const tables::Interpolator table(set.at(std::stod(argv[2]) * std::numbers::pi / 180.0));
    std::ifstream in(argv[3], std::ios::binary);
    in.seekg(0, std::ios::end);
    const auto n = static_cast<std::size_t>(in.tellg()) / (3 * sizeof(double));
    in.seekg(0);
    std::vector<double> r(n), s(n), d(n), f(n);
    in.read(reinterpret_cast<char*>(r.data()), static_cast<std::streamsize>(n * sizeof(double)));
    in.read(reinterpret_cast<char*>(s.data()), static_cast<std::streamsize>(n * sizeof(double)));
    in.read(reinterpret_cast<char*>(d.data()), static_cast<std::streamsize>(n * sizeof(double)));
    if (!in) throw std::runtime_error(fmt::format("cannot read {} points from {}", n, argv[3]));
    std::vector<tables::LookupStatus> st(n);
    double best = 1e300;
    double checksum = 0.0;
    for (int k = 0; k < std::stoi(argv[4]); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      table.force(static_cast<int>(n), r.data(), s.data(), d.data(), f.data(), st.data());
      const double dt =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best = std::min(best, dt);
      checksum += f[n / 2];
    }
    fmt::print("{:.3f} ns per lookup ({} points, best of {}; checksum {:.6g})\n", 1e9 * best / n, n,
               argv[4], checksum);
  } catch (const std::exception& e) {
    fmt::print(stderr, "force_points_bench: {}\n", e.what());
    return 1;
  }
  return 0;
}
