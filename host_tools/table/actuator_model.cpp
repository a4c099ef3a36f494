// actuator_model.cpp — the actuated plant, its delayed ZOH and the augmented model.
#include "actuator_model.hpp"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

namespace latctl {
namespace {

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
constexpr double kWholePeriodSlack = 1e-6;

// e^{Ac t} and ∫0^t e^{Ac s} ds Bc, read off one exponential of [[Ac, Bc], [0, 0]]·t.
void hold(const ActuatedModel &p, double t, Mat5 *e, Vec5 *integral)
{
    Eigen::Matrix<double, 6, 6> aug = Eigen::Matrix<double, 6, 6>::Zero();
    aug.topLeftCorner<5, 5>() = p.a * t;
    aug.topRightCorner<5, 1>() = p.b * t;
    const Eigen::Matrix<double, 6, 6> x = aug.exp();
    *e = x.topLeftCorner<5, 5>();
    *integral = x.topRightCorner<5, 1>();
}

}  // namespace

DelaySplit split_delay(double delay_s, double ts_s)
{
    const double periods = delay_s / ts_s;
    const double whole = std::round(periods);
    DelaySplit s;
    if (std::fabs(periods - whole) <= kWholePeriodSlack) {
        s.m = int(whole);
        s.theta_s = 0.0;
    } else {
        s.m = int(std::floor(periods));
        s.theta_s = std::max(delay_s - double(s.m) * ts_s, 0.0);
    }
    s.n_delay = std::max(s.theta_s > 0.0 ? s.m + 1 : s.m, 1);
    return s;
}

ActuatedModel actuated_model(const ContinuousModel &c, double lag_s)
{
    ActuatedModel p;
    p.a.setZero();
    p.a.topLeftCorner<4, 4>() = c.a;
    p.a.topRightCorner<4, 1>() = c.b;
    p.a(4, 4) = -1.0 / lag_s;
    p.b.setZero();
    p.b(4) = 1.0 / lag_s;
    return p;
}

DelayedZoh delayed_zoh(const ActuatedModel &p, double ts_s, double delay_s)
{
    const DelaySplit s = split_delay(delay_s, ts_s);
    DelayedZoh z;
    z.m = s.m;
    Mat5 e_new;
    hold(p, ts_s - s.theta_s, &e_new, &z.g0);
    if (s.theta_s > 0.0) {
        Mat5 e_old;
        Vec5 int_old;
        hold(p, s.theta_s, &e_old, &int_old);
        z.phi = e_new * e_old;
        z.g1 = e_new * int_old;
    } else {
        z.phi = e_new;
        z.g1.setZero();
    }
    return z;
}

AugmentedModel augmented_model(const ActuatedModel &p, double ts_s, double delay_s)
{
    const DelayedZoh z = delayed_zoh(p, ts_s, delay_s);
    const int nd = split_delay(delay_s, ts_s).n_delay;
    const int n = 5 + nd;
    AugmentedModel a;
    a.f = Eigen::MatrixXd::Zero(n, n);
    a.g = Eigen::VectorXd::Zero(n);
    a.f.topLeftCorner<5, 5>() = z.phi;
    // u[k−j]: j = 0 is c0 + Δu (this cycle's command), j ≥ 1 is c_{j−1}
    auto add = [&](int j, const Vec5 &gamma) {
        if (j == 0) {
            a.f.block<5, 1>(0, 5) += gamma;
            a.g.head<5>() += gamma;
        } else {
            a.f.block<5, 1>(0, 5 + j - 1) += gamma;
        }
    };
    add(z.m, z.g0);
    if (!z.g1.isZero(0.0)) {
        add(z.m + 1, z.g1);
    }
    // c' = [c0 + Δu, c0, …, c_{nd−2}]
    a.f(5, 5) = 1.0;
    a.g(5) = 1.0;
    for (int i = 1; i < nd; i++) {
        a.f(5 + i, 5 + i - 1) = 1.0;
    }
    return a;
}

ActuatorCoefficients actuator_coefficients(double ts_s, double lag_s, double delay_s)
{
    const DelaySplit s = split_delay(delay_s, ts_s);
    const double e_new = std::exp(-(ts_s - s.theta_s) / lag_s);
    return {std::exp(-ts_s / lag_s), 1.0 - e_new, e_new * (1.0 - std::exp(-s.theta_s / lag_s)),
            s.m};
}

}  // namespace latctl
