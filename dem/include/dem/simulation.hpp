#pragma once
// The DEM engine: neighbour search (cell grid + Verlet list), contact forces, capillary bridges
// (optional, capillary.hpp), wall servo, leapfrog integration with Cundall local damping.

#include <cstdint>
#include <iosfwd>
#include <span>
#include <vector>

#include "dem/cap_overlaps.hpp"
#include "dem/capillary.hpp"
#include "dem/menisci_fusion.hpp"
#include "dem/model.hpp"

namespace dem {

/// Numerical parameters of the engine.
struct Numerics {
  double time_step = 0.0;           ///< s (> 0)
  double damping = 0.05;            ///< Cundall local damping coefficient, [0, 1)
  double verlet_skin = 0.0;         ///< m, extra search distance; the list is rebuilt when
                                    ///< displacements could have consumed it
  double interaction_margin = 0.0;  ///< m, gap below which a pair with a bridge interacts (dry:
                                    ///< 0; wet: the bridge rupture distance); such pairs never
                                    ///< leave the list
  double servo_gain = 0.25;         ///< fraction of the force error corrected per step, (0, 1]
  int threads = 0;                  ///< OpenMP threads, 0 = automatic (Simulation::team_size)
};

/// Interaction lists, made at each rebuild: the sphere pairs that may touch before the next one
/// (gap < skin), plus those with a capillary bridge up to gap < margin + skin; the sphere-wall
/// entries with gap < skin. Pairs are sorted by (first, second) with first < second, wall
/// entries by (particle, wall): the force loop relies on this order. States persist across
/// rebuilds for pairs found again.
struct Interactions {
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> second;
  std::vector<PairState> state;
  /// Per pair, its cached bridge lookup (wet runs only; empty when dry): the (r, s) half, and
  /// the gap half (the one line per bridge that the force loop reads, in pair order). Derived
  /// data: carried over on rebuilds, not saved (results do not depend on them), re-prepared
  /// when u_c changes.
  std::vector<tables::PairPoint> bridge_point;
  std::vector<tables::GapCell> bridge_cell;

  std::vector<std::uint32_t> wall_particle;
  std::vector<std::uint8_t> wall_index;
  std::vector<PairState> wall_state;
  std::vector<PairForce> wall_out;

  /// Derived (not saved): pairs with first == p are [pair_offset[p], pair_offset[p + 1]), wall
  /// entries of particle p are [wall_offset[p], wall_offset[p + 1]).
  std::vector<std::uint32_t> pair_offset;
  std::vector<std::uint32_t> wall_offset;
};

/// Accumulated wall-clock seconds per phase.
struct Timings {
  double neighbour_search = 0.0;
  double forces = 0.0;       ///< the particle pass: contact forces and the particles' leapfrog
  double integration = 0.0;  ///< the walls: their forces, servo and motion
  std::int64_t rebuilds = 0;
};

/// Critical time step (s) of the linear contact law: sqrt(m_min / k_n,max), with the smallest
/// mass and the stiffness of the largest pair (k_n/D̄ · D_max).
double critical_time_step(const Particles& particles, const ContactLaw& law);

class Simulation {
 public:
  Simulation() = default;
  /// Throws std::invalid_argument on inconsistent input (no particles, dt <= 0, ...).
  Simulation(Particles particles, Box box, ContactLaw law, Numerics numerics);

  /// Advances one time step dt.
  void step();
  void run(std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) step();
  }

  const Particles& particles() const { return particles_; }
  /// Mutable access for set-up and tests; call invalidate_neighbours() after moving spheres.
  Particles& mutable_particles() {
    particles_changed_ = true;  // masses or radii may change (the bridge lookups are redone)
    return particles_;
  }
  /// Renumbers the spheres: sphere `order[k]` becomes sphere k (a permutation of 0..n-1, e.g.
  /// locality_order()). Everything moves with them (contact and bridge histories, wall entries,
  /// Verlet references; a pair's history is mirrored when its two spheres swap ranks), so the
  /// run goes on as the same physical system, with only the summation order of the forces
  /// changed. Throws std::invalid_argument if `order` is not such a permutation.
  void reorder_particles(const std::vector<std::uint32_t>& order);
  const Box& box() const { return box_; }
  Box& mutable_box() { return box_; }
  const ContactLaw& law() const { return law_; }
  void set_friction(double friction) { law_.friction = friction; }
  /// Cundall local damping, [0, 1) (throws std::invalid_argument otherwise).
  void set_damping(double damping);
  /// Replaces the contact law and numerics (e.g. a scene applied to a saved packing).
  void configure(const ContactLaw& law, const Numerics& numerics) {
    law_ = law;
    numerics_ = numerics;
    need_rebuild_ = true;
  }
  const Numerics& numerics() const { return numerics_; }
  void set_threads(int threads) { numerics_.threads = threads; }
  /// Threads a step uses: numerics.threads, or for 0 the OpenMP default capped at one per
  /// 2,500 particles (fewer gain nothing). Results do not depend on it.
  int team_size() const;
  /// The particle pass takes as many contacts per instruction as the CPU allows, at most
  /// `lanes` (2, 4 or 8; the default 8): 8 with AVX-512F, 4 with AVX2, else 2 (SSE2; a build for
  /// an AVX CPU, PENDULAR_DEM_NATIVE, has no 2-lane pass). The same bits at every width: a
  /// run-time choice, not saved (lowered only to compare). Throws std::invalid_argument for
  /// another value.
  void set_lane_limit(int lanes);
  /// Contacts per instruction of the particle pass now (2, 4 or 8).
  int lane_width() const;
  const Interactions& interactions() const { return inter_; }
  /// Pairs of the particle pass's thread plan whose spheres belong to two threads (computed
  /// before the sweep; 0 for one thread). Planned at the next step.
  std::size_t cross_pair_count() const { return cross_pair_.size(); }

  // --- Capillary bridges (paper §3.1). The bridges themselves live in the pair states (and so
  // in state files); the model (table, u_c, γ) is not saved and must be set again after load().

  /// Switches the capillary model on (or replaces its table / parameters). Existing bridges
  /// (e.g. of a loaded wet state) are kept; new ones form at every new contact. `suction` u_c
  /// in Pa (>= 0), `surface_tension` γ in N/m (> 0). The interaction margin must cover the
  /// largest rupture gap (see Numerics). Throws std::invalid_argument on bad input.
  void set_capillarity(std::shared_ptr<const tables::Interpolator> table, double surface_tension,
                       double suction);
  /// Changes u_c (Pa); the cached lookups are re-prepared only when the value changes.
  void set_suction(double suction);
  /// Dry again: removes every bridge.
  void clear_capillarity();
  /// Forms a bridge at every sphere pair closer than its rupture gap (D < D_rupt): the start
  /// of a drying path. Returns the number of bridges created. Needs capillarity on.
  std::int64_t create_bridges_within_rupture();
  const Capillarity& capillarity() const { return cap_; }
  bool capillary_on() const { return cap_.on(); }
  /// Yade's convention for the forces of overlapping menisci (menisci_fusion.hpp), kNone by
  /// default. Anything else counts every bridge's fusion number before each force evaluation,
  /// from its filling angles at the current positions (a table lookup of δ1, δ2 per bridge),
  /// and reduces its force accordingly; kNone costs nothing. Kept through clear_capillarity();
  /// not saved (set it again after load(), as the capillary model). Throws
  /// std::invalid_argument when the capillary table holds no filling angles (set_capillarity()
  /// throws then too, with a fusion mode on).
  void set_menisci_fusion(MenisciFusion mode);
  MenisciFusion menisci_fusion() const { return fusion_; }
  /// Per listed pair (Interactions order), the fusion number its bridge had at the last force
  /// evaluation (0 without a bridge), until the lists are rebuilt. Empty unless a fusion mode
  /// was on at the last step.
  std::span<const std::uint32_t> fusion_numbers() const { return fusion_number_; }
  const CapillaryCounters& capillary_counters() const { return cap_counters_; }
  void reset_capillary_counters() { cap_counters_ = CapillaryCounters{}; }
  std::int64_t step_count() const { return step_; }
  double time() const { return time_; }  ///< s
  const Timings& timings() const { return timings_; }
  void reset_timings() { timings_ = Timings{}; }
  void invalidate_neighbours() { need_rebuild_ = true; }

  /// Writes the complete state (particles, walls, lists with history and bridges, counters) in
  /// a binary form sealed by a checksum (XXH3-64 of all its bytes); load() of it continues
  /// bit-identically (after set_capillarity() with the same table and parameters for a wet
  /// state). Throws std::runtime_error if the stream fails (write_file_atomically names the file
  /// and the OS error).
  void save(std::ostream& os) const;
  /// Reads a state from the stream's position to its end (a seekable stream). The checksum is
  /// verified before anything is parsed (versions 1-4 hold none and are read without it), then
  /// the values (validate_loaded_values_). Throws std::runtime_error on a
  /// corrupt, malformed or incompatible stream.
  static Simulation load(std::istream& is);
  /// Same, for a state that takes the next `size` bytes of the stream (inside a checkpoint).
  static Simulation load(std::istream& is, std::uint64_t size);
  /// The number of spheres a state file holds, from its header alone (nothing is allocated);
  /// the stream is left where it was. Throws std::runtime_error if it is not a state file.
  static std::uint64_t peek_sphere_count(std::istream& is);

 private:
  void rebuild_neighbours_();
  /// Load-time check of the values (finite, radii and masses > 0, spheres in the box).
  void validate_loaded_values_() const;
  void index_interactions_();
  void plan_threads_(int threads);
  void advance_particles_();
  // One thread's part of the particle pass: particles [p_begin, p_end), its own cross pairs
  // from cross_begin on (of n_cross; the sweep meets them in list order), and the cross pairs it
  // computes before the sweep, [compute_begin, compute_end) (an even share of all).
  // Its particles receive the lower ranges' cross pairs incoming_cross_[incoming_begin,
  // incoming_end).
  struct PassRange {
    std::uint32_t p_begin, p_end;
    std::size_t n_cross, cross_begin, compute_begin, compute_end, incoming_begin, incoming_end;
  };
  // What the pass computes: contacts; contacts and bridges; contacts and bridges whose forces
  // follow a fusion mode (fusion_number_ filled by count_fusions_() for this step).
  enum class Pass : std::uint8_t { kDry, kWet, kWetFused };
  // With L-wide contact kernels; entered through advance_range_baseline_, advance_range_avx2_
  // or advance_range_avx512_ (the same code compiled for AVX2 or AVX-512F).
  template <Pass kPass, class L>
  void advance_range_(const PassRange& range, double& max_d2, CapillaryCounters& events);
  template <class L>
  void advance_range_lanes_(Pass pass, const PassRange& range, double& max_d2,
                            CapillaryCounters& events);
  void advance_range_baseline_(Pass pass, const PassRange& range, double& max_d2,
                               CapillaryCounters& events);
  void advance_range_avx2_(Pass pass, const PassRange& range, double& max_d2,
                           CapillaryCounters& events);
  void advance_range_avx512_(Pass pass, const PassRange& range, double& max_d2,
                             CapillaryCounters& events);
  // Fills fusion_number_ for the listed pairs at the current positions (menisci_fusion.cpp).
  void count_fusions_();
  void advance_walls_();
  void servo_walls_();
  void invalidate_bridge_lookups_();

  Particles particles_;
  Box box_;
  ContactLaw law_;
  Numerics numerics_;
  Interactions inter_;
  Capillarity cap_;
  CapillaryCounters cap_counters_;
  MenisciFusion fusion_ = MenisciFusion::kNone;
  // Fusion mode only, remade every step: per listed pair, its bridge's caps and fusion number.
  std::vector<BridgeCaps> fusion_caps_;
  std::vector<std::uint32_t> fusion_number_;
  CapOverlapCounter fusion_counter_;
  std::int64_t step_ = 0;
  double time_ = 0.0;

  // Verlet bookkeeping: positions and wall positions at the last rebuild.
  std::vector<Vec3> reference_position_;
  std::array<double, 6> reference_wall_{};
  bool need_rebuild_ = true;
  int lane_limit_ = 8;
  bool list_margin_pairs_ = false;  // the next rebuild lists every pair within the margin
  double max_displacement_ = 0.0;   // m, largest particle displacement since the last rebuild
  // 1/m and 1/I per particle, remade when the particles may have changed.
  std::vector<double> inv_mass_, inv_inertia_;
  bool particles_changed_ = true;

  // Rebuild scratch, kept to avoid reallocation.
  Interactions scratch_;
  std::vector<std::uint32_t> cell_start_, cell_particle_, cell_of_;
  std::vector<std::vector<std::uint32_t>> thread_pairs_;

  // Thread plan of the particle pass (advance_particles_), remade after a rebuild or a change of
  // team size: thread t owns particles [thread_begin_[t], thread_begin_[t + 1]); cross_pair_
  // lists, in pair order, the pairs whose second particle belongs to a later thread than the
  // first (their forces are computed before the pass, into cross_out_).
  int planned_threads_ = 0;
  std::vector<std::uint32_t> thread_begin_;
  std::vector<std::uint32_t> cross_pair_;
  std::vector<std::size_t> thread_cross_begin_;
  std::vector<PairForce> cross_out_;
  // Per thread t, the cross pairs whose second particle it owns (indices into cross_pair_,
  // ascending): [thread_incoming_begin_[t], thread_incoming_begin_[t + 1]) of incoming_cross_.
  // A thread reads only those, not every cross pair of the threads below it.
  std::vector<std::uint32_t> incoming_cross_;
  std::vector<std::size_t> thread_incoming_begin_;

  Timings timings_;
};

}  // namespace dem
