// Pair style pendular (pair_pendular.h): its arguments, the table slice and neighbour request of
// init_style(), the history (transfer, import from a dem state) and single(). The contact law
// and the bridge life cycle are dem's own inline kernels (dem/model.hpp, dem/capillary.hpp), so
// that a pair gets the same force bits in both engines; the loops that map LAMMPS's atoms,
// neighbour list and per-pair history onto them are in pair_pendular_compute.cpp.

#include "pair_pendular.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "atom.h"
#include "bridge_model.hpp"
#include "comm.h"
#include "dem/capillary.hpp"
#include "dem/model.hpp"
#include "dem/vec3.hpp"
#include "error.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "input.h"
#include "lammps_fmt_check.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair_history.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

using namespace LAMMPS_NS;
using namespace pendular::lammps::history;

namespace {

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

// Two spheres at one position have no contact normal: an input error, not a NaN force.
void PairPendular::coincident_spheres(int i, int j) {
  error->one(FLERR, fmt::format("pair_style pendular: atoms {} and {} are at the same position "
                                "({}, {}, {}) m at step {}",
                                atom->tag[i], atom->tag[j], atom->x[i][0], atom->x[i][1],
                                atom->x[i][2], update->ntimestep));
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
  std::vector<std::string> seen;
  for (int k = 1; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg) parse_error("keyword '" + key + "' needs a value");
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      parse_error("keyword '" + key + "' is given twice");
    seen.push_back(key);
    const char* value = arg[k + 1];
    double x = 0.0;
    auto number = [&](double lo, const char* range,
                      double hi = std::numeric_limits<double>::infinity()) {
      if (!parse_number(value, x) || !(x >= lo) || !(x <= hi))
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
      const std::string range =
          fmt::format("in (0, {:g}] (N/m)", dem::Capillarity::kMaxSurfaceTension);
      surface_tension_ = number(0.0, range.c_str(), dem::Capillarity::kMaxSurfaceTension);
      if (!(surface_tension_ > 0.0)) parse_error("surface_tension must be " + range);
      have_gamma = true;
    } else if (key == "kn_per_diameter") {
      const std::string range =
          fmt::format("in [{:g}, {:g}] (Pa)", dem::ContactLaw::kMinNormalStiffnessPerDiameter,
                      dem::ContactLaw::kMaxNormalStiffnessPerDiameter);
      kn_per_diameter_ = number(dem::ContactLaw::kMinNormalStiffnessPerDiameter, range.c_str(),
                                dem::ContactLaw::kMaxNormalStiffnessPerDiameter);
      have_kn = true;
    } else if (key == "stiffness_ratio") {
      const std::string range = fmt::format("in [0, {:g}]", dem::ContactLaw::kMaxStiffnessRatio);
      stiffness_ratio_ = number(0.0, range.c_str(), dem::ContactLaw::kMaxStiffnessRatio);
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

dem::ContactLaw PairPendular::contact_law() const {
  dem::ContactLaw law;
  law.normal_stiffness_per_diameter = kn_per_diameter_;
  law.stiffness_ratio = stiffness_ratio_;
  law.friction = friction_;
  law.wall_friction = 0.0;  // no walls in the pair style (LAMMPS's fix wall/gran has its own)
  return law;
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
  const dem::ContactLaw law = contact_law();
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
