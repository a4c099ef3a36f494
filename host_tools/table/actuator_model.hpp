// actuator_model.hpp — the EPS in the model: the road-wheel angle δ follows the command u
// through a transport delay D and a first-order lag τ, and its exact discretisation at ts.
//
//   plant (5 states):  z = [e_d, ė_d, e_φ, ė_φ, δ],  ż = Ac z + Bc w,  w(t) = u(t − D),
//                      Ac = [[A, B], [0, −1/τ]],  Bc = [0, 0, 0, 0, 1/τ]
//   delayed ZOH:       D = m·ts + θ (0 ≤ θ < ts),
//                      z[k+1] = Φ z[k] + Γ0 u[k−m] + Γ1 u[k−m−1]
//                      Φ = e^{Ac ts}, Γ0 = ∫0^{ts−θ} e^{Ac s} ds Bc,
//                      Γ1 = e^{Ac (ts−θ)} ∫0^{θ} e^{Ac s} ds Bc (0 when θ = 0)
//   augmented (dare-actuator): x = [z; c], c = [u[k−1] … u[k−nd]], nd = max(⌈D/ts⌉, 1),
//                      input Δu = u[k] − u[k−1]; x[k+1] = F x[k] + G Δu[k]
#pragma once

#include <Eigen/Dense>

#include "lateral_model.hpp"

namespace latctl {

/**
 * D = m·ts + θ. A D within 1e-6 periods of a whole number of periods is taken as exactly that
 * many (θ = 0): float32 D and ts (0.03 and 0.01) then give m = 3, not 2 and θ ≈ ts.
 * n_delay = max(⌈D/ts⌉, 1) (m when θ = 0, else m + 1).
 */
struct DelaySplit {
    int m;
    double theta_s;
    int n_delay;
};
DelaySplit split_delay(double delay_s, double ts_s);

/** The 5-state plant's Ac, Bc at one speed (lag_s > 0). */
struct ActuatedModel {
    Eigen::Matrix<double, 5, 5> a;
    Eigen::Matrix<double, 5, 1> b;
};
ActuatedModel actuated_model(const ContinuousModel &c, double lag_s);

/** Φ, Γ0, Γ1 and m of the delayed zero-order hold (formulas above). */
struct DelayedZoh {
    Eigen::Matrix<double, 5, 5> phi;
    Eigen::Matrix<double, 5, 1> g0, g1;
    int m;
};
DelayedZoh delayed_zoh(const ActuatedModel &p, double ts_s, double delay_s);

/** F, G of the augmented model with the command increment as input (n = 5 + n_delay). */
struct AugmentedModel {
    Eigen::MatrixXd f;
    Eigen::VectorXd g;
};
AugmentedModel augmented_model(const ActuatedModel &p, double ts_s, double delay_s);

/**
 * The road-wheel angle row of the delayed ZOH in closed form (what the core propagates):
 * φ = e^{−ts/τ}, g0 = 1 − e^{−(ts−θ)/τ}, g1 = e^{−(ts−θ)/τ}(1 − e^{−θ/τ}), m.
 */
struct ActuatorCoefficients {
    double phi, g0, g1;
    int m;
};
ActuatorCoefficients actuator_coefficients(double ts_s, double lag_s, double delay_s);

}  // namespace latctl
