// Pair style pendular: the project's linear elastic-frictional contact law (dem's kernels) and
// table-driven capillary bridges in one style, with per-pair history kept by FixNeighHistory.
//
//   pair_style pendular TABLE.h5 theta DEG suction PA|v_name surface_tension N/m &
//              kn_per_diameter PA stiffness_ratio X friction MU|inf [read_history FILE]
//   pair_style pendular none kn_per_diameter PA stiffness_ratio X friction MU|inf   (dry)
//   pair_coeff * *
//
// docs/lammps.md is the command reference. Besides LAMMPS headers this header includes only
// dem/model.hpp (no fmt): the project's fmt never reaches it (LAMMPS bundles its own).

#ifdef PAIR_CLASS
// clang-format off
PairStyle(pendular,PairPendular);
// clang-format on
#else

#ifndef PENDULAR_LAMMPS_PAIR_PENDULAR_H
#define PENDULAR_LAMMPS_PAIR_PENDULAR_H

#include <cstddef>
#include <memory>
#include <string>
#include <unordered_map>

#include "dem/model.hpp"
#include "pair.h"

namespace tables {
struct PairPoint;
}  // namespace tables
namespace pendular::lammps {
struct BridgeFile;
struct BridgeModel;
}  // namespace pendular::lammps

namespace LAMMPS_NS {

class PairPendular : public Pair {
 public:
  explicit PairPendular(class LAMMPS* ptr);
  ~PairPendular() override;
  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;
  void reset_dt() override;
  void transfer_history(double* source, double* target) override;
  double single(int i, int j, int itype, int jtype, double rsq, double factor_coul,
                double factor_lj, double& fforce) override;
  double memory_usage() override;
  void* extract(const char* name, int& dim) override;

  /// Entries of pvector (compute pair ID all pair pendular: c_ID[k + 1]).
  enum Extra {
    kCapXX = 0,     // σ^cap, Love-Weber of the capillary forces (Pa), xx yy zz xy xz yz
    kContXX = 6,    // σ^cont, Love-Weber of the sphere-sphere contact forces (Pa)
    kBridges = 12,  // bridges now
    kContacts,      // sphere-sphere contacts now
    kCreated,       // bridges formed since the pair style was defined
    kRuptured,      // bridges ruptured since then
    kLiquidVolume,  // total liquid volume of the bridges (m^3), output steps only
    kMuCapXX,       // σ^cap from the μ tensors (paper Eq. 4, Pa), output steps only
    kLookupErrors = kMuCapXX + 6,  // bridge-steps without a force (table does not fit)
    kDeepOverlaps,                 // bridge-steps deeper than tabulated (force held)
    kExtraCount
  };

 protected:
  void allocate();
  void parse_error(const std::string& message);
  [[noreturn]] void coincident_spheres(int i, int j);  // error: i and j at one position
  dem::ContactLaw contact_law() const;                 // the contact law of the style's arguments
  void update_suction();
  void read_history_file();
  void import_history();
  std::size_t table_bytes() const;
  // The force loops (pair_pendular_compute.cpp). Tally: an output step, whose stresses, counts and
  // liquid volume (pvector) are summed in the StepTally.
  struct StepTally;
  template <bool Tally>
  void dry_pairs(bool store, double dt, const dem::ContactLaw& law, StepTally& t);
  template <class L>  // dem's lane type: kWidth<L> touching pairs per kernel call
  void dry_pairs_lanes(bool store, double dt, const dem::ContactLaw& law);
  template <class L>  // touching pairs kWidth<L> at a time, their bridges looked up first
  void wet_pairs_lanes(bool store, double dt, const dem::ContactLaw& law);
  template <bool Tally>
  void wet_pairs(bool store, double dt, const dem::ContactLaw& law, StepTally& t);
  void tally_wet_pair(const dem::PairState& s, const tables::PairPoint& point, const dem::Vec3& d,
                      double dist2, double rsum, double ri, double rj, double w,
                      StepTally& t) const;

  // Contact law.
  double kn_per_diameter_ = 0.0;  // k_n / D̄ (Pa)
  double stiffness_ratio_ = 0.0;  // k_t / k_n (-)
  double friction_ = 0.0;         // μ (-), may be +inf
  // Capillarity (wet when bridge_file_ is set).
  std::unique_ptr<pendular::lammps::BridgeFile> bridge_file_;
  std::unique_ptr<pendular::lammps::BridgeModel> bridge_model_;
  std::string table_path_;
  double theta_deg_ = 0.0;
  double suction_ = 0.0;                          // u_c now (Pa)
  double suction_min_ = 0.0, suction_max_ = 0.0;  // what a variable may take (Pa)
  std::string suction_variable_;                  // equal-style variable name, or empty
  int suction_ivar_ = -1;
  double surface_tension_ = 0.0;  // γ (N/m)
  double radius_min_ = 0.0, radius_max_ = 0.0;
  double bridge_cut_ = 0.0;    // m, largest centre distance a bridge reaches (list cutoff)
  int model_epoch_ = 0;        // bumped when the interpolator is rebuilt (cached lookups expire)
  int size_history_ = 9;       // doubles of history per pair
  int history_size_made_ = 0;  // size_history of the FixNeighHistory made

  std::string history_path_;  // read_history FILE, until read
  std::unordered_map<unsigned long long, dem::PairState> imported_history_;  // (ID_I, ID_J)
  bigint imported_count_ = 0;

  double dt_ = 0.0;
  class FixDummy* fix_dummy_ = nullptr;
  class FixNeighHistory* fix_history_ = nullptr;
  int neighprev_ = 0;

  // Cumulative event counts of this rank (pvector adds the ranks).
  double created_ = 0.0, ruptured_ = 0.0, lookup_errors_ = 0.0, deep_overlaps_ = 0.0;
};

}  // namespace LAMMPS_NS

#endif
#endif
