// gain_problem.hpp — what one table solves: the vehicle, the weight schedule, the actuator and
// the method, read from a vehicle file, and the LQR gain K(vx) at any speed.
#pragma once

#include <map>
#include <vector>

extern "C" {
#include "vehicle_file.h"
}
#include "riccati.hpp"

namespace latctl {

/** One row of the weight schedule (q, r at a speed). */
struct WeightPoint {
    double v_m_s;
    LqrWeights w;
};

struct GainProblem {
    VehicleParams vehicle;
    std::vector<WeightPoint> weights;  ///< 1..8 rows, increasing speed
    lat_method_t method;
    double ts_s;
    double actuator_delay_s, actuator_lag_s;
    double v_min_m_s, v_max_m_s;
    /** solve_gain's answers by speed (without P): the auto grid, the final check and the rows
     * ask for the same speeds again. Filled by solve_gain from one thread only. */
    mutable std::map<double, RiccatiSolution> solved;
};

/** The file's float32 values widened to double: a table's header alone reproduces its gains. */
GainProblem gain_problem_from(const vehicle_file_t &vf);

/** q and r at vx: linear in v between the schedule's speeds, clamped at its ends. */
LqrWeights weights_at(const GainProblem &gp, double vx_m_s);

/** Gains per row: 4 for CARE/DARE, 5 + n_delay for DARE-ACTUATOR. */
int gain_count(const GainProblem &gp);

/**
 * K at vx_m_s (> 0) by the method's Riccati equation; see riccati.hpp for `ok`.
 *   care:          CARE of (A, B) with diag(q), r
 *   dare:          DARE of the ZOH model (Ad, Bd) with diag(q), r (not scaled by ts, as dlqr)
 *   dare-actuator: DARE of the augmented model (actuator_model.hpp) with
 *                  Q_d = diag(q, 0, …)·ts and R_d = r/ts (the sampled Σ eᵀQe·ts + r·(Δu/ts)²·ts)
 * Memoised in gp.solved (the same speed gives the same answer; `p` is left empty).
 */
RiccatiSolution solve_gain(const GainProblem &gp, double vx_m_s);

using Gains = std::vector<double>;

/**
 * Each gain's largest |value| over [v_min, v_max], sampled at kScaleSamples geometrically spaced
 * speeds (the gains change fastest at low speed): the scale the interpolation error is relative to.
 * Returns false and the failing speed in *bad_speed when a solve fails.
 */
constexpr int kScaleSamples = 2001;
bool gain_scale(const GainProblem &gp, Gains *scale, double *bad_speed, std::string *why);

/** The geometric sample speeds used by gain_scale (and by the auto grid's curvature estimate). */
std::vector<double> geometric_speeds(double v_min, double v_max, int n);

/** The schedule's speeds strictly inside (v_min, v_max): where the gains may have a kink. */
std::vector<double> weight_kinks(const GainProblem &gp);

}  // namespace latctl
