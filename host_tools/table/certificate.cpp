// certificate.cpp — closed-loop spectral radius, delay margin and stiffness range of a row.
#include "certificate.hpp"

#include <algorithm>
#include <cmath>

#include "actuator_model.hpp"

namespace latctl {
namespace {

// The loop's transition matrix (see certificate.hpp for its state).
Eigen::MatrixXd closed_loop_matrix(const GainProblem &gp, double vx_m_s,
                                   const Eigen::RowVectorXd &k, double stiffness_factor,
                                   double extra_delay_s)
{
    VehicleParams plant = gp.vehicle;
    plant.cf_n_rad *= stiffness_factor;
    plant.cr_n_rad *= stiffness_factor;
    const DelayedZoh z = delayed_zoh(actuated_model(lateral_model(plant, vx_m_s), gp.actuator_lag_s),
                                     gp.ts_s, gp.actuator_delay_s + extra_delay_s);
    const bool increments = gp.method == LAT_METHOD_DARE_ACTUATOR;
    const ActuatorCoefficients c =
        actuator_coefficients(gp.ts_s, gp.actuator_lag_s, gp.actuator_delay_s);
    const int nd = increments ? int(k.size()) - 5 : 0;
    const int nb = std::max({nd, z.m + 2, increments ? c.m + 2 : 1});
    const int hist = increments ? 6 : 5;  // index of u[k−1]
    const int n = hist + nb;
    // u[k] as a row over the loop state
    Eigen::RowVectorXd u_now = Eigen::RowVectorXd::Zero(n);
    u_now.head<4>() = -k.head<4>();
    if (increments) {
        u_now(5) = -k(4);
        u_now.segment(hist, nd) -= k.segment(5, nd);
        u_now(hist) += 1.0;
    }
    auto u_ago = [&](int j) -> Eigen::RowVectorXd {
        if (j == 0) {
            return u_now;
        }
        Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
        r(hist + j - 1) = 1.0;
        return r;
    };
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    m.topLeftCorner<5, 5>() = z.phi;
    m.topRows<5>() += z.g0 * u_ago(z.m) + z.g1 * u_ago(z.m + 1);
    if (increments) {
        m(5, 5) += c.phi;
        m.row(5) += c.g0 * u_ago(c.m) + c.g1 * u_ago(c.m + 1);
    }
    m.row(hist) = u_now;
    for (int i = 1; i < nb; i++) {
        m(hist + i, hist + i - 1) = 1.0;
    }
    return m;
}

// Bisection between a stable lo and an unstable hi until hi − lo ≤ width (or, geometric,
// hi/lo − 1 ≤ width); returns the unstable end.
template <typename Unstable>
double bisect(double lo, double hi, double width, bool geometric, Unstable unstable)
{
    while (geometric ? std::fabs(hi / lo - 1.0) > width : hi - lo > width) {
        const double mid = geometric ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
        (unstable(mid) ? hi : lo) = mid;
    }
    return hi;
}

double stiffness_limit(const GainProblem &gp, double vx, const Eigen::RowVectorXd &k, bool up)
{
    const double ratio = std::pow(10.0, 1.0 / kStiffnessScanSteps);
    const int steps = int(std::lround(std::log10(kMaxStiffnessFactor) * kStiffnessScanSteps));
    auto unstable = [&](double s) { return closed_loop_unstable(gp, vx, k, s, 0.0); };
    double last = 1.0;
    for (int i = 1; i <= steps; i++) {
        const double s = up ? std::pow(ratio, i) : std::pow(ratio, -i);
        if (unstable(s)) {
            return bisect(last, s, kStiffnessResolution, true, unstable);
        }
        last = s;
    }
    return up ? kMaxStiffnessFactor : 1.0 / kMaxStiffnessFactor;
}

}  // namespace

// Most loops the scans meet are well inside: power_stable settles those without the eigenvalue
// problem (same answer; the eigenvalues decide every loop it cannot prove stable).
bool closed_loop_unstable(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k,
                          double stiffness_factor, double extra_delay_s)
{
    const Eigen::MatrixXd m = closed_loop_matrix(gp, vx_m_s, k, stiffness_factor, extra_delay_s);
    return !power_stable(m, kStableSquarings) && m.eigenvalues().cwiseAbs().maxCoeff() >= 1.0;
}

double closed_loop_radius(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k,
                          double stiffness_factor, double extra_delay_s)
{
    return closed_loop_matrix(gp, vx_m_s, k, stiffness_factor, extra_delay_s)
        .eigenvalues()
        .cwiseAbs()
        .maxCoeff();
}

Certificate certify(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k)
{
    Certificate c{closed_loop_radius(gp, vx_m_s, k, 1.0, 0.0), 0.0, 1.0, 1.0};
    if (!(c.spectral_radius < 1.0)) {
        return c;
    }
    auto unstable = [&](double d) { return closed_loop_unstable(gp, vx_m_s, k, 1.0, d); };
    c.delay_margin_s = kMaxDelayMargin;
    for (double last = 0.0, d = kDelayScanStep; last < kMaxDelayMargin;
         last = d, d = std::min(d + std::max(kDelayScanStep, kDelayScanGrowth * d), kMaxDelayMargin)) {
        if (unstable(d)) {
            c.delay_margin_s = bisect(last, d, kDelayResolution, false, unstable);
            break;
        }
    }
    c.stiffness_low = stiffness_limit(gp, vx_m_s, k, false);
    c.stiffness_high = stiffness_limit(gp, vx_m_s, k, true);
    return c;
}

}  // namespace latctl
