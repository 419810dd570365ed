// Pair style pendular (pair_pendular.h). The contact law and the bridge life cycle are dem's own
// inline kernels (dem/model.hpp, dem/capillary.hpp), so that a pair gets the same force bits in
// both engines; this file maps LAMMPS's atoms, neighbour list and per-pair history onto them.

#include "pair_pendular.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

// LAMMPS's headers bring their bundled fmt; the project's (fmt 9) must not be seen here.
#if defined(FMT_VERSION) && FMT_VERSION >= 80000
#error "pair_pendular.cpp sees fmt >= 8: only LAMMPS's bundled fmt may be on its include path"
#endif

#include "bridge_model.hpp"
#include "dem/capillary.hpp"
#include "dem/contact_lanes.hpp"
#include "dem/model.hpp"
#include "dem/vec3.hpp"

using namespace LAMMPS_NS;

namespace {

using dem::PairState;
using dem::Vec3;

// Per-pair history, in doubles. The PairState comes first, byte for byte as dem holds it; a wet
// style adds the cache of the bridge's table lookup (its GapCell and PairPoint, valid for the
// suction and interpolator they were made with: the two keys). The point comes last: a lookup
// whose cell holds the gap reads the first 19 doubles only.
constexpr int kStateSize = sizeof(PairState) / sizeof(double);  // 9
constexpr int kKeySuction = kStateSize;                         // u_c of the cached lookup (Pa)
constexpr int kKeyEpoch = kKeySuction + 1;                      // interpolator generation
constexpr int kCell = kKeyEpoch + 1;
constexpr int kCellSize = sizeof(tables::GapCell) / sizeof(double);  // 8
constexpr int kPoint = kCell + kCellSize;
constexpr int kPointSize = sizeof(tables::PairPoint) / sizeof(double);  // 14
constexpr int kWetHistorySize = kPoint + kPointSize;                    // 33
static_assert(sizeof(tables::PairPoint) % sizeof(double) == 0);
static_assert(alignof(tables::PairPoint) <= alignof(double));
static_assert(sizeof(PairState) == 9 * sizeof(double));

// PairState offsets (dem/model.hpp): shear_force 0-2, normal 3-5, normal_force 6, flags 7.
constexpr int kShear = 0, kNormal = 3, kFlags = 7;
static_assert(offsetof(PairState, flags) == kFlags * sizeof(double));

Vec3 vec(const double* a) {
  return {a[0], a[1], a[2]};
}

void load_state(const double* h, PairState& s) {
  std::memcpy(static_cast<void*>(&s), h, sizeof s);
}
void store_state(double* h, const PairState& s) {
  std::memcpy(h, &s, sizeof s);
}

// Strict numbers: the whole text, finite.
bool parse_number(const char* text, double& value) {
  char* end = nullptr;
  value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(value);
}

constexpr const char* kKeywords =
    "theta, suction, surface_tension, kn_per_diameter, stiffness_ratio, friction, read_history";

}  // namespace

/* ---------------------------------------------------------------------- */

PairPendular::PairPendular(LAMMPS* ptr) : Pair(ptr) {
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  nondefault_history_transfer = 1;  // the shear force and normal flip, the rest is copied
  restartinfo = 0;  // restart files do not hold the style: it is given again after read_restart
  single_extra = 6;
  svector = new double[single_extra];
  nextra = kExtraCount;
  pvector = new double[nextra];
  for (int k = 0; k < nextra; ++k) pvector[k] = 0.0;
  // Placeholder for the FixNeighHistory created in init_style(), so that it keeps this
  // position in the fix list (as the granular styles do).
  fix_dummy_ = dynamic_cast<FixDummy*>(
      modify->add_fix("NEIGH_HISTORY_PENDULAR_DUMMY" + std::to_string(instance_me) + " all DUMMY"));
}

PairPendular::~PairPendular() {
  if (copymode) return;
  delete[] svector;
  delete[] pvector;
  if (!fix_history_)
    modify->delete_fix("NEIGH_HISTORY_PENDULAR_DUMMY" + std::to_string(instance_me));
  else
    modify->delete_fix("NEIGH_HISTORY_PENDULAR" + std::to_string(instance_me));
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

/* ---------------------------------------------------------------------- */

void PairPendular::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
}

void PairPendular::parse_error(const std::string& message) {
  error->all(FLERR, "pair_style pendular: " + message);
}

/* ----------------------------------------------------------------------
   pair_style pendular TABLE|none keyword value ...
------------------------------------------------------------------------- */

void PairPendular::settings(int narg, char** arg) {
  if (narg < 1)
    parse_error(std::string("missing arguments: expected TABLE.h5 (or none) then ") + kKeywords);
  table_path_ = arg[0];
  const bool wet = table_path_ != "none";
  bool have_theta = false, have_suction = false, have_gamma = false, have_kn = false,
       have_ratio = false, have_friction = false;
  suction_variable_.clear();
  history_path_.clear();
  for (int k = 1; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg) parse_error("keyword '" + key + "' needs a value");
    const char* value = arg[k + 1];
    double x = 0.0;
    auto number = [&](double lo, const char* range) {
      if (!parse_number(value, x) || !(x >= lo))
        parse_error(key + " = '" + value + "' is not a number " + range);
      return x;
    };
    if (key == "theta") {
      theta_deg_ = number(0.0, ">= 0 (degrees)");
      if (theta_deg_ >= 180.0) parse_error(key + " = '" + value + "' must be below 180 degrees");
      have_theta = true;
    } else if (key == "suction") {
      if (std::strncmp(value, "v_", 2) == 0 && value[2] != '\0') {
        suction_variable_ = value + 2;
      } else {
        if (!parse_number(value, x))
          parse_error("suction = '" + std::string(value) +
                      "' is neither a number (Pa) nor an equal-style variable v_name");
        if (x < 0.0)
          parse_error("suction = " + std::string(value) + " Pa is negative (it must be >= 0)");
        suction_ = x;
      }
      have_suction = true;
    } else if (key == "surface_tension") {
      surface_tension_ = number(0.0, "> 0 (N/m)");
      if (!(surface_tension_ > 0.0)) parse_error("surface_tension must be > 0 (N/m)");
      have_gamma = true;
    } else if (key == "kn_per_diameter") {
      kn_per_diameter_ = number(0.0, "> 0 (Pa)");
      if (!(kn_per_diameter_ > 0.0)) parse_error("kn_per_diameter must be > 0 (Pa)");
      have_kn = true;
    } else if (key == "stiffness_ratio") {
      stiffness_ratio_ = number(0.0, ">= 0");
      have_ratio = true;
    } else if (key == "read_history") {
      history_path_ = value;
    } else if (key == "friction") {
      if (std::strcmp(value, "inf") == 0)
        friction_ = std::numeric_limits<double>::infinity();
      else
        friction_ = number(0.0, ">= 0 (or inf)");
      have_friction = true;
    } else {
      parse_error("unknown keyword '" + key + "' (expected " + kKeywords + ")");
    }
  }
  auto require = [&](bool have, const char* key) {
    if (!have) parse_error(std::string("missing keyword ") + key);
  };
  require(have_kn, "kn_per_diameter");
  require(have_ratio, "stiffness_ratio");
  require(have_friction, "friction");
  bridge_file_.reset();
  bridge_model_.reset();
  if (!wet) {
    if (have_theta || have_suction || have_gamma)
      parse_error("theta, suction and surface_tension need a table (TABLE is none)");
    return;
  }
  require(have_theta, "theta");
  require(have_suction, "suction");
  require(have_gamma, "surface_tension");
  try {
    bridge_file_ = std::make_unique<pendular::lammps::BridgeFile>(
        pendular::lammps::read_bridge_file(table_path_, theta_deg_));
  } catch (const std::exception& e) {
    error->all(FLERR, e.what());
  }
}

/* ---------------------------------------------------------------------- */

void PairPendular::coeff(int narg, char** arg) {
  if (narg != 2)
    error->all(FLERR, "pair_coeff for pendular takes only the two types: pair_coeff * *");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = (jlo > i ? jlo : i); j <= jhi; j++) {
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairPendular::init_style() {
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair_style pendular requires atom_style sphere (radius, rmass, omega)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "pair_style pendular requires ghost atoms store velocity: comm_modify vel yes");
  if (strcmp(update->unit_style, "si") != 0)
    error->all(FLERR, "pair_style pendular requires units si (tables are scaled in SI)");

  // Radius range of the packing, for the table slice and the cutoff.
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    lo = std::min(lo, atom->radius[i]);
    hi = std::max(hi, atom->radius[i]);
  }
  MPI_Allreduce(&lo, &radius_min_, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&hi, &radius_max_, 1, MPI_DOUBLE, MPI_MAX, world);
  if (!(radius_min_ > 0.0) || !std::isfinite(radius_max_))
    error->all(FLERR, "pair_style pendular needs atoms of positive radius");

  const bool wet = bridge_file_ != nullptr;
  if (wet) {
    pendular::lammps::PackingRange p;
    p.radius_min = radius_min_;
    p.radius_max = radius_max_;
    p.surface_tension = surface_tension_;
    if (!suction_variable_.empty()) {
      suction_ivar_ = input->variable->find(suction_variable_.c_str());
      if (suction_ivar_ < 0)
        error->all(FLERR, "pair_style pendular: suction variable v_" + suction_variable_ +
                              " does not exist");
      if (!input->variable->equalstyle(suction_ivar_))
        error->all(FLERR, "pair_style pendular: suction variable v_" + suction_variable_ +
                              " is not equal-style");
      // A schedule may take any suction the table holds for every radius of the packing.
      const tables::Axis& s = bridge_file_->table->suction_axis();
      p.suction_min = s.min() * surface_tension_ / radius_min_ * (1.0 + 1e-8);
      p.suction_max = s.max() * surface_tension_ / radius_max_ * (1.0 - 1e-8);
      if (!(p.suction_min <= p.suction_max))
        error->all(FLERR,
                   "pair_style pendular: (r, s) outside the table: its s range cannot "
                   "hold one suction for every radius of the packing");
    } else {
      p.suction_min = p.suction_max = suction_;
    }
    try {
      auto model = std::make_unique<pendular::lammps::BridgeModel>(
          pendular::lammps::make_bridge_model(*bridge_file_, p));
      bridge_model_ = std::move(model);
    } catch (const std::exception& e) {
      error->all(FLERR, e.what());
    }
    suction_min_ = p.suction_min;
    suction_max_ = p.suction_max;
    ++model_epoch_;
    // The bridge reach plus a relative margin for the sampling of the rupture surface; a
    // bridge beyond it stops the run (compute()), it is never dropped silently.
    bridge_cut_ = 2.0 * radius_max_ + bridge_model_->rupture_distance_max * (1.0 + 1e-3);
    size_history_ = kWetHistorySize;
    beyond_contact = 1;  // FixNeighHistory keeps every listed pair's history, not only contacts
    if (suction_ivar_ >= 0) update_suction();
    if (comm->me == 0)
      utils::logmesg(lmp,
                     fmt::format("pair_style pendular: bridge cutoff {:.6g} m; per rank, "
                                 "read-only: table slice {} bytes, theta table {} bytes\n",
                                 bridge_cut_, bridge_model_->table->memory_bytes(), table_bytes()));
  } else {
    bridge_cut_ = 2.0 * radius_max_;
    size_history_ = kStateSize;
    beyond_contact = 0;
  }

  // A wet style needs every pair up to the bridge reach: a plain (cutoff) list; the granular
  // size list keeps only pairs within r_i + r_j + skin and would lose stretched bridges. A dry
  // style takes the size list, as the granular styles do.
  int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = wet ? 0 : 1;
  neighbor->requests[irequest]->history = 1;

  dt_ = update->dt;

  if (fix_history_ == nullptr) {
    const std::string cmd = "NEIGH_HISTORY_PENDULAR" + std::to_string(instance_me) +
                            " all NEIGH_HISTORY " + std::to_string(size_history_);
    fix_history_ = dynamic_cast<FixNeighHistory*>(
        modify->replace_fix("NEIGH_HISTORY_PENDULAR_DUMMY" + std::to_string(instance_me), cmd, 1));
    fix_history_->pair = this;
    history_size_made_ = size_history_;
  } else if (history_size_made_ != size_history_) {
    error->all(FLERR,
               "pair_style pendular: a redefined style cannot switch between wet and dry "
               "history; use a new input (or clear)");
  }
  if (!history_path_.empty()) read_history_file();
  const int ifix = modify->find_fix("NEIGH_HISTORY_PENDULAR" + std::to_string(instance_me));
  if (ifix < 0) error->all(FLERR, "pair_style pendular: its fix neigh/history is missing");
  fix_history_ = dynamic_cast<FixNeighHistory*>(modify->fix[ifix]);
}

/* ----------------------------------------------------------------------
   read_history FILE: lines "ID_I ID_J" then the PairState of the pair (i first): shear force
   (3, N), normal (3), normal force (N), flags (1 contact, 2 bridge, 4 lookup error), bridge
   force (N). Loaded into the neighbour history at the next force evaluation (e.g. a state
   exported from dem). Read once: a later run does not load it again.
------------------------------------------------------------------------- */

void PairPendular::read_history_file() {
  FILE* fp = fopen(history_path_.c_str(), "r");
  if (!fp)
    error->all(FLERR,
               "pair_style pendular: read_history file '" + history_path_ + "' cannot be opened");
  imported_history_.clear();
  char line[1024];
  int lineno = 0;
  while (fgets(line, sizeof line, fp)) {
    ++lineno;
    if (line[0] == '#' || line[0] == '\n') continue;
    long long a = 0, b = 0;
    unsigned long long flags = 0;
    double v[9] = {};
    const int n = sscanf(line, "%lld %lld %lg %lg %lg %lg %lg %lg %lg %llu %lg", &a, &b, &v[0],
                         &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &flags, &v[8]);
    if (n != 11 || a <= 0 || b <= 0 || a == b) {
      fclose(fp);
      error->all(FLERR, "pair_style pendular: read_history file '" + history_path_ + "' line " +
                            std::to_string(lineno) + ": expected ID_I ID_J and 9 values");
    }
    PairState st;
    st.shear_force = {v[0], v[1], v[2]};
    st.normal = {v[3], v[4], v[5]};
    st.normal_force = v[6];
    st.flags = flags & (PairState::kInContact | PairState::kBridge | PairState::kBridgeError);
    st.bridge_force = v[8];
    imported_history_[(static_cast<unsigned long long>(a) << 32) |
                      static_cast<unsigned long long>(b)] = st;
  }
  fclose(fp);
  history_path_.clear();
  imported_count_ = static_cast<bigint>(imported_history_.size());
}

void PairPendular::import_history() {
  const tagint* tag = atom->tag;
  bigint matched = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      const auto ti = static_cast<unsigned long long>(tag[i]);
      const auto tj = static_cast<unsigned long long>(tag[j]);
      double* h = &fix_history_->firstvalue[i][size_history_ * jj];
      auto it = imported_history_.find((ti << 32) | tj);
      bool flip = false;
      if (it == imported_history_.end()) {
        it = imported_history_.find((tj << 32) | ti);
        flip = true;
      }
      if (it == imported_history_.end()) continue;
      for (int k = 0; k < size_history_; ++k) h[k] = 0.0;
      store_state(h, it->second);
      if (flip)
        for (int k = 0; k < 3; ++k) {
          h[kShear + k] = -h[kShear + k];
          h[kNormal + k] = -h[kNormal + k];
        }
      if (bridge_model_) h[kKeySuction] = -1.0;  // lookup prepared at first use
      fix_history_->firstflag[i][jj] = 1;
      if (force->newton_pair || j < atom->nlocal || ti < tj) ++matched;
    }
  }
  imported_history_.clear();
  bigint total = 0;
  MPI_Allreduce(&matched, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (total != imported_count_)
    error->all(FLERR, "pair_style pendular: read_history: " + std::to_string(total) + " of " +
                          std::to_string(imported_count_) +
                          " pairs found in the neighbour list (IDs unknown, or spheres too far "
                          "apart for a bridge)");
}

/* ---------------------------------------------------------------------- */

double PairPendular::init_one(int, int) {
  return bridge_cut_;
}

void PairPendular::reset_dt() {
  dt_ = update->dt;
}

/* ---------------------------------------------------------------------- */

void PairPendular::update_suction() {
  const double u = input->variable->compute_equal(suction_ivar_);
  if (!std::isfinite(u) || u < 0.0)
    error->all(FLERR, fmt::format("pair_style pendular: suction v_{} = {} Pa is negative or not "
                                  "finite (it must be >= 0)",
                                  suction_variable_, u));
  if (u < suction_min_ || u > suction_max_)
    error->all(FLERR, fmt::format("pair_style pendular: suction v_{} = {} Pa puts (r, s) outside "
                                  "the table: for the packing's radii it must stay in [{}, {}] Pa",
                                  suction_variable_, u, suction_min_, suction_max_));
  suction_ = u;
}

/* ----------------------------------------------------------------------
   history of pair (i, j) seen as (j, i): the vectors flip, the rest is the same
------------------------------------------------------------------------- */

void PairPendular::transfer_history(double* source, double* target) {
  for (int k = 0; k < size_history_; ++k) target[k] = source[k];
  for (int k = 0; k < 3; ++k) {
    target[kShear + k] = -source[kShear + k];
    target[kNormal + k] = -source[kNormal + k];
  }
}

/* ----------------------------------------------------------------------
   the force loops: dry (contacts only) and wet (contacts and bridges), each for output steps
   (Tally: the stresses, counts and liquid volume of pvector) and for the others
------------------------------------------------------------------------- */

// What an output step adds up over this rank's pairs (pvector).
struct PairPendular::StepTally {
  dem::Sym3 cap, cont, mu_cap;
  double bridges = 0.0, contacts = 0.0, liquid = 0.0;
};

void PairPendular::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  // The setup evaluation (before a run's first step) gives the forces of the current history at
  // the current positions: no spring increment (dt = 0) and nothing stored, so that the first
  // step goes on from the history as it was (as the granular styles do).
  const bool store = update->setupflag == 0;
  const double dt = store ? dt_ : 0.0;
  if (!imported_history_.empty()) import_history();
  const bool wet = bridge_model_ != nullptr;
  if (wet && suction_ivar_ >= 0) update_suction();
  const bool tally = eflag_global != 0;  // pvector is wanted at this step

  dem::ContactLaw law;
  law.normal_stiffness_per_diameter = kn_per_diameter_;
  law.stiffness_ratio = stiffness_ratio_;
  law.friction = friction_;
  law.wall_friction = 0.0;

  StepTally t;
  // Output and virial steps take the scalar loops, which also sum the tallies; the lane loops
  // of the other steps give the same forces and states bit for bit.
  if (wet) {
    if (tally)
      wet_pairs<true>(store, dt, law, t);
    else if (evflag)
      wet_pairs<false>(store, dt, law, t);
    else
      wet_pairs_lanes<dem::lanes::Wide>(store, dt, law);
  } else if (tally) {
    dry_pairs<true>(store, dt, law, t);
  } else if (evflag) {
    dry_pairs<false>(store, dt, law, t);
  } else {
    dry_pairs_lanes<dem::lanes::Wide>(store, dt, law);
  }

  if (tally) {
    const double volume = domain->xprd * domain->yprd * domain->zprd;
    const double inv_v = 1.0 / volume;
    auto put = [&](int at, const dem::Sym3& s, double scale) {
      pvector[at + 0] = scale * s.xx;
      pvector[at + 1] = scale * s.yy;
      pvector[at + 2] = scale * s.zz;
      pvector[at + 3] = scale * s.xy;
      pvector[at + 4] = scale * s.xz;
      pvector[at + 5] = scale * s.yz;
    };
    put(kCapXX, t.cap, -inv_v);
    put(kContXX, t.cont, inv_v);
    put(kMuCapXX, t.mu_cap, -inv_v);
    pvector[kBridges] = t.bridges;
    pvector[kContacts] = t.contacts;
    pvector[kLiquidVolume] = t.liquid;
  }
  // Cumulative counters, every step (cheap), so that any step's compute pair sees them.
  pvector[kCreated] = created_;
  pvector[kRuptured] = ruptured_;
  pvector[kLookupErrors] = lookup_errors_;
  pvector[kDeepOverlaps] = deep_overlaps_;
}

/* ---------------------------------------------------------------------- */

template <bool Tally>
void PairPendular::dry_pairs(bool store, double dt, const dem::ContactLaw& law, StepTally& t) {
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double* radius = atom->radius;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int* ilist = list->ilist;
  const int* numneigh = list->numneigh;
  int** firstneigh = list->firstneigh;
  int** firsttouch = fix_history_->firstflag;
  double** firsthistory = fix_history_->firstvalue;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const Vec3 xi = vec(x[i]), vi = vec(v[i]), wi = vec(omega[i]);
    const double ri = radius[i];
    const int* jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int* touch = firsttouch[i];
    double* allhistory = firsthistory[i];
    // i's force and torque are summed here in the order of the pairs, as they would be in place
    // (no j is i), and written once.
    Vec3 fi = vec(f[i]), ti = vec(torque[i]);

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const Vec3 d = vec(x[j]) - xi;
      const double rj = radius[j];
      const double rsum = ri + rj;
      const double dist2 = dem::norm2(d);
      double* h = &allhistory[kStateSize * jj];
      if (dist2 >= rsum * rsum) {
        // Apart: a contact of the last step ends (dem's separate()). The touch flag is set
        // exactly when the state's flags are, so a pair apart is decided without its state.
        if (store && touch[jj]) {
          for (int k = 0; k < kStateSize; ++k) h[k] = 0.0;
          touch[jj] = 0;
        }
        continue;
      }
      PairState s;
      load_state(h, s);
      dem::PairForce out;
      // dem's sphere_sphere_contact past its distance test.
      const double dist = std::sqrt(dist2);
      dem::detail::touching_contact((1.0 / dist) * d, dist, vi, vec(v[j]), wi, vec(omega[j]), ri,
                                    rj, law, dt, s, out);
      if (store) {
        store_state(h, s);
        touch[jj] = 1;
      }

      fi += out.force;
      ti += (ri - out.arm_reduction) * out.moment;
      const bool j_counts = newton_pair || j < nlocal;
      if (j_counts) {
        f[j][0] -= out.force.x;
        f[j][1] -= out.force.y;
        f[j][2] -= out.force.z;
        const Vec3 tj = (rj - out.arm_reduction) * out.moment;
        torque[j][0] += tj.x;
        torque[j][1] += tj.y;
        torque[j][2] += tj.z;
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, out.force.x, out.force.y, out.force.z,
                     -d.x, -d.y, -d.z);
      if constexpr (Tally) {
        // A pair across ranks without Newton's third law is computed on both: half each.
        const double w = j_counts ? 1.0 : 0.5;
        t.cont.add_outer(s.contact_force(), d, -w);
        t.contacts += w;
      }
    }
    f[i][0] = fi.x;
    f[i][1] = fi.y;
    f[i][2] = fi.z;
    torque[i][0] = ti.x;
    torque[i][1] = ti.y;
    torque[i][2] = ti.z;
  }
}

/* ----------------------------------------------------------------------
   the dry loop of the other steps: the touching pairs go through dem's lane kernel, kW at a
   time, which performs each pair's operations of the scalar kernel (bit-identical results);
   the forces are added to the spheres in the order of the pairs, as in dry_pairs()
------------------------------------------------------------------------- */

namespace {
// LAMMPS's per-atom 3-vectors are contiguous rows of 3 doubles: read as dem's Vec3 (only read:
// forces and torques are written through LAMMPS's own arrays).
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>);
const Vec3* as_vec3(double** a) {
  return a ? reinterpret_cast<const Vec3*>(a[0]) : nullptr;
}

// The lane kernel's sums: lane l's pair (i, j) adds its force and torques to i and, with
// Newton's third law or an owned j, to j (the first `count` lanes; the others repeat a pair).
struct PairSums {
  double** f;
  double** torque;
  int nlocal;
  bool newton_pair;
  int count;
  [[gnu::always_inline]] void operator()(int l, std::uint32_t i, std::uint32_t j, const Vec3& force,
                                         const Vec3& torque_i, const Vec3& torque_j) const {
    if (l >= count) return;
    f[i][0] += force.x;
    f[i][1] += force.y;
    f[i][2] += force.z;
    torque[i][0] += torque_i.x;
    torque[i][1] += torque_i.y;
    torque[i][2] += torque_i.z;
    if (newton_pair || static_cast<int>(j) < nlocal) {
      f[j][0] -= force.x;
      f[j][1] -= force.y;
      f[j][2] -= force.z;
      torque[j][0] += torque_j.x;
      torque[j][1] += torque_j.y;
      torque[j][2] += torque_j.z;
    }
  }
};
}  // namespace

template <class L>
void PairPendular::dry_pairs_lanes(bool store, double dt, const dem::ContactLaw& law) {
  constexpr int kW = dem::lanes::kWidth<L>;
  const Vec3* x = as_vec3(atom->x);
  const Vec3* v = as_vec3(atom->v);
  const Vec3* omega = as_vec3(atom->omega);
  const double* radius = atom->radius;
  const int inum = list->inum;
  const int* ilist = list->ilist;
  const int* numneigh = list->numneigh;
  int** firstneigh = list->firstneigh;
  int** firsttouch = fix_history_->firstflag;
  double** firsthistory = fix_history_->firstvalue;
  PairSums sums{atom->f, atom->torque, atom->nlocal, force->newton_pair != 0, kW};

  // One group of touching pairs: their spheres, states (copies) and history slots.
  std::uint32_t gi[kW], gj[kW];
  PairState gs[kW];
  PairState* gsp[kW];
  double* gh[kW];
  for (int l = 0; l < kW; ++l) gsp[l] = &gs[l];
  int n = 0;
  auto run_group = [&] {
    dem::lanes::touching_contacts<L>(x, v, omega, radius, gi, gj, gsp, nullptr, law, dt, nullptr,
                                     &sums);
    if (store)
      for (int l = 0; l < sums.count; ++l) store_state(gh[l], gs[l]);
  };

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const Vec3 xi = x[i];
    const double ri = radius[i];
    const int* jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int* touch = firsttouch[i];
    double* allhistory = firsthistory[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double rsum = ri + radius[j];
      const double dist2 = dem::norm2(x[j] - xi);
      double* h = &allhistory[kStateSize * jj];
      if (dist2 >= rsum * rsum) {
        // As in dry_pairs(): a contact of the last step ends.
        if (store && touch[jj]) {
          for (int k = 0; k < kStateSize; ++k) h[k] = 0.0;
          touch[jj] = 0;
        }
        continue;
      }
      gi[n] = static_cast<std::uint32_t>(i);
      gj[n] = static_cast<std::uint32_t>(j);
      load_state(h, gs[n]);
      gh[n] = h;
      if (store) touch[jj] = 1;
      if (++n == kW) {
        run_group();
        n = 0;
      }
    }
  }
  if (n > 0) {
    // The last group, padded with repeats of its first pair (computed, neither added nor kept).
    sums.count = n;
    for (int l = n; l < kW; ++l) {
      gi[l] = gi[0];
      gj[l] = gj[0];
      gs[l] = gs[0];
    }
    run_group();
  }
}

/* ----------------------------------------------------------------------
   the wet loop of the other steps: as wet_pairs(), but a touching pair's bridge is looked up
   and settled first and its contact, with the bridge force, goes through dem's lane kernel,
   kW pairs at a time (the scalar kernel's operations: bit-identical results). A bridge apart
   takes the scalar path after the pending group is computed, so that the forces are added to
   the spheres in the order of the pairs.
------------------------------------------------------------------------- */

template <class L>
void PairPendular::wet_pairs_lanes(bool store, double dt, const dem::ContactLaw& law) {
  constexpr int kW = dem::lanes::kWidth<L>;
  const Vec3* x = as_vec3(atom->x);
  const Vec3* v = as_vec3(atom->v);
  const Vec3* omega = as_vec3(atom->omega);
  double **f = atom->f, **torque = atom->torque;
  const double* radius = atom->radius;
  const int nlocal = atom->nlocal;
  const bool newton_pair = force->newton_pair != 0;
  const int inum = list->inum;
  const int* ilist = list->ilist;
  const int* numneigh = list->numneigh;
  int** firstneigh = list->firstneigh;
  int** firsttouch = fix_history_->firstflag;
  double** firsthistory = fix_history_->firstvalue;

  const tables::Interpolator& table = *bridge_model_->table;
  const double gamma = surface_tension_;
  const double suction_per_radius = suction_ / surface_tension_;
  const double epoch = static_cast<double>(model_epoch_);
  PairSums sums{f, torque, nlocal, newton_pair, kW};

  // One group of touching pairs: their spheres, states (copies), bridge forces, history slots.
  std::uint32_t gi[kW], gj[kW];
  PairState gs[kW];
  PairState* gsp[kW];
  double gf[kW];
  double* gh[kW];
  for (int l = 0; l < kW; ++l) gsp[l] = &gs[l];
  int n = 0;
  auto run_group = [&] {
    dem::lanes::touching_contacts<L, true>(x, v, omega, radius, gi, gj, gsp, nullptr, law, dt, gf,
                                           &sums);
    if (store)
      for (int l = 0; l < sums.count; ++l) store_state(gh[l], gs[l]);
  };
  // The pending group, padded with repeats of its first pair (computed, neither added nor kept).
  auto flush = [&] {
    if (n == 0) return;
    sums.count = n;
    for (int l = n; l < kW; ++l) {
      gi[l] = gi[0];
      gj[l] = gj[0];
      gs[l] = gs[0];
      gf[l] = gf[0];
    }
    run_group();
    sums.count = kW;
    n = 0;
  };
  // The lookup cache of a bridge (wet_pairs()), when its keys hold: the cell copied (it is
  // aligned to a cache line), the point used in place, read only by a lookup whose cell does
  // not hold the gap (a deterministic prepare() may rewrite it there with the same bits).
  // Otherwise an empty cell and `fresh`, kept if a bridge follows.
  auto load_cache = [&](double* h, bool bridged, tables::PairPoint& fresh, tables::GapCell& cell,
                        bool& cached) -> tables::PairPoint& {
    cached = bridged && h[kKeySuction] == suction_ && h[kKeyEpoch] == epoch;
    if (cached) {
      std::memcpy(static_cast<void*>(&cell), h + kCell, sizeof cell);
      return *reinterpret_cast<tables::PairPoint*>(h + kPoint);
    }
    fresh.status = tables::LookupStatus::kOutOfRange;
    cell = tables::GapCell{};
    return fresh;
  };
  auto keep_bridge = [&](double* h, const PairState& s, bool cached, const tables::PairPoint& point,
                         const tables::GapCell& cell, double ri, double rj, double rsum, int j,
                         unsigned event) {
    // A filled cell holds its point's rupture gap (the point is then read only when the cell
    // is empty).
    if (s.has_bridge() && (cell.interval >= 0 || point.status == tables::LookupStatus::kOk)) {
      const double r1 = ri < rj ? ri : rj;
      const double rupture_gap = cell.interval >= 0 ? cell.rupture_gap : point.rupture_gap;
      if (rsum + rupture_gap * r1 > bridge_cut_)
        error->one(FLERR,
                   "pair_style pendular: a bridge reaches beyond the neighbour "
                   "cutoff (radii or suction outside the range seen at init)");
    }
    if (!store) return;
    if (s.has_bridge()) {
      if (!cached) {
        h[kKeySuction] = suction_;
        h[kKeyEpoch] = epoch;
        std::memcpy(h + kPoint, &point, sizeof point);
        std::memcpy(h + kCell, &cell, sizeof cell);
      } else {
        std::int32_t interval;
        std::memcpy(&interval,
                    reinterpret_cast<const char*>(h + kCell) + offsetof(tables::GapCell, interval),
                    sizeof interval);
        if (interval != cell.interval) std::memcpy(h + kCell, &cell, sizeof cell);
      }
    }
    if (event) {
      const double w = newton_pair || j < nlocal ? 1.0 : 0.5;
      if (event & dem::bridge_event::kCreated) created_ += w;
      if (event & dem::bridge_event::kRuptured) ruptured_ += w;
      if (event & dem::bridge_event::kError) lookup_errors_ += w;
      if (event & dem::bridge_event::kDeepOverlap) deep_overlaps_ += w;
    }
  };

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const Vec3 xi = x[i];
    const double ri = radius[i];
    const int* jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int* touch = firsttouch[i];
    double* allhistory = firsthistory[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double rj = radius[j];
      const double rsum = ri + rj;
      const double dist2 = dem::norm2(x[j] - xi);
      // Apart with no state (touch flag 0: the flags are 0): nothing acts, nothing is read.
      if (!touch[jj] && dist2 > rsum * rsum) continue;
      double* h = &allhistory[kWetHistorySize * jj];
      std::uint64_t flags;
      std::memcpy(&flags, h + kFlags, sizeof flags);
      const bool bridged = flags & PairState::kBridge;
      if (!bridged && dist2 > rsum * rsum) {
        if (store && flags) {
          for (int k = 0; k < kStateSize; ++k) h[k] = 0.0;
          touch[jj] = 0;
        }
        continue;
      }
      tables::PairPoint fresh;
      tables::GapCell cell;
      bool cached;
      tables::PairPoint& point = load_cache(h, bridged, fresh, cell, cached);
      if (dist2 < rsum * rsum) {
        // Touching: sphere_sphere_wet's bridge half now (dem's bridge_update with the force
        // kept for the lane kernel), its contact half in the group.
        PairState& s = gs[n];
        load_state(h, s);
        unsigned event = 0;
        if (!bridged) {
          s.flags |= PairState::kBridge;
          event = dem::bridge_event::kCreated;
        }
        const double dist = std::sqrt(dist2);
        double r1;
        const double gap = dem::detail::bridge_gap(dist, rsum, ri, rj, r1);
        double fb = 0.0;
        const tables::LookupStatus st = table.force(point, cell, gap, fb);
        event |= dem::detail::bridge_settle(
            st, fb, gap, [&] { return dem::detail::radius_ratio(ri, rj); }, r1, table,
            suction_per_radius, gamma, s, point, cell, gf[n]);
        keep_bridge(h, s, cached, point, cell, ri, rj, rsum, j, event);
        gi[n] = static_cast<std::uint32_t>(i);
        gj[n] = static_cast<std::uint32_t>(j);
        gh[n] = h;
        if (store) touch[jj] = 1;
        if (++n == kW) {
          run_group();
          n = 0;
        }
        continue;
      }
      // A bridge apart: the scalar kernel, after the pending group.
      flush();
      PairState s;
      load_state(h, s);
      dem::PairForce out;
      const unsigned event =
          dem::sphere_sphere_wet(xi, x[j], v[i], v[j], omega[i], omega[j], ri, rj, law, dt, table,
                                 suction_per_radius, gamma, s, point, cell, out);
      keep_bridge(h, s, cached, point, cell, ri, rj, rsum, j, event);
      if (store) {
        store_state(h, s);
        touch[jj] = s.flags != 0;
      }
      f[i][0] += out.force.x;
      f[i][1] += out.force.y;
      f[i][2] += out.force.z;
      const Vec3 ti = (ri - out.arm_reduction) * out.moment;
      torque[i][0] += ti.x;
      torque[i][1] += ti.y;
      torque[i][2] += ti.z;
      if (newton_pair || j < nlocal) {
        f[j][0] -= out.force.x;
        f[j][1] -= out.force.y;
        f[j][2] -= out.force.z;
        const Vec3 tj = (rj - out.arm_reduction) * out.moment;
        torque[j][0] += tj.x;
        torque[j][1] += tj.y;
        torque[j][2] += tj.z;
      }
    }
  }
  flush();
}

/* ---------------------------------------------------------------------- */

template <bool Tally>
void PairPendular::wet_pairs(bool store, double dt, const dem::ContactLaw& law, StepTally& t) {
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double* radius = atom->radius;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int* ilist = list->ilist;
  const int* numneigh = list->numneigh;
  int** firstneigh = list->firstneigh;
  int** firsttouch = fix_history_->firstflag;
  double** firsthistory = fix_history_->firstvalue;

  const tables::Interpolator& table = *bridge_model_->table;
  const double gamma = surface_tension_;
  const double suction_per_radius = suction_ / surface_tension_;
  const double epoch = static_cast<double>(model_epoch_);

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const Vec3 xi = vec(x[i]), vi = vec(v[i]), wi = vec(omega[i]);
    const double ri = radius[i];
    const int* jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int* touch = firsttouch[i];
    double* allhistory = firsthistory[i];
    // i's force and torque, summed in the order of the pairs (as in place: no j is i).
    Vec3 fi = vec(f[i]), ti = vec(torque[i]);

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      double* h = &allhistory[kWetHistorySize * jj];
      const Vec3 xj = vec(x[j]);
      const Vec3 d = xj - xi;
      const double rj = radius[j];
      const double rsum = ri + rj;
      const double dist2 = dem::norm2(d);
      // Most listed pairs are apart without a bridge: only the flags are read for them.
      std::uint64_t flags;
      std::memcpy(&flags, h + kFlags, sizeof flags);
      const bool bridged = flags & PairState::kBridge;
      // Apart and without a bridge: nothing acts (dem's separate(), without a call).
      if (!bridged && dist2 > rsum * rsum) {
        if (store && flags) {
          for (int k = 0; k < kStateSize; ++k) h[k] = 0.0;
          touch[jj] = 0;
        }
        continue;
      }
      PairState s;
      load_state(h, s);
      dem::PairForce out;
      tables::PairPoint point;
      tables::GapCell cell;
      const bool cached = bridged && h[kKeySuction] == suction_ && h[kKeyEpoch] == epoch;
      if (cached) {
        std::memcpy(static_cast<void*>(&point), h + kPoint, sizeof point);
        std::memcpy(static_cast<void*>(&cell), h + kCell, sizeof cell);
      } else {
        point.status = tables::LookupStatus::kOutOfRange;  // prepared by the kernel
        cell = tables::GapCell{};
      }
      const unsigned event =
          dem::sphere_sphere_wet(xi, xj, vi, vec(v[j]), wi, vec(omega[j]), ri, rj, law, dt, table,
                                 suction_per_radius, gamma, s, point, cell, out);
      if (s.has_bridge() && point.status == tables::LookupStatus::kOk) {
        const double r1 = ri < rj ? ri : rj;
        if (rsum + point.rupture_gap * r1 > bridge_cut_)
          error->one(FLERR,
                     "pair_style pendular: a bridge reaches beyond the neighbour "
                     "cutoff (radii or suction outside the range seen at init)");
      }
      if (store) {
        store_state(h, s);
        // The lookup cache is written back only when it changed: a new point, or a cell
        // refitted on another w interval (a bridge crosses one every 10^2-10^4 steps).
        if (s.has_bridge()) {
          if (!cached) {
            h[kKeySuction] = suction_;
            h[kKeyEpoch] = epoch;
            std::memcpy(h + kPoint, &point, sizeof point);
            std::memcpy(h + kCell, &cell, sizeof cell);
          } else {
            std::int32_t interval;
            std::memcpy(
                &interval,
                reinterpret_cast<const char*>(h + kCell) + offsetof(tables::GapCell, interval),
                sizeof interval);
            if (interval != cell.interval) std::memcpy(h + kCell, &cell, sizeof cell);
          }
        }
        touch[jj] = s.flags != 0;
      }

      const bool j_counts = newton_pair || j < nlocal;
      // A pair across ranks without Newton's third law is computed on both: half each.
      const double w = j_counts ? 1.0 : 0.5;
      if (store && event) {
        if (event & dem::bridge_event::kCreated) created_ += w;
        if (event & dem::bridge_event::kRuptured) ruptured_ += w;
        if (event & dem::bridge_event::kError) lookup_errors_ += w;
        if (event & dem::bridge_event::kDeepOverlap) deep_overlaps_ += w;
      }

      fi += out.force;
      ti += (ri - out.arm_reduction) * out.moment;
      if (j_counts) {
        f[j][0] -= out.force.x;
        f[j][1] -= out.force.y;
        f[j][2] -= out.force.z;
        const Vec3 tj = (rj - out.arm_reduction) * out.moment;
        torque[j][0] += tj.x;
        torque[j][1] += tj.y;
        torque[j][2] += tj.z;
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, out.force.x, out.force.y, out.force.z,
                     -d.x, -d.y, -d.z);
      if constexpr (Tally) tally_wet_pair(s, point, d, dist2, rsum, ri, rj, w, t);
    }
    f[i][0] = fi.x;
    f[i][1] = fi.y;
    f[i][2] = fi.z;
    torque[i][0] = ti.x;
    torque[i][1] = ti.y;
    torque[i][2] = ti.z;
  }
}

// One wet pair's share of an output step: the contact and capillary stresses, and from all the
// table's fields the liquid volume and the μ tensors (Eq. 4).
void PairPendular::tally_wet_pair(const PairState& s, const tables::PairPoint& point, const Vec3& d,
                                  double dist2, double rsum, double ri, double rj, double w,
                                  StepTally& t) const {
  if (s.in_contact()) {
    t.cont.add_outer(s.contact_force(), d, -w);
    t.contacts += w;
  }
  if (!s.has_bridge()) return;
  const double dist = std::sqrt(dist2);
  t.cap.add_outer(d, d, w * s.bridge_force / dist);
  t.bridges += w;
  if (point.status != tables::LookupStatus::kOk) return;
  const tables::Interpolator& table = *bridge_model_->table;
  const double gamma = surface_tension_;
  double r1;
  const double gap = dem::detail::bridge_gap(dist, rsum, ri, rj, r1);
  tables::BridgeQuantities q;
  double gap_eval = gap;
  tables::LookupStatus st = table.lookup(point, gap, table.fields(), q);
  if (st == tables::LookupStatus::kGapBelowRange) {
    gap_eval = dem::deepest_gap(point);
    st = table.lookup(point, gap_eval, table.fields(), q);
  }
  if (st != tables::LookupStatus::kOk) return;
  const double r1_2 = r1 * r1, r1_3 = r1_2 * r1;
  t.liquid += w * q.volume * r1_3;
  const double free_volume = (q.volume - dem::lens_volume(point.ratio, gap_eval)) * r1_3;
  const double axial = suction_ * (free_volume + q.mu_ssw_axial * r1_3) +
                       gamma * (q.mu_snw_axial + q.mu_gamma_axial) * r1_2;
  const double transverse = suction_ * (free_volume + q.mu_ssw_transverse * r1_3) +
                            gamma * (q.mu_snw_transverse + q.mu_gamma_transverse) * r1_2;
  const Vec3 e = (1.0 / dist) * d;
  t.mu_cap.xx += w * transverse;
  t.mu_cap.yy += w * transverse;
  t.mu_cap.zz += w * transverse;
  t.mu_cap.add_outer(e, e, w * (axial - transverse));
}

/* ----------------------------------------------------------------------
   one pair for compute pair/local: fforce is the normal part of the force on i over the
   distance (LAMMPS convention), svector = total force on i (3), capillary force (N, >0
   attractive), contact normal force (N), flags (1 contact, 2 bridge)
------------------------------------------------------------------------- */

double PairPendular::single(int i, int j, int, int, double rsq, double, double, double& fforce) {
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  fforce = 0.0;
  // The pair's history sits in i's list or, the other way round, in j's.
  int first = i, second = j;
  const double* h = nullptr;
  for (int pass = 0; pass < 2 && !h; ++pass) {
    if (first < list->inum || first < atom->nlocal) {
      const int jnum = list->numneigh[first];
      const int* jlist = list->firstneigh[first];
      for (int jj = 0; jj < jnum; jj++)
        if ((jlist[jj] & NEIGHMASK) == second) {
          h = &fix_history_->firstvalue[first][size_history_ * jj];
          break;
        }
    }
    if (!h) std::swap(first, second);
  }
  if (!h) return 0.0;
  PairState s;
  load_state(h, s);
  const bool wet = bridge_model_ != nullptr;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double* radius = atom->radius;
  dem::ContactLaw law;
  law.normal_stiffness_per_diameter = kn_per_diameter_;
  law.stiffness_ratio = stiffness_ratio_;
  law.friction = friction_;
  dem::PairForce out;
  const Vec3 xa = vec(x[first]), xb = vec(x[second]);
  if (wet) {
    tables::PairPoint point;
    tables::GapCell cell;
    point.status = tables::LookupStatus::kOutOfRange;
    const double rs = radius[first] + radius[second];
    if (!(s.flags & PairState::kBridge) && dem::norm2(xb - xa) > rs * rs) return 0.0;
    dem::sphere_sphere_wet(xa, xb, vec(v[first]), vec(v[second]), vec(omega[first]),
                           vec(omega[second]), radius[first], radius[second], law, 0.0,
                           *bridge_model_->table, suction_ / surface_tension_, surface_tension_, s,
                           point, cell, out);
  } else {
    dem::sphere_sphere_contact(xa, xb, vec(v[first]), vec(v[second]), vec(omega[first]),
                               vec(omega[second]), radius[first], radius[second], law, 0.0, s, out);
  }
  // Force on i: on `first` it is out.force; flip if the history was held by j.
  const double sign = first == i ? 1.0 : -1.0;
  const Vec3 fi = sign * out.force;
  const Vec3 del = vec(x[i]) - vec(x[j]);
  fforce = dem::dot(fi, del) / rsq;
  svector[0] = fi.x;
  svector[1] = fi.y;
  svector[2] = fi.z;
  svector[3] = s.bridge_force;
  svector[4] = s.normal_force;
  svector[5] = static_cast<double>(s.flags & (PairState::kInContact | PairState::kBridge));
  return 0.0;
}

/* ---------------------------------------------------------------------- */

// The bridge table of the file's θ as held (nodes, their statuses, the rupture surface).
std::size_t PairPendular::table_bytes() const {
  if (!bridge_file_) return 0;
  const tables::BridgeTable& t = *bridge_file_->table;
  return t.node_count() * (sizeof(tables::BridgeQuantities) + sizeof(tables::NodeStatus)) +
         static_cast<std::size_t>(t.ratio_size()) * t.suction_size() * sizeof(double);
}

// The read-only tables every rank holds (the per-pair history is FixNeighHistory's).
double PairPendular::memory_usage() {
  if (!bridge_model_) return 0.0;
  return static_cast<double>(bridge_model_->table->memory_bytes() + table_bytes());
}

void* PairPendular::extract(const char* name, int& dim) {
  dim = 0;
  if (strcmp(name, "bridge_cut") == 0) return &bridge_cut_;
  return nullptr;
}
