#pragma once
// Dormand-Prince 8(5,3) explicit Runge-Kutta integrator ("DOP853": Hairer,
// Nørsett & Wanner, Solving Ordinary Differential Equations I, 2nd ed., §II.10)
// for small, fixed-size, non-stiff systems, with one terminal event located on
// the Runge-Kutta step itself.
//
// Why not CVODES here: the bridge profile has 6 or 9 components, and CVODES
// costs ~1.3 µs of vector bookkeeping per step on this size, while Adams needs
// ~100 steps at 1e-12. DOP853 takes ~10-30 steps and keeps the state in
// registers. The event is located by Newton on the length of the last step, so
// the end point is an ordinary 8th-order step, not an interpolant.
//
// Header-only and allocation-free; the right-hand side is a template parameter
// (no virtual dispatch), and nothing here throws.

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

namespace bridge::detail {

/// Tolerances and limits of one Dop853 integration.
struct Dop853Options {
  double rel_tol = 1e-12;   ///< relative local error per step
  double abs_tol = 1e-14;   ///< absolute local error per step (units of the state)
  long max_steps = 100000;  ///< accepted-step limit
};

enum class Dop853Stop {
  kEvent,            ///< the event function crossed zero upwards; state is at the crossing
  kEndTime,          ///< t_end reached without an event
  kObserverStop,     ///< the observer asked to stop after an accepted step
  kStepLimit,        ///< max_steps accepted steps without reaching t_end
  kStepUnderflow,    ///< the step size fell below the rounding level of t
  kRhsFailure,       ///< the right-hand side failed at an accepted point
  kEventNotLocated,  ///< the event crossed zero in a step but could not be pinned down
};

inline std::string_view to_string(Dop853Stop stop) {
  switch (stop) {
    case Dop853Stop::kEvent:
      return "event";
    case Dop853Stop::kEndTime:
      return "end_time";
    case Dop853Stop::kObserverStop:
      return "observer_stop";
    case Dop853Stop::kStepLimit:
      return "step_limit";
    case Dop853Stop::kStepUnderflow:
      return "step_underflow";
    case Dop853Stop::kRhsFailure:
      return "rhs_failure";
    case Dop853Stop::kEventNotLocated:
      return "event_not_located";
  }
  return "unknown";
}

struct Dop853Result {
  Dop853Stop stop = Dop853Stop::kRhsFailure;
  double t = 0.0;      ///< where the integration stopped
  long steps = 0;      ///< accepted steps (event polishing not counted)
  long rejected = 0;   ///< rejected step attempts
  long rhs_evals = 0;  ///< right-hand-side evaluations, all of them
};

namespace dop853 {
// Coefficients of Hairer's dop853.f (the published tableau); stage i uses kA[i][0..i-1].
inline constexpr int kStages = 12;
inline constexpr double kC[kStages] = {0.0,
                                       0.526001519587677318785587544488e-01,
                                       0.789002279381515978178381316732e-01,
                                       0.118350341907227396726757197510,
                                       0.281649658092772603273242802490,
                                       0.333333333333333333333333333333,
                                       0.25,
                                       0.307692307692307692307692307692,
                                       0.651282051282051282051282051282,
                                       0.6,
                                       0.857142857142857142857142857142,
                                       1.0};
inline constexpr double kA[kStages][kStages] = {
    {},
    {5.26001519587677318785587544488e-2},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
    {2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2},
    {2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1,
     9.24834003261792003115737966543e-1},
    {3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1},
    {3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2,
     -1.7578125e-2},
    {3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1,
     1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2,
     8.27378916381402288758473766002e-3},
    {6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825,
     -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
     2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1},
    {4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468,
     -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
     1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
     -2.03312017085086261358222928593e-2},
    {-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209,
     1.09143734899672957818500254654, -8.14978701074692612513997267357,
     -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762, -3.0467644718982195003823669022},
    {2.27331014751653820792359768449, 0.0, 0.0, -1.05344954667372501984066689879e1,
     -2.00087205822486249909675718444, -1.79589318631187989172765950534e1,
     2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
     -8.87285693353062954433549289258, 1.23605671757943030647266201528e1,
     6.43392746015763530355970484046e-1}};
// 8th-order weights.
inline constexpr double kB[kStages] = {5.42937341165687622380535766363e-2,
                                       0.0,
                                       0.0,
                                       0.0,
                                       0.0,
                                       4.45031289275240888144113950566,
                                       1.89151789931450038304281599044,
                                       -5.8012039600105847814672114227,
                                       3.1116436695781989440891606237e-1,
                                       -1.52160949662516078556178806805e-1,
                                       2.01365400804030348374776537501e-1,
                                       4.47106157277725905176885569043e-2};
// kB − kE5: the embedded 5th-order weights; kBhh: the 3rd-order weights (stages 0, 8, 11).
inline constexpr double kE5[kStages] = {0.1312004499419488073250102996e-1,
                                        0.0,
                                        0.0,
                                        0.0,
                                        0.0,
                                        -0.1225156446376204440720569753e1,
                                        -0.4957589496572501915214079952,
                                        0.1664377182454986536961530415e1,
                                        -0.3503288487499736816886487290,
                                        0.3341791187130174790297318841,
                                        0.8192320648511571246570742613e-1,
                                        -0.2235530786388629525884427845e-1};
inline constexpr double kBhh[3] = {0.244094488188976377952755905512,  // stages 0, 8, 11
                                   0.733846688281611857341361741547,
                                   0.220588235294117647058823529412e-1};
}  // namespace dop853

/// DOP853 on a state of N doubles. `Rhs` is callable as
/// `bool rhs(double t, const State& u, State& du) noexcept`, false when u is
/// outside the domain of the equations (the step is then retried shorter).
template <int N>
class Dop853 {
 public:
  using State = std::array<double, N>;

  explicit Dop853(Dop853Options options) : options_(options) {}

  /// Integrates u from t0 towards t_end (> t0) until
  ///  - `event.value(u)` crosses zero from below (located to rounding on the
  ///    step length: u, t are then the state at the crossing), or
  ///  - `observe(t, u)`, called after every accepted step, returns false.
  /// `Event` provides `double value(const State&)` and
  /// `double rate(const State& u, const State& du)` (d value / dt).
  template <class Rhs, class Event, class Observer>
  Dop853Result integrate(Rhs& rhs, Event& event, Observer& observe, double t0, double t_end,
                         State& u) const noexcept {
    Dop853Result result;
    result.t = t0;
    State f;
    if (!rhs(t0, u, f)) return result;
    result.rhs_evals = 1;
    double t = t0;
    double h = initial_step_(rhs, t0, t_end, u, f, result);
    double g = event.value(u);
    State k[dop853::kStages];
    State trial;
    double err = 0.0;
    bool last_rejected = false;
    while (true) {
      if (result.steps >= options_.max_steps) {
        result.stop = Dop853Stop::kStepLimit;
        break;
      }
      // Hairer's 1.01 stretch: no sliver of a step is left before t_end.
      const bool at_end = t + 1.01 * h >= t_end;
      if (at_end) h = t_end - t;
      if (!(h > 1e-15 * std::max(std::abs(t), 1.0))) {  // also catches a NaN step
        result.stop = Dop853Stop::kStepUnderflow;
        break;
      }
      if (!attempt_(rhs, t, u, f, h, k, trial, &err, result)) {
        // Outside the equations' domain: shrink hard and retry.
        ++result.rejected;
        h *= 0.25;
        last_rejected = true;
        continue;
      }
      if (err > 1.0) {
        ++result.rejected;
        h *= std::max(0.333, 0.9 / std::pow(err, 0.125));
        last_rejected = true;
        continue;
      }
      ++result.steps;
      const double g_trial = event.value(trial);
      if (g < 0.0 && g_trial >= 0.0) {
        result.stop = locate_event_(rhs, event, t, u, f, h, g, g_trial, k, trial, result)
                          ? Dop853Stop::kEvent
                          : Dop853Stop::kEventNotLocated;
        result.t = t;
        return result;
      }
      t = at_end ? t_end : t + h;
      u = trial;
      g = g_trial;
      if (!rhs(t, u, f)) {
        result.stop = Dop853Stop::kRhsFailure;
        break;
      }
      ++result.rhs_evals;
      if (!observe(t, u)) {
        result.stop = Dop853Stop::kObserverStop;
        break;
      }
      if (at_end) {
        result.stop = Dop853Stop::kEndTime;
        break;
      }
      // Hairer's controller without step-size growth right after a rejection.
      double factor = std::min(6.0, 0.9 / std::pow(std::max(err, 1e-30), 0.125));
      if (last_rejected) factor = std::min(factor, 1.0);
      h *= std::max(factor, 0.333);
      last_rejected = false;
    }
    result.t = t;
    return result;
  }

 private:
  // One step of length h from (t, u) with derivative f. Writes the 8th-order
  // solution to `out` and the scaled error norm (≤ 1 accepts) to `err` when
  // `err` is not null. False when the right-hand side failed.
  template <class Rhs>
  bool attempt_(Rhs& rhs, double t, const State& u, const State& f, double h,
                State (&k)[dop853::kStages], State& out, double* err,
                Dop853Result& result) const noexcept {
    using namespace dop853;
    k[0] = f;
    State stage;
    for (int s = 1; s < kStages; ++s) {
      for (int i = 0; i < N; ++i) {
        double sum = 0.0;
        for (int j = 0; j < s; ++j) sum += kA[s][j] * k[j][i];
        stage[i] = u[i] + h * sum;
      }
      ++result.rhs_evals;
      if (!rhs(t + kC[s] * h, stage, k[s])) return false;
    }
    double err5 = 0.0;
    double err3 = 0.0;
    for (int i = 0; i < N; ++i) {
      double sum = 0.0;
      double sum5 = 0.0;
      for (int j = 0; j < kStages; ++j) {
        sum += kB[j] * k[j][i];
        sum5 += kE5[j] * k[j][i];
      }
      const double sum3 = sum - kBhh[0] * k[0][i] - kBhh[1] * k[8][i] - kBhh[2] * k[11][i];
      out[i] = u[i] + h * sum;
      if (err != nullptr) {
        const double scale =
            options_.abs_tol + options_.rel_tol * std::max(std::abs(u[i]), std::abs(out[i]));
        err5 += (sum5 / scale) * (sum5 / scale);
        err3 += (sum3 / scale) * (sum3 / scale);
      }
    }
    if (err != nullptr) {
      // Hairer's combination of the 5th- and 3rd-order estimates.
      const double denominator = err5 + 0.01 * err3;
      *err = denominator > 0.0 ? std::abs(h) * err5 / std::sqrt(denominator * N) : 0.0;
      if (!std::isfinite(*err)) *err = 1e30;
    }
    return true;
  }

  // Hairer's starting step: an Euler step probes the second derivative.
  template <class Rhs>
  double initial_step_(Rhs& rhs, double t0, double t_end, const State& u, const State& f,
                       Dop853Result& result) const noexcept {
    double d0 = 0.0;
    double d1 = 0.0;
    for (int i = 0; i < N; ++i) {
      const double scale = options_.abs_tol + options_.rel_tol * std::abs(u[i]);
      d0 += (u[i] / scale) * (u[i] / scale);
      d1 += (f[i] / scale) * (f[i] / scale);
    }
    d0 = std::sqrt(d0 / N);
    d1 = std::sqrt(d1 / N);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, t_end - t0);
    State probe;
    State f1;
    for (int i = 0; i < N; ++i) probe[i] = u[i] + h0 * f[i];
    ++result.rhs_evals;
    if (!rhs(t0 + h0, probe, f1)) return 0.1 * h0;
    double d2 = 0.0;
    for (int i = 0; i < N; ++i) {
      const double scale = options_.abs_tol + options_.rel_tol * std::abs(u[i]);
      d2 += ((f1[i] - f[i]) / scale) * ((f1[i] - f[i]) / scale);
    }
    d2 = std::sqrt(d2 / N) / h0;
    const double dmax = std::max(d1, d2);
    const double h1 = dmax <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / dmax, 0.125);
    return std::min({100.0 * h0, h1, t_end - t0});
  }

  // The event crossed zero inside the accepted step (t, t + h]: find the step
  // length τ with value(step(u, τ)) = 0 by safeguarded Newton, the slope coming
  // from `event.rate` at the trial end. Each trial is a full 8th-order step
  // from the last accepted point, shorter than one the error test accepted.
  // False when neither |value| nor the bracket became small (u, t are then
  // the closest point found).
  template <class Rhs, class Event>
  bool locate_event_(Rhs& rhs, Event& event, double& t, State& u, const State& f, double h,
                     double g_start, double g_end, State (&k)[dop853::kStages], State& trial,
                     Dop853Result& result) const noexcept {
    double lo = 0.0;
    double hi = h;
    double g_lo = g_start;
    double g_hi = g_end;
    State best = trial;
    double best_tau = h;
    double best_g = g_end;
    double tau = h * (-g_start) / (g_end - g_start);
    State df;
    for (int iteration = 0; iteration < 12; ++iteration) {
      if (!(tau > lo && tau < hi)) tau = 0.5 * (lo + hi);
      if (!attempt_(rhs, t, u, f, tau, k, trial, nullptr, result)) break;
      const double value = event.value(trial);
      if (std::abs(value) < std::abs(best_g)) {
        best = trial;
        best_tau = tau;
        best_g = value;
      }
      if (value < 0.0) {
        lo = tau;
        g_lo = value;
      } else {
        hi = tau;
        g_hi = value;
      }
      ++result.rhs_evals;
      double next = rhs(t + tau, trial, df) ? tau - value / event.rate(trial, df)
                                            : lo - g_lo * (hi - lo) / (g_hi - g_lo);
      if (!std::isfinite(next)) next = 0.5 * (lo + hi);
      const double change = std::abs(next - tau);
      tau = next;
      if (value == 0.0 || change <= 4e-16 * (std::abs(t) + std::abs(tau)) ||
          hi - lo <= 4e-16 * (std::abs(t) + hi)) {
        break;
      }
    }
    t += best_tau;
    u = best;
    return std::abs(best_g) <= 1e-12 || hi - lo <= 1e-13 * (std::abs(t) + hi);
  }

  Dop853Options options_;
};

}  // namespace bridge::detail
