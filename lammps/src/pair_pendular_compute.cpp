// Pair style pendular's force loops (pair_pendular.h): compute() and its dry and wet loops, each
// for output and virial steps (scalar, with the stresses, counts and liquid volume of pvector)
// and for the others (dem's SIMD lane kernel, the same bits). The pair's setup, history import
// and single() are in pair_pendular.cpp.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "atom.h"
#include "bridge_model.hpp"
#include "dem/capillary.hpp"
#include "dem/contact_lanes.hpp"
#include "dem/model.hpp"
#include "dem/vec3.hpp"
#include "domain.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "lammps_fmt_check.h"
#include "neigh_list.h"
#include "pair_history.h"
#include "pair_pendular.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace pendular::lammps::history;

namespace {
// LAMMPS's per-atom rows of 3 doubles (forces, torques): set, add or subtract a Vec3.
[[gnu::always_inline]] inline void put_row(double* row, const Vec3& v) {
  row[0] = v.x;
  row[1] = v.y;
  row[2] = v.z;
}
[[gnu::always_inline]] inline void add_row(double* row, const Vec3& v) {
  row[0] += v.x;
  row[1] += v.y;
  row[2] += v.z;
}
[[gnu::always_inline]] inline void sub_row(double* row, const Vec3& v) {
  row[0] -= v.x;
  row[1] -= v.y;
  row[2] -= v.z;
}
// j's share of a pair's result (`out` is i's): minus the force, and the torque
// (r_j - arm reduction) × moment.
[[gnu::always_inline]] inline void add_reaction(double* force_j, double* torque_j,
                                                const dem::PairForce& out, double rj) {
  sub_row(force_j, out.force);
  add_row(torque_j, (rj - out.arm_reduction) * out.moment);
}
}  // namespace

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

  const dem::ContactLaw law = contact_law();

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
      if (dist2 == 0.0) [[unlikely]]
        coincident_spheres(i, j);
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
      if (j_counts) add_reaction(f[j], torque[j], out, rj);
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
    put_row(f[i], fi);
    put_row(torque[i], ti);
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
    add_row(f[i], force);
    add_row(torque[i], torque_i);
    if (newton_pair || static_cast<int>(j) < nlocal) {
      sub_row(f[j], force);
      add_row(torque[j], torque_j);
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
      if (dist2 == 0.0) [[unlikely]]
        coincident_spheres(i, j);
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
      // The history four pairs ahead (its state, keys and cell: the first 152 of its 264 bytes,
      // in 3 or 4 cache lines), requested now: on a packing larger than the caches the loop
      // otherwise waits on each pair's first read of it (docs/lammps.md, Performance). Past the
      // last pair it is the next sphere's, in the same page, or no valid address: a prefetch
      // never faults (the addresses are integers, not pointers past the array).
      const std::uintptr_t ahead =
          reinterpret_cast<std::uintptr_t>(allhistory) +
          sizeof(double) * kWetHistorySize * static_cast<std::size_t>(jj + 4);
      for (const std::uintptr_t offset : {0, 64, 128, 151})
        __builtin_prefetch(reinterpret_cast<const void*>(ahead + offset), 1);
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
      if (dist2 == 0.0) [[unlikely]]
        coincident_spheres(i, j);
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
      add_row(f[i], out.force);
      add_row(torque[i], (ri - out.arm_reduction) * out.moment);
      if (newton_pair || j < nlocal) add_reaction(f[j], torque[j], out, rj);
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
      if (dist2 == 0.0) [[unlikely]]
        coincident_spheres(i, j);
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
      if (j_counts) add_reaction(f[j], torque[j], out, rj);
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, out.force.x, out.force.y, out.force.z,
                     -d.x, -d.y, -d.z);
      if constexpr (Tally) tally_wet_pair(s, point, d, dist2, rsum, ri, rj, w, t);
    }
    put_row(f[i], fi);
    put_row(torque[i], ti);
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
