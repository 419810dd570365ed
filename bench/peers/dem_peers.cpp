// dem's side of the peers benchmark (bench/peers/README.md): steps a saved state and prints
// "key value" lines: M particle-steps/s, the sphere-sphere contact count and pressure at the
// start and the end, the neighbour-list rebuilds and the time split.
//
//   dem_peers STATE [--threads N] [--steps S] [--walls fixed|servo] [--save FILE]
//
// --walls fixed (the default) holds the six walls where the state has them, as the LAMMPS and
// Yade inputs do; servo keeps the state's wall modes (the stress servo of a compress stage).
// --save writes the state at the end (to compare two builds bit for bit).

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "dem/export.hpp"
#include "dem/output_file.hpp"
#include "dem/protocol.hpp"
#include "dem/simulation.hpp"

namespace {

struct ContactSummary {
  std::size_t contacts = 0;
  double pressure = 0.0;  // Pa, compression positive: -(1/3V) Σ f_i · (x_j - x_i)
};

// Sphere-sphere contacts of the last force evaluation, their Love-Weber mean stress at the
// current positions (the walls' contacts excluded: LAMMPS's pair virial has none of them).
ContactSummary summarise(const dem::Simulation& sim) {
  const auto& pa = sim.particles();
  const auto& in = sim.interactions();
  ContactSummary s;
  double virial = 0.0;
  for (std::size_t k = 0; k < in.first.size(); ++k) {
    const dem::PairState& st = in.state[k];
    if (!st.in_contact()) continue;
    ++s.contacts;
    virial += dem::dot(st.contact_force(), pa.position[in.second[k]] - pa.position[in.first[k]]);
  }
  s.pressure = -virial / (3.0 * sim.box().volume());
  return s;
}

int run(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(
        stderr,
        "usage: dem_peers STATE [--threads N] [--steps S] [--walls fixed|servo] [--save FILE]\n");
    return 2;
  }
  int threads = 1;
  long steps = 5000;
  std::string walls = "fixed", save;
  for (int a = 2; a < argc; ++a) {
    const std::string_view key = argv[a];
    if (a + 1 >= argc) throw std::invalid_argument(fmt::format("{} needs a value", key));
    const char* value = argv[++a];
    if (key == "--threads")
      threads = std::stoi(value);
    else if (key == "--steps")
      steps = std::stol(value);
    else if (key == "--walls")
      walls = value;
    else if (key == "--save")
      save = value;
    else
      throw std::invalid_argument(fmt::format("unknown option {}", key));
  }
  if (threads < 1 || threads > 1024)
    throw std::invalid_argument(fmt::format("--threads {}: allowed 1 to 1024", threads));
  if (steps < 1) throw std::invalid_argument(fmt::format("--steps {}: must be >= 1", steps));
  if (walls != "fixed" && walls != "servo")
    throw std::invalid_argument(fmt::format("--walls {}: allowed fixed, servo", walls));

  dem::Simulation sim = dem::load_state_file(argv[1]);
  if (sim.capillary_on())
    throw std::invalid_argument("a wet state needs its table: the peers benchmark is dry");
  sim.set_threads(threads);
  if (walls == "fixed")
    for (auto& w : sim.mutable_box().walls) {
      w.mode = dem::WallMode::kVelocity;
      w.velocity = 0.0;
    }
  const ContactSummary start = summarise(sim);
  const std::vector<dem::Vec3> x_start = sim.particles().position;
  sim.reset_timings();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ContactSummary end = summarise(sim);
  if (!save.empty()) dem::write_file_atomically(save, [&](std::ostream& os) { sim.save(os); });
  const auto& t = sim.timings();
  const std::size_t n = sim.particles().size();
  // Largest displacement over the run, of the spheres with a contact (sphere or wall) at the
  // end and of those without (rattlers: no force, so no Cundall damping either).
  std::vector<char> touching(n, 0);
  const auto& in = sim.interactions();
  for (std::size_t k = 0; k < in.first.size(); ++k)
    if (in.state[k].in_contact()) touching[in.first[k]] = touching[in.second[k]] = 1;
  for (std::size_t e = 0; e < in.wall_particle.size(); ++e)
    if (in.wall_state[e].in_contact()) touching[in.wall_particle[e]] = 1;
  double moved_touching = 0.0, moved_rattler = 0.0;
  std::size_t rattlers = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const double d = std::sqrt(dem::norm2(sim.particles().position[p] - x_start[p]));
    if (touching[p]) {
      moved_touching = std::max(moved_touching, d);
    } else {
      moved_rattler = std::max(moved_rattler, d);
      ++rattlers;
    }
  }
  fmt::print(
      "engine dem\nthreads {}\nspheres {}\nsteps {}\ndt {:.17g}\nskin {:.17g}\nseconds {:.6f}\n"
      "mps {:.4f}\ncontacts_start {}\npressure_start {:.6g}\ncontacts_end {}\n"
      "pressure_end {:.6g}\nrebuilds {}\nsearch_seconds {:.4f}\nforces_seconds {:.4f}\n"
      "walls_seconds {:.4f}\nmax_displacement {:.4g}\nrattlers {}\n"
      "max_displacement_rattlers {:.4g}\nlisted_pairs {}\ncross_pairs {}\n",
      sim.team_size(), n, steps, sim.numerics().time_step, sim.numerics().verlet_skin, seconds,
      static_cast<double>(n) * static_cast<double>(steps) / seconds / 1e6, start.contacts,
      start.pressure, end.contacts, end.pressure, t.rebuilds, t.neighbour_search, t.forces,
      t.integration, moved_touching, rattlers, moved_rattler, in.first.size(),
      sim.cross_pair_count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem_peers: error: {}\n", e.what());
    return 1;
  }
}
