#include "dem/protocol.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <system_error>

#include "binary_io.hpp"
#include "dem/generate.hpp"
#include "dem/measure.hpp"
#include "dem/memory_check.hpp"
#include "dem/output_file.hpp"
#include "dem/output_lock.hpp"

namespace dem {

using binary::get;
using binary::put;

namespace {
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Version 1 checkpoints (dry engine) hold no capillary fields; version 2 adds them; version 3
// records the series file's length at the checkpoint (a restart cuts the file back to it) and
// ends with the XXH3-64 digest of all the bytes before it (binary_io.hpp).
constexpr char kCheckpointMagicV1[8] = {'D', 'E', 'M', 'C', 'H', 'K', 'P', 'T'};
constexpr char kCheckpointMagicV2[8] = {'D', 'E', 'M', 'C', 'H', 'K', 'P', '2'};
constexpr char kCheckpointMagic[8] = {'D', 'E', 'M', 'C', 'H', 'K', 'P', '3'};

// Safety factor on the largest interpolated rupture distance: the margin must exceed every
// pair's D_rupt, and max_rupture_distance() samples the rupture surface (smooth) on a grid.
constexpr double kRuptureMarginFactor = 1.05;

Numerics scene_numerics(const Scene& sc, const Particles& pa, const ContactLaw& law) {
  const double d_min = 2.0 * *std::min_element(pa.radius.begin(), pa.radius.end());
  Numerics nu;
  nu.damping = sc.damping;
  nu.time_step = sc.time_step_factor * critical_time_step(pa, law);
  // The keys' ranges keep this finite for generated samples; a saved packing brings its own
  // radii.
  if (!(nu.time_step > 0.0) || !std::isfinite(nu.time_step))
    throw SceneError(fmt::format(
        "the time step {} s (numerics.time_step_factor times sqrt(m_min / k_n,max)) is not a "
        "positive number: check material.density, material.normal_stiffness_per_diameter and "
        "the sample's radii",
        nu.time_step));
  nu.verlet_skin = sc.verlet_skin * d_min;
  nu.interaction_margin = sc.interaction_margin * d_min;
  nu.servo_gain = sc.servo_gain;
  nu.threads = sc.threads;
  return nu;
}

void write_state_file(const std::filesystem::path& path, const Simulation& sim) {
  write_file_atomically(path, [&](std::ostream& os) { sim.save(os); });
}

// Unit strain-rate direction of Eq. 14 (||d|| = 1 with ||.|| of Eq. 16).
std::array<double, 3> load_direction(double r) {
  if (r == 0.0) return {0.0, std::sqrt(0.5), std::sqrt(0.5)};
  const double d3 = -1.0 / (2.0 * r);
  const double norm = std::sqrt(1.0 + 2.0 * d3 * d3);
  return {1.0 / norm, d3 / norm, d3 / norm};
}
}  // namespace

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::pair<double, double> radius_range(const Particles& particles) {
  const auto [lo, hi] = std::minmax_element(particles.radius.begin(), particles.radius.end());
  return {*lo, *hi};
}

namespace {
/// Simulation::load with the file's name in its error.
Simulation load_named(std::istream& in, const std::string& path) {
  try {
    return Simulation::load(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("cannot read state file '{}': {}", path, e.what()));
  }
}
}  // namespace

Simulation load_state_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(
        fmt::format("cannot read state file '{}': it is a directory, not a state file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot open state file '{}'", path));
  return load_named(in, path);
}

Simulation make_simulation(const Scene& scene, const std::string& state_override,
                           bool check_memory_first) {
  const std::string state = state_override.empty() ? scene.state_file : state_override;
  // Pairs are listed up to the skin plus the margin (fractions of D_min); the estimate counts
  // them in mean diameters. A wet run's margin, known once its table is open, is checked again.
  const double d_ratio =
      2.0 * scene.cloud.diameter_min / (scene.cloud.diameter_min + scene.cloud.diameter_max);
  const double reach = (scene.verlet_skin + scene.interaction_margin) * d_ratio;
  if (!state.empty()) {
    std::error_code ec;
    if (std::filesystem::is_directory(state, ec)) {
      if (state_override.empty())
        throw SceneError(
            fmt::format("sample.state = \"{}\" is a directory; it must name a state file", state));
      throw std::runtime_error(
          fmt::format("cannot read state file '{}': it is a directory, not a state file", state));
    }
    std::ifstream in(state, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open state file " + state);
    if (check_memory_first) {
      std::uint64_t spheres = 0;
      try {
        spheres = Simulation::peek_sphere_count(in);
      } catch (const std::exception& e) {
        throw std::runtime_error("cannot read state file '" + state + "': " + e.what());
      }
      check_memory(estimate_memory(spheres, scene.verlet_skin + scene.interaction_margin, false),
                   "the state " + state);
    }
    Simulation sim = load_named(in, state);
    // The scene's material applies to the saved packing (masses follow the scene density).
    Particles& pa = sim.mutable_particles();
    for (std::size_t p = 0; p < pa.size(); ++p) {
      const double r = pa.radius[p];
      pa.mass[p] = scene.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      pa.inertia[p] = 0.4 * pa.mass[p] * r * r;
    }
    sim.configure(scene.law, scene_numerics(scene, pa, scene.law));
    return sim;
  }
  if (check_memory_first)
    check_memory(estimate_memory(scene.cloud.count, reach, false),
                 fmt::format("the scene's sample of {} spheres", scene.cloud.count));
  Box box;
  Particles pa;
  try {
    pa = generate_cloud(scene.cloud, box);
  } catch (const std::runtime_error& e) {
    // The scene's keys (sample.count, sample.cloud_solid_fraction) made it impossible.
    throw SceneError(fmt::format("sample: {}", e.what()));
  }
  const Numerics nu = scene_numerics(scene, pa, scene.law);
  return Simulation(std::move(pa), box, scene.law, nu);
}

namespace {
// The protocol state of a checkpoint (every version), after its magic and scene hash.
void read_protocol(std::istream& in, ProtocolState& proto, bool with_capillary) {
  get(in, proto.stage);
  get(in, proto.stage_step);
  get(in, proto.reference_length);
  get(in, proto.last_strain);
  get(in, proto.last_stress);
  get(in, proto.last_elastic_energy);
  get(in, proto.last_row_step);
  std::uint64_t ns = 0;
  get(in, ns);
  if (ns > 100000000) throw std::runtime_error("checkpoint corrupt");
  proto.snapshots.resize(ns);
  for (auto& e : proto.snapshots) {
    get(in, e.time);
    get(in, e.index);
  }
  if (with_capillary) {
    std::uint8_t on = 0;
    get(in, on);
    proto.capillary_on = on != 0;
    get(in, proto.capillary_origin);
  }
}
}  // namespace

void Runner::read_checkpoint_(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open checkpoint " + path);
  try {
    const std::uint64_t size = binary::remaining_bytes(in);
    char magic[8];
    in.read(magic, 8);
    const bool v3 = in && std::memcmp(magic, kCheckpointMagic, 8) == 0;
    const bool v2 = in && std::memcmp(magic, kCheckpointMagicV2, 8) == 0;
    if (!in || (!v3 && !v2 && std::memcmp(magic, kCheckpointMagicV1, 8) != 0))
      throw std::runtime_error("not a dem checkpoint");
    if (v3) {
      in.seekg(0);
      binary::verify_seal(in, size);
      in.seekg(8);
    }
    std::uint64_t hash = 0;
    get(in, hash);
    if (hash != scene_hash_) throw std::runtime_error("it was written by a different scene file");
    read_protocol(in, proto_, v3 || v2);
    if (v3) {
      get(in, restart_series_bytes_);
      get(in, restart_series_rows_);
    }
    const auto state_bytes =
        size - static_cast<std::uint64_t>(in.tellg()) - (v3 ? sizeof(std::uint64_t) : 0);
    sim_ = Simulation::load(in, state_bytes);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot restart from checkpoint '" + path + "': " + e.what());
  }
}

Runner::Runner(Scene scene, RunOptions options)
    : scene_(std::move(scene)), opt_(std::move(options)), series_(default_series_columns()) {
  scene_hash_ = fnv1a(scene_.text);
  // Before anything is written there (a wet scene may generate its table into it).
  if (opt_.write_files) lock_ = std::make_unique<OutputLock>(opt_.output_dir);
  if (!opt_.restart_file.empty()) {
    read_checkpoint_(opt_.restart_file);
  } else {
    sim_ = make_simulation(scene_, opt_.from_state, opt_.check_memory);
    sim_.reset_capillary_counters();  // a run from a saved state counts its own events
    for (int a = 0; a < 3; ++a) proto_.reference_length[a] = sim_.box().length(a);
  }
  if (opt_.threads >= 0) sim_.set_threads(opt_.threads);
  if (scene_.capillary.enabled) {
    const auto [r_min, r_max] = radius_range(sim_.particles());
    wet_ = setup_capillarity(scene_.capillary, r_min, r_max, opt_.output_dir, opt_.progress);
    sim_.set_menisci_fusion(scene_.capillary.fusion);
    if (opt_.restart_file.empty()) {
      // The neighbour search must keep every pair closer than its rupture gap listed, so that
      // no bridge is lost on a list rebuild (the checkpoint of a restart has it already).
      Numerics nu = sim_.numerics();
      nu.interaction_margin =
          std::max(nu.interaction_margin, kRuptureMarginFactor * wet_.rupture_distance_max);
      sim_.configure(sim_.law(), nu);
      if (opt_.check_memory) {
        // The lists are made on the first step: the wet margin lists more pairs.
        const double d_mean = r_min + r_max;
        check_memory(estimate_memory(sim_.particles().size(),
                                     (nu.verlet_skin + nu.interaction_margin) / d_mean, true,
                                     wet_.table->memory_bytes()),
                     fmt::format("the wet scene's {} spheres", sim_.particles().size()));
      }
      if (scene_.capillary_on_at(0)) {
        proto_.capillary_on = true;
        proto_.capillary_origin = sim_.time();
      }
    }
    if (proto_.capillary_on) {
      sim_.set_capillarity(wet_.table, scene_.capillary.surface_tension,
                           scene_.capillary.suction_at(sim_.time() - proto_.capillary_origin));
    } else {
      sim_.clear_capillarity();
    }
  } else {
    sim_.clear_capillarity();  // a wet saved state loaded by a dry scene: no bridges
  }
  if (scene_.capillary.enabled)
    for (SeriesColumn& c : capillary_series_columns()) series_.add_column(std::move(c));
  if (opt_.write_files) {
    std::filesystem::create_directories(opt_.output_dir / output_files::kSnapshots);
    const auto series_path = opt_.output_dir / output_files::kSeries;
    if (opt_.restart_file.empty()) {
      series_.open(series_path, -1);
    } else if (restart_series_bytes_ > 0) {
      series_.resume(series_path, restart_series_bytes_, restart_series_rows_);
    } else {
      series_.open(series_path, sim_.step_count());  // checkpoint version 1-2: rows by step
    }
  }
}

Runner::~Runner() = default;

void Runner::save_checkpoint(const std::filesystem::path& path) {
  // The series and the snapshots so far are on the disk before the checkpoint that counts
  // them (snapshots are synced as they are written); a restart cuts the series back to here.
  if (opt_.write_files) series_.sync();
  write_file_atomically(path, [&](std::ostream& target) {
    binary::SealingStream sealed(target);
    std::ostream& os = sealed.stream();
    os.write(kCheckpointMagic, 8);
    put(os, scene_hash_);
    put(os, proto_.stage);
    put(os, proto_.stage_step);
    put(os, proto_.reference_length);
    put(os, proto_.last_strain);
    put(os, proto_.last_stress);
    put(os, proto_.last_elastic_energy);
    put(os, proto_.last_row_step);
    put<std::uint64_t>(os, proto_.snapshots.size());
    for (const auto& e : proto_.snapshots) {
      put(os, e.time);
      put(os, e.index);
    }
    put<std::uint8_t>(os, proto_.capillary_on ? 1 : 0);
    put(os, proto_.capillary_origin);
    put<std::uint64_t>(os, opt_.write_files ? series_.bytes() : 0);
    put<std::uint64_t>(os, opt_.write_files ? series_.rows() : 0);
    sim_.save(os);
    sealed.seal();
  });
}

std::array<double, 3> Runner::strain_() const {
  std::array<double, 3> e{};
  for (int a = 0; a < 3; ++a) e[a] = std::log(proto_.reference_length[a] / sim_.box().length(a));
  return e;
}

std::vector<BridgeSample> Runner::evaluate_bridges() const {
  std::vector<BridgeSample> b = collect_bridges(sim_);
  if (b.empty()) return b;
  if (scene_.capillary.exact_outputs) {
    evaluate_exact(wet_.theta, b, sim_.numerics().threads);
  } else {
    evaluate_with_table(*wet_.table, b);
  }
  return b;
}

SeriesContext Runner::row_context_(const Measurement& m, CapillaryMeasurement& cm) const {
  SeriesContext ctx{sim_, m, static_cast<int>(proto_.stage), strain_(),
                    std::numeric_limits<double>::quiet_NaN()};
  if (scene_.capillary.enabled) {
    cm = measure_capillary(sim_, m, evaluate_bridges());
    ctx.cap = &cm;
  }
  return ctx;
}

std::vector<double> Runner::current_row() const {
  const Measurement m = measure(sim_);
  CapillaryMeasurement cm;
  return series_.values(row_context_(m, cm));
}

void Runner::set_suction(double suction) {
  if (!scene_.capillary.enabled)
    throw std::invalid_argument("set_suction: the scene is dry (it has no [capillary] section)");
  if (!CapillarySpec::suction_in_range(suction))
    throw std::invalid_argument(fmt::format("suction = {:g} is out of range; allowed [0, {:g}] Pa",
                                            suction, CapillarySpec::kMaxSuction));
  if (wet_.table) {
    // s = u_c R1/γ over the pair sizes of the packing, against the slice the table holds.
    const auto [r_min, r_max] = radius_range(sim_.particles());
    const double gamma = scene_.capillary.surface_tension;
    const tables::SceneRange held = wet_.table->range();
    const double s_min = suction * r_min / gamma, s_max = suction * r_max / gamma;
    if (s_min < held.suction_min || s_max > held.suction_max)
      throw std::invalid_argument(fmt::format(
          "suction = {:g} Pa needs s = u_c R1/gamma in [{:.6g}, {:.6g}], outside the table's "
          "[{:.6g}, {:.6g}]: allowed [{:.6g}, {:.6g}] Pa (a scene whose capillary.suction "
          "schedule spans the suctions to be set gets a table that covers them)",
          suction, s_min, s_max, held.suction_min, held.suction_max,
          held.suction_min * gamma / r_min, held.suction_max * gamma / r_max));
  }
  scene_.capillary.suction = {{0.0, suction}};
  if (proto_.capillary_on) sim_.set_suction(suction);
}

void Runner::write_row_() {
  const double t0 = wall_seconds();
  const Measurement m = measure(sim_);
  CapillaryMeasurement cm;
  SeriesContext ctx = row_context_(m, cm);
  if (proto_.last_row_step >= 0) {
    double work = 0.0;  // Σ : dε over the interval, trapezoidal in Σ (J/m^3)
    for (int a = 0; a < 3; ++a)
      work += 0.5 * (m.wall_stress[a] + proto_.last_stress[a]) *
              (ctx.strain[a] - proto_.last_strain[a]);
    if (work != 0.0)
      ctx.lambda = std::abs((work - (m.elastic_energy - proto_.last_elastic_energy)) / work);
  }
  if (opt_.write_files) series_.write(ctx);
  if (opt_.keep_rows) rows_.push_back(series_.values(ctx));
  proto_.last_strain = ctx.strain;
  proto_.last_stress = m.wall_stress;
  proto_.last_elastic_energy = m.elastic_energy;
  proto_.last_row_step = sim_.step_count();
  output_seconds_ += wall_seconds() - t0;
  // A failed lookup leaves a bridge without force, a lost one drops it: the run would go on as
  // a partly dry one under a wet label. Stop at the row that shows it (it is in the series).
  if (scene_.capillary.enabled) {
    const CapillaryCounters& k = sim_.capillary_counters();
    if (k.lookup_errors > 0 || k.lost_on_rebuild > 0 || cm.failed_bridges > 0)
      throw std::runtime_error(fmt::format(
          "by step {}: {} bridge force lookups failed, {} bridges were lost on list rebuilds "
          "and {} bridges could not be evaluated for the output: the table (failed nodes in "
          "the scene's range, `dem tables SCENE` counts them) or the interaction margin does "
          "not fit the scene, and the results would be wrong",
          sim_.step_count(), k.lookup_errors, k.lost_on_rebuild, cm.failed_bridges));
    // The μUNSAT identity holds exactly for bridges; interpolated ones break it by the table's
    // error. Far above what the table states, its values are not what it claims.
    if (cm.identity_residual > wet_.identity_limit)
      throw std::runtime_error(fmt::format(
          "by step {}: the uUNSAT identity residual of the bridges is {:.2e} (series column "
          "cap_identity), above the {:.2e} that the table {} allows ({}): its values are not "
          "those of bridges at its stated accuracy; check it with `dem tables SCENE --check "
          "1000`, or generate it again",
          sim_.step_count(), cm.identity_residual, wet_.identity_limit, wet_.table_path.string(),
          wet_.accuracy ? fmt::format("{:g} x its stated identity error {:.2e}",
                                      tables::kAccuracyMargin, wet_.accuracy->identity_max)
                        : std::string("it states no accuracy: the default limit")));
  }
}

void Runner::write_snapshot_() {
  if (!opt_.write_files || !scene_.snapshots) return;
  const double t0 = wall_seconds();
  const std::int64_t index = static_cast<std::int64_t>(proto_.snapshots.size());
  write_particles_vtu(opt_.output_dir / snapshot_name(index, false), sim_);
  write_box_vtu(opt_.output_dir / snapshot_name(index, true), sim_.box());
  if (scene_.capillary.enabled)
    write_bridges_vtu(opt_.output_dir / bridges_snapshot_name(index), sim_, evaluate_bridges());
  proto_.snapshots.push_back({sim_.time(), index});
  write_pvd(opt_.output_dir / output_files::kSnapshotIndex, proto_.snapshots,
            scene_.capillary.enabled);
  output_seconds_ += wall_seconds() - t0;
}

void Runner::switch_capillarity_(bool on) {
  if (on == proto_.capillary_on) return;
  proto_.capillary_on = on;
  if (on) {
    proto_.capillary_origin = sim_.time();
    sim_.set_capillarity(wet_.table, scene_.capillary.surface_tension,
                         scene_.capillary.suction_at(0.0));
    sim_.reset_capillary_counters();
  } else {
    sim_.clear_capillarity();
  }
}

void Runner::update_suction_() {
  if (!proto_.capillary_on || scene_.capillary.constant_suction()) return;
  sim_.set_suction(scene_.capillary.suction_at(sim_.time() - proto_.capillary_origin));
}

void Runner::update_contact_targets_(const StageSpec& s) {
  // σ^cont = Σ - σ^cap (Eq. 2): the walls aim at pressure + σ^cap_aa, σ^cap from the capillary
  // forces (the mechanical one, no table lookups), so that σ^cont tends to `pressure`.
  const Sym3 cap = capillary_force_stress(sim_);
  Box& box = sim_.mutable_box();
  for (int w = 0; w < 6; ++w) box.walls[w].target_stress = s.pressure + cap.diag(Box::axis_of(w));
}

bool Runner::contact_target_unreachable_(const StageSpec& s) {
  // A σ^cont target below the bridges' own pull asks the walls of an axis to pull (target
  // stress pressure + σ^cap_aa < 0), which they cannot: they lose the packing, which the bridges
  // hold together. Once it is in equilibrium off them nothing changes any more, and the stage
  // would run to max_steps.
  const Box& box = sim_.box();
  for (int a = 0; a < 3; ++a) {
    const double target = box.walls[2 * a].target_stress;
    if (target >= 0.0 || box.wall_stress(a) > 0.0) continue;
    if (unbalanced_force_ratio(sim_) > s.unbalanced_force) return false;
    fmt::print(stderr,
               "[dem] warning: stage {} ({}) stopped before its end criterion: its contact-stress "
               "target {} Pa is below the bridges' own pull along {} (sigma^cap_{}{} = {:.4g} Pa), "
               "so the {} walls would have to pull ({:.4g} Pa), which they cannot; the packing is "
               "in equilibrium off them\n",
               proto_.stage, s.name, s.pressure, "xyz"[a], "xyz"[a], "xyz"[a], target - s.pressure,
               "xyz"[a], target);
    return true;
  }
  return false;
}

void Runner::begin_stage_(const StageSpec& s) {
  if (s.friction >= 0.0) sim_.set_friction(s.friction);
  if (s.damping >= 0.0) sim_.set_damping(s.damping);
  if (scene_.capillary.enabled) {
    switch_capillarity_(scene_.capillary_on_at(proto_.stage));
    if (s.bridges == BridgeCreation::kWithinRupture) {
      const std::int64_t n = sim_.create_bridges_within_rupture();
      if (opt_.progress)
        fmt::print("[dem] stage {}: {} bridges created within the rupture distance\n", proto_.stage,
                   n);
    }
  }
  Box& box = sim_.mutable_box();
  switch (s.type) {
    case StageType::kCompress:
      for (int w = 0; w < 6; ++w) {
        Wall& wl = box.walls[w];
        wl.mode = WallMode::kStress;
        wl.target_stress = s.pressure;
        wl.max_speed = 0.5 * s.max_strain_rate * box.length(Box::axis_of(w));
      }
      if (s.contact_pressure) update_contact_targets_(s);
      break;
    case StageType::kLoad:
      for (auto& wl : box.walls) wl.mode = WallMode::kVelocity;
      for (int a = 0; a < 3; ++a) proto_.reference_length[a] = box.length(a);
      proto_.last_strain = {0.0, 0.0, 0.0};
      break;
    case StageType::kSave:
      break;
  }
}

void Runner::apply_load_velocities_(const StageSpec& s) {
  const auto d = load_direction(s.ratio);
  Box& box = sim_.mutable_box();
  for (int a = 0; a < 3; ++a) {
    // dL/dt = -ε̇_a L, shared equally by the two walls.
    const double v = 0.5 * s.strain_rate * d[a] * box.length(a);
    box.walls[2 * a].velocity = v;
    box.walls[2 * a + 1].velocity = -v;
  }
}

bool Runner::stage_finished_(const StageSpec& s, bool& met) {
  met = false;
  switch (s.type) {
    case StageType::kCompress: {
      // A contact-stress target follows σ^cap; right after a switch-on the bridges formed in
      // the first step, so the targets are set there too.
      if (s.contact_pressure && (proto_.stage_step == 1 || proto_.stage_step % s.check_every == 0))
        update_contact_targets_(s);
      if (proto_.stage_step % s.check_every == 0) {
        Box& box = sim_.mutable_box();
        for (int w = 0; w < 6; ++w)
          box.walls[w].max_speed = 0.5 * s.max_strain_rate * box.length(Box::axis_of(w));
        double err = 0.0;
        for (int a = 0; a < 3; ++a)
          err = std::max(
              err, std::abs(box.wall_stress(a) - box.walls[2 * a].target_stress) / s.pressure);
        if (err <= s.stress_tolerance && unbalanced_force_ratio(sim_) <= s.unbalanced_force) {
          met = true;
          return true;
        }
        if (s.contact_pressure && contact_target_unreachable_(s)) return true;
      }
      break;
    }
    case StageType::kLoad: {
      const auto e = strain_();
      if (std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) >= s.target_strain) {
        met = true;
        for (auto& wl : sim_.mutable_box().walls) wl.velocity = 0.0;
        return true;
      }
      break;
    }
    case StageType::kSave:
      met = true;
      return true;
  }
  if (proto_.stage_step >= s.max_steps) {
    fmt::print(stderr,
               "[dem] warning: stage {} ({}) stopped at max_steps = {} before its end "
               "criterion\n",
               proto_.stage, s.name, s.max_steps);
    if (s.type == StageType::kLoad)
      for (auto& wl : sim_.mutable_box().walls) wl.velocity = 0.0;
    return true;
  }
  return false;
}

void Runner::progress_(const StageSpec& s, bool force) {
  if (!opt_.progress || scene_.progress_seconds <= 0.0) return;
  const double now = wall_seconds();
  if (!force && now - last_progress_ < scene_.progress_seconds) return;
  last_progress_ = now;
  const double rate = (sim_.step_count() - start_step_) / std::max(1e-9, now - start_seconds_);
  const Box& box = sim_.box();
  const double p = (box.wall_stress(0) + box.wall_stress(1) + box.wall_stress(2)) / 3.0;
  const auto e = strain_();
  const double en = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  std::string eta = "--";
  if (s.type == StageType::kLoad && rate > 0.0) {
    const double steps_left =
        std::max(0.0, s.target_strain - en) / (s.strain_rate * sim_.numerics().time_step);
    const long long sec = static_cast<long long>(steps_left / rate);
    eta = fmt::format("{}:{:02d}:{:02d}", sec / 3600, (sec / 60) % 60, sec % 60);
  }
  const double solid_fraction_volume = [&] {
    double v = 0.0;
    for (double r : sim_.particles().radius) v += r * r * r;
    return 4.0 / 3.0 * std::numbers::pi * v;
  }();
  fmt::print(stderr,
             "[dem] stage {}/{} {:<9} step {:>9}  ||eps|| {:.3e}  p {:.4g} Pa  n {:.4f}  "
             "{:.0f} steps/s ({:.2f} M particle-steps/s)  ETA {}\n",
             proto_.stage + 1, scene_.stages.size(), s.name, sim_.step_count(), en, p,
             1.0 - solid_fraction_volume / box.volume(), rate,
             rate * sim_.particles().size() * 1e-6, eta);
}

bool Runner::run() {
  start_seconds_ = wall_seconds();
  start_step_ = sim_.step_count();
  stopped_by_signal_ = 0;
  if (proto_.last_row_step < 0) {
    write_row_();
    write_snapshot_();
  }
  bool all_met = true;
  while (proto_.stage < scene_.stages.size()) {
    const StageSpec& s = scene_.stages[proto_.stage];
    if (proto_.stage_step == 0) begin_stage_(s);
    bool met = false;
    for (;;) {
      bool done = false;
      if (s.type == StageType::kSave) {
        const auto path = opt_.output_dir / s.file;
        if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
        write_state_file(path, sim_);
        fmt::print("[dem] stage {} save: wrote {}\n", proto_.stage, path.string());
        done = met = true;
      } else {
        if (s.type == StageType::kLoad) apply_load_velocities_(s);
        update_suction_();
        sim_.step();
        ++proto_.stage_step;
        const std::int64_t step = sim_.step_count();
        if (step % scene_.series_every == 0) write_row_();
        if (scene_.snapshot_every > 0 && step % scene_.snapshot_every == 0) write_snapshot_();
        done = stage_finished_(s, met);
      }
      if (done) {
        if (proto_.last_row_step != sim_.step_count()) write_row_();
        if (s.type != StageType::kSave) write_snapshot_();
        const Measurement m = measure(sim_);
        if (s.type != StageType::kSave)
          fmt::print(
              "[dem] stage {} {} {}: {} steps, p = {:.4g} Pa, q = {:.4g} Pa, n = {:.4f}, "
              "z_c = {:.3f} (inner n = {:.4f}, z_c = {:.3f}), unbalanced = {:.2e}, "
              "mismatch = {:.2e}\n",
              proto_.stage, s.name, met ? "done" : "NOT MET", proto_.stage_step, m.p, m.q,
              m.porosity, m.coordination, m.porosity_inner, m.coordination_inner,
              m.unbalanced_force_ratio, m.stress_mismatch);
        if (s.type != StageType::kSave && proto_.capillary_on) {
          const CapillaryMeasurement c = measure_capillary(sim_, m, evaluate_bridges());
          const CapillaryCounters& k = sim_.capillary_counters();
          fmt::print(
              "[dem] stage {} wet: u_c = {:.4g} Pa, {} bridges ({} separated), S_w = {:.4g}, "
              "p_cap = {:.4g} Pa, p_cont = {:.4g} Pa (Eq. 5: {:.4g}), closure = {:.2e} "
              "(forces: {:.2e}), identity = {:.2e}; created {}, ruptured {}, lost {}, lookup "
              "errors {}, deep overlaps {}\n",
              proto_.stage, c.suction, c.bridges, c.separated_bridges, c.saturation, c.p_cap,
              m.p_cont, c.p_cont_eq5, c.closure, c.closure_forces, c.identity_residual,
              k.created + k.created_at_start, k.ruptured, k.lost_on_rebuild, k.lookup_errors,
              k.deep_overlaps);
          const double overlap_fraction = static_cast<double>(c.spheres_with_overlaps) /
                                          static_cast<double>(sim_.particles().size());
          const MenisciFusion fusion = scene_.capillary.fusion;
          fmt::print(
              "[dem] stage {} menisci: {} pairs of overlapping caps, {} bridges in them, {} "
              "spheres ({:.2f} %) carry one; capillary.fusion = \"{}\"\n",
              proto_.stage, c.menisci_overlaps, c.bridges_in_overlaps, c.spheres_with_overlaps,
              100.0 * overlap_fraction, menisci_fusion_name(fusion));
          if (overlap_fraction > scene_.capillary.overlap_warning)
            fmt::print(stderr,
                       "[dem] warning: stage {}: {:.2f} % of the spheres carry bridges whose "
                       "wetted caps overlap (more than capillary.overlap_warning = {:g}): there "
                       "the menisci merge into clusters, the liquid is no longer in separate "
                       "pendular bridges, and their forces, volumes and mu tensors are not those "
                       "of isolated bridges{} (series columns menisci_overlaps, "
                       "spheres_with_overlaps, bridges_in_overlaps)\n",
                       proto_.stage, 100.0 * overlap_fraction, scene_.capillary.overlap_warning,
                       fusion == MenisciFusion::kNone
                           ? ""
                           : "; their forces follow Yade's fusion convention "
                             "(capillary.fusion), not a model of merged menisci");
          if (k.deep_overlaps > 0)
            fmt::print(stderr,
                       "[dem] warning: {} bridge-steps overlapped deeper than the table covers "
                       "(gap_min = {:.3g} of R1); their force was held at the deepest "
                       "tabulated gap (series column n_bridges_deep). A table generated with "
                       "a deeper [capillary.generate] gap_min (>= -0.1) covers them\n",
                       k.deep_overlaps, wet_.table ? wet_.table->gap_min() : 0.0);
        }
        all_met = all_met && met;
        ++proto_.stage;
        proto_.stage_step = 0;
      }
      const std::int64_t step = sim_.step_count();
      // A stop request is taken after a step (not a save), as --stop-after is.
      const int requested = opt_.stop_request && s.type != StageType::kSave && !finished()
                                ? opt_.stop_request->load(std::memory_order_relaxed)
                                : 0;
      const bool stop =
          (opt_.stop_after_steps >= 0 && step - start_step_ >= opt_.stop_after_steps) ||
          requested != 0;
      if (opt_.write_files && s.type != StageType::kSave &&
          ((scene_.checkpoint_every > 0 && step % scene_.checkpoint_every == 0) || stop))
        save_checkpoint(opt_.output_dir / output_files::kCheckpoint);
      if (stop) {
        stopped_by_signal_ = requested;
        if (opt_.write_files) series_.close();
        return false;
      }
      progress_(s, false);
      if (done) break;
    }
    if (opt_.stop_at_stage_end && !finished()) return all_met;
  }
  if (opt_.write_files) {
    series_.close();
    write_state_file(opt_.output_dir / output_files::kFinalState, sim_);
  }
  return all_met;
}

}  // namespace dem
