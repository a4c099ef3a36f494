// robust_design.hpp — the generator makes its own margins (method dare-actuator): the weights
// the file asks for are kept wherever the loop already tolerates the uncertainty the file
// declares, and moved along one fixed, documented path toward yaw damping and a softer steering
// rate where it does not.
//
// The uncertainty (the vehicle file's certificate keys): an EPS slower by min_delay_margin and
// a common factor on cf and cr anywhere in min_stiffness_factor_range. In the error model every
// tyre term is cf/m, cr/m, cf/iz or cr/iz, so a common factor f on m and iz is the stiffness
// factor 1/f: [0.7, 1.4] covers mass and inertia from −29 % to +43 % as well.
// The corners: that extra delay with the stiffness factor at lo, 1 and hi. A speed meets them
// when all three loops (certificate.hpp) have ρ < 1.
//
// The path, one parameter λ ≥ 0 (s²), from the file's weights q, r at that speed:
//   q(λ) = [q1, q2, q3, q4 + λ·q3],  r(λ) = r·(1 + λ)
// i.e. a yaw-rate-error weight λ·q3 (damps the yaw mode an oversteering car, or a slow EPS,
// leaves weakly damped) with the steering-rate weight raised alike, so the added damping does
// not buy bandwidth the delayed EPS cannot give. λ takes the steps kLambdaSteps.
//
// Over speed: λ is chosen at knot speeds (the file's weight speeds and kLambdaKnots, within
// [v_min, v_max]) and the weights are interpolated linearly between the knots (so the gains stay
// smooth and the table small; each knot where the weights bend is a segment boundary of the
// auto grid). Greedy: start at λ = 0 everywhere; an interval between two knots whose first
// check speed short of a corner (kChecksPerInterval, evenly spaced, ends included) lies in its
// first half raises λ at its left knot by one step, in its second half at its right knot, at
// the middle at both (the other knot once the nearer is at the path's end); repeat until every
// check speed meets its corners or the knots are at the path's end. Interior knots on a
// straight line between their neighbours are dropped (no kink). Where nothing needs to change
// the file's schedule is kept as it is (the same table as before).
#pragma once

#include <string>
#include <vector>

#include "gain_problem.hpp"

namespace latctl {

/** λ's steps along the path (s²); the last is the path's end. */
constexpr double kLambdaSteps[] = {0.0, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0};
/** Knot speeds (m/s) besides the file's weight speeds, where λ may change. */
constexpr double kLambdaKnots[] = {10.0, 20.0, 30.0, 40.0};
constexpr int kChecksPerInterval = 5;

/** What the file asks the table to tolerate. */
struct Corners {
    double extra_delay_s;
    double stiffness_low, stiffness_high;
};

Corners corners_from(const vehicle_file_t &vf);

/** The weights at `base` moved by λ along the path. */
LqrWeights path_weights(const LqrWeights &base, double lambda);

/** True when the loop with gains k at vx is stable at every corner. */
bool corners_met(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k,
                 const Corners &c);

struct RobustKnot {
    double v_m_s;
    double lambda;
    LqrWeights weights;  ///< the effective weights at this speed
    bool met;            ///< every check speed of the intervals beside it meets the corners
};

struct RobustDesign {
    bool ok = false;              ///< false: a Riccati solve failed (error, bad_speed)
    bool changed = false;         ///< some λ > 0: gp's schedule is the knots' effective one
    std::vector<RobustKnot> knots;
    double bad_speed = 0.0;
    std::string error;
};

/**
 * Choose λ per knot for gp (dare-actuator only; other methods are returned unchanged, ok) and,
 * when any λ > 0, replace gp->weights by the knots' effective weights (gp->solved cleared).
 * Cost: a few hundred DARE solves and three loop checks each (well under a second).
 */
RobustDesign robust_design(GainProblem *gp, const Corners &c);

}  // namespace latctl
