// certificate.hpp — the stability certificate of one grid row: the closed loop of the true
// plant (the nominal 5-state model with delay D and lag τ, exactly discretised at ts) and the
// controller latctl runs with that row's gains, and how much it tolerates.
//
// The controller, per method:
//   care, dare:     u[k] = −K e[k] (+ δ_f, which does not move the poles)
//   dare-actuator:  u[k] = u[k−1] − K [e[k], δ̂[k], u[k−1], …, u[k−n_delay]], with its own
//                   actuator estimate δ̂[k+1] = φ δ̂[k] + g0 u[k−m] + g1 u[k−m−1] from the
//                   commands it sent (the vehicle file's D and τ; no measured angle)
// The loop's state: the plant's z (5), δ̂ (dare-actuator only), and the commands sent
// u[k−1], …, u[k−nb] as far back as plant and controller need.
#pragma once

#include <Eigen/Dense>

#include "gain_problem.hpp"

namespace latctl {

/** Upper end of the delay-margin search (a margin reported as this means "at least"). */
constexpr double kMaxDelayMargin = 1.0;
/** The delay-margin scan: d_1 = kDelayScanStep, d_{i+1} = d_i + max(kDelayScanStep,
 * kDelayScanGrowth·d_i) (fine where margins are small, coarse where they are long and each
 * check costs most), then bisection of the first unstable step to kDelayResolution. */
constexpr double kDelayScanStep = 0.005;
constexpr double kDelayScanGrowth = 0.1;
constexpr double kDelayResolution = 1e-4;
/** The stiffness factor is scanned from 1 down to 1/kMaxStiffnessFactor and up to it. */
constexpr double kMaxStiffnessFactor = 10.0;
constexpr int kStiffnessScanSteps = 20;      // per decade, geometric
constexpr double kStiffnessResolution = 1e-4;  // relative, of the bisection

struct Certificate {
    double spectral_radius;   ///< of the nominal loop
    double delay_margin_s;    ///< smallest extra plant delay with ρ ≥ 1 (0.1 ms; ≤ kMaxDelayMargin)
    double stiffness_low;     ///< largest factor < 1 on cf, cr with ρ ≥ 1 (or 1/kMax if none)
    double stiffness_high;    ///< smallest factor > 1 with ρ ≥ 1 (or kMax if none)
};

/**
 * The spectral radius of the loop at vx with gains k (gain_count(gp) entries), the plant's cf
 * and cr multiplied by stiffness_factor and its delay lengthened by extra_delay_s (the
 * controller unchanged). Cost: one or two 6×6 exponentials and one eigenvalue problem of
 * 5 + 1 + nb states, nb ≈ (D + extra)/ts + 2.
 */
double closed_loop_radius(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k,
                          double stiffness_factor, double extra_delay_s);

/** ρ ≥ 1 for that loop? The same decision as closed_loop_radius(…) ≥ 1, cheaper for most loops
 * (power_stable proves a loop stable without the eigenvalues). */
bool closed_loop_unstable(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k,
                          double stiffness_factor, double extra_delay_s);

/**
 * The certificate at vx: ρ; the delay margin by the scan above up to kMaxDelayMargin, then
 * bisection of the first step that reaches ρ ≥ 1 down to
 * kDelayResolution (the unstable end is reported); the stiffness range by a geometric scan
 * (kStiffnessScanSteps per decade) from 1 down to 1/kMaxStiffnessFactor and up to
 * kMaxStiffnessFactor, bisected at the first crossing to kStiffnessResolution. With ρ ≥ 1 at
 * nominal the margins are 0 and [1, 1]. Cost: a few hundred loops; each loop the scans meet is
 * first tried by power_stable (riccati.hpp), and only one it cannot prove stable gets the
 * eigenvalue problem (the same ρ ≥ 1 decision).
 */
Certificate certify(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k);

}  // namespace latctl
