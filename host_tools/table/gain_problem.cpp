// gain_problem.cpp — vehicle file → Riccati problem, and K(vx).
#include "gain_problem.hpp"

#include <cmath>

namespace latctl {

GainProblem gain_problem_from(const vehicle_file_t &vf)
{
    const lat_vehicle_t &v = vf.vehicle;
    GainProblem gp;
    gp.vehicle = {double(v.a_m), double(v.b_m), double(v.cf_n_rad), double(v.cr_n_rad),
                  double(v.m_kg), double(v.iz_kg_m2)};
    gp.weights = {Vec4(double(vf.q[0]), double(vf.q[1]), double(vf.q[2]), double(vf.q[3])),
                  double(vf.r)};
    gp.method = vf.method;
    gp.ts_s = double(vf.ts_s);
    gp.v_min_m_s = double(vf.v_min_m_s);
    gp.v_max_m_s = double(vf.v_max_m_s);
    return gp;
}

RiccatiSolution solve_gain(const GainProblem &gp, double vx_m_s)
{
    const ContinuousModel c = lateral_model(gp.vehicle, vx_m_s);
    if (gp.method == LAT_METHOD_DARE) {
        return solve_dare(zero_order_hold(c, gp.ts_s), gp.weights);
    }
    return solve_care(c, gp.weights);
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

bool gain_scale(const GainProblem &gp, Gains *scale, double *bad_speed, std::string *why)
{
    scale->fill(0.0);
    for (double v : geometric_speeds(gp.v_min_m_s, gp.v_max_m_s, kScaleSamples)) {
        const RiccatiSolution s = solve_gain(gp, v);
        if (!s.ok) {
            *bad_speed = v;
            *why = s.error;
            return false;
        }
        for (size_t i = 0; i < scale->size(); i++) {
            (*scale)[i] = std::fmax((*scale)[i], std::fabs(s.k[int(i)]));
        }
    }
    return true;
}

}  // namespace latctl
