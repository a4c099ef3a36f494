// lateral_model.hpp — the error-state model of lateral dynamics (issue 2, step 1) and its
// zero-order-hold discretisation, in double precision, for the offline gain solver.
#pragma once

#include <Eigen/Dense>

namespace latctl {

using Mat4 = Eigen::Matrix4d;
using Vec4 = Eigen::Vector4d;

/** Vehicle parameters in SI (cornering stiffness negative, F = C·α). */
struct VehicleParams {
    double a_m, b_m, cf_n_rad, cr_n_rad, m_kg, iz_kg_m2;
};

/** Continuous model ė = A e + B δ at longitudinal speed vx_m_s (> 0; A has 1/vx terms). */
struct ContinuousModel {
    Mat4 a;
    Vec4 b;
};

/** Discrete model e[k+1] = Ad e[k] + Bd δ[k] (δ held constant over one sample). */
struct DiscreteModel {
    Mat4 ad;
    Vec4 bd;
};

ContinuousModel lateral_model(const VehicleParams &p, double vx_m_s);

/**
 * Zero-order hold with sample time ts_s: Ad = exp(A·ts), Bd = ∫0^ts exp(A·s) ds · B, both read
 * off exp([[A, B], [0, 0]]·ts) (Padé with scaling and squaring), so Ad and Bd are consistent
 * even where A is singular or stiff (vx → 0).
 */
DiscreteModel zero_order_hold(const ContinuousModel &c, double ts_s);

}  // namespace latctl
