// lateral_model.cpp — A(vx), B and their zero-order-hold discretisation.
#include "lateral_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace latctl {

ContinuousModel lateral_model(const VehicleParams &p, double vx_m_s)
{
    const double cf = p.cf_n_rad, cr = p.cr_n_rad, a = p.a_m, b = p.b_m;
    const double m = p.m_kg, iz = p.iz_kg_m2, v = vx_m_s;
    ContinuousModel c;
    c.a << 0.0, 1.0, 0.0, 0.0,
        0.0, (cf + cr) / (m * v), -(cf + cr) / m, (a * cf - b * cr) / (m * v),
        0.0, 0.0, 0.0, 1.0,
        0.0, (a * cf - b * cr) / (iz * v), -(a * cf - b * cr) / iz, (a * a * cf + b * b * cr) / (iz * v);
    c.b << 0.0, -cf / m, 0.0, -a * cf / iz;
    return c;
}

DiscreteModel zero_order_hold(const ContinuousModel &c, double ts_s)
{
    Eigen::Matrix<double, 5, 5> aug = Eigen::Matrix<double, 5, 5>::Zero();
    aug.topLeftCorner<4, 4>() = c.a * ts_s;
    aug.topRightCorner<4, 1>() = c.b * ts_s;
    const Eigen::Matrix<double, 5, 5> e = aug.exp();
    return DiscreteModel{e.topLeftCorner<4, 4>(), e.topRightCorner<4, 1>()};
}

}  // namespace latctl
