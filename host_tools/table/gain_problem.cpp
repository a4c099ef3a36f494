// gain_problem.cpp — vehicle file → Riccati problem, and K(vx).
#include "gain_problem.hpp"

#include <cmath>

#include "actuator_model.hpp"

namespace latctl {

GainProblem gain_problem_from(const vehicle_file_t &vf)
{
    const lat_vehicle_t &v = vf.vehicle;
    GainProblem gp;
    gp.vehicle = {double(v.a_m), double(v.b_m), double(v.cf_n_rad), double(v.cr_n_rad),
                  double(v.m_kg), double(v.iz_kg_m2)};
    for (uint32_t i = 0; i < vf.n_weights; i++) {
        const float *q = vf.q[i];
        gp.weights.push_back({double(vf.weight_speeds_m_s[i]),
                              {Vec4(double(q[0]), double(q[1]), double(q[2]), double(q[3])),
                               double(vf.r[i])}});
    }
    gp.method = vf.method;
    gp.ts_s = double(vf.ts_s);
    gp.actuator_delay_s = double(vf.actuator_delay_s);
    gp.actuator_lag_s = double(vf.actuator_lag_s);
    gp.v_min_m_s = double(vf.v_min_m_s);
    gp.v_max_m_s = double(vf.v_max_m_s);
    return gp;
}

LqrWeights weights_at(const GainProblem &gp, double vx_m_s)
{
    const std::vector<WeightPoint> &w = gp.weights;
    if (vx_m_s <= w.front().v_m_s) {
        return w.front().w;
    }
    for (size_t i = 1; i < w.size(); i++) {
        if (vx_m_s < w[i].v_m_s) {
            const double f = (vx_m_s - w[i - 1].v_m_s) / (w[i].v_m_s - w[i - 1].v_m_s);
            return {w[i - 1].w.q + f * (w[i].w.q - w[i - 1].w.q),
                    w[i - 1].w.r + f * (w[i].w.r - w[i - 1].w.r)};
        }
    }
    return w.back().w;
}

int gain_count(const GainProblem &gp)
{
    return gp.method == LAT_METHOD_DARE_ACTUATOR
               ? 5 + split_delay(gp.actuator_delay_s, gp.ts_s).n_delay
               : LAT_N_STATES;
}

namespace {

RiccatiSolution solve_gain_uncached(const GainProblem &gp, double vx_m_s)
{
    const ContinuousModel c = lateral_model(gp.vehicle, vx_m_s);
    const LqrWeights w = weights_at(gp, vx_m_s);
    switch (gp.method) {
    case LAT_METHOD_CARE:
        return solve_care(c, w);
    case LAT_METHOD_DARE: {
        const DiscreteModel d = zero_order_hold(c, gp.ts_s);
        return solve_dare({d.ad, d.bd, Eigen::MatrixXd(w.q.asDiagonal()), w.r});
    }
    case LAT_METHOD_DARE_ACTUATOR: {
        const AugmentedModel a =
            augmented_model(actuated_model(c, gp.actuator_lag_s), gp.ts_s, gp.actuator_delay_s);
        Eigen::MatrixXd q = Eigen::MatrixXd::Zero(a.f.rows(), a.f.cols());
        q.topLeftCorner<4, 4>() = Mat4(w.q.asDiagonal()) * gp.ts_s;
        return solve_dare({a.f, a.g, q, w.r / gp.ts_s});
    }
    }
    RiccatiSolution bad;
    bad.error = "unknown method";
    return bad;
}

}  // namespace

RiccatiSolution solve_gain(const GainProblem &gp, double vx_m_s)
{
    const auto hit = gp.solved.find(vx_m_s);
    if (hit != gp.solved.end()) {
        return hit->second;
    }
    RiccatiSolution s = solve_gain_uncached(gp, vx_m_s);
    s.p.resize(0, 0);
    gp.solved.emplace(vx_m_s, s);
    return s;
}

std::vector<double> geometric_speeds(double v_min, double v_max, int n)
{
    std::vector<double> v(static_cast<size_t>(n));
    for (int i = 0; i < n; i++) {
        v[static_cast<size_t>(i)] = v_min * std::pow(v_max / v_min, double(i) / double(n - 1));
    }
    v.back() = v_max;
    return v;
}

std::vector<double> weight_kinks(const GainProblem &gp)
{
    std::vector<double> k;
    if (gp.weights.size() < 2) {
        return k;
    }
    for (const WeightPoint &w : gp.weights) {
        if (w.v_m_s > gp.v_min_m_s && w.v_m_s < gp.v_max_m_s) {
            k.push_back(w.v_m_s);
        }
    }
    return k;
}

bool gain_scale(const GainProblem &gp, Gains *scale, double *bad_speed, std::string *why)
{
    scale->assign(size_t(gain_count(gp)), 0.0);
    for (double v : geometric_speeds(gp.v_min_m_s, gp.v_max_m_s, kScaleSamples)) {
        const RiccatiSolution s = solve_gain(gp, v);
        if (!s.ok) {
            *bad_speed = v;
            *why = s.error;
            return false;
        }
        for (size_t i = 0; i < scale->size(); i++) {
            (*scale)[i] = std::fmax((*scale)[i], std::fabs(s.k[Eigen::Index(i)]));
        }
    }
    return true;
}

}  // namespace latctl
