// robust_design.cpp — λ per knot along the fixed path (robust_design.hpp).
#include "robust_design.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "certificate.hpp"

namespace latctl {
namespace {

constexpr int kLastStep = int(std::size(kLambdaSteps)) - 1;

// The knot speeds: v_min, v_max, the file's weight speeds and kLambdaKnots strictly between.
std::vector<double> knot_speeds(const GainProblem &gp)
{
    std::vector<double> v{gp.v_min_m_s, gp.v_max_m_s};
    for (const WeightPoint &w : gp.weights) {
        v.push_back(w.v_m_s);
    }
    v.insert(v.end(), std::begin(kLambdaKnots), std::end(kLambdaKnots));
    std::vector<double> out;
    for (double s : v) {
        if (s >= gp.v_min_m_s && s <= gp.v_max_m_s) {
            out.push_back(s);
        }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

// The problem with the knots' effective weights (file weights at each knot, moved by its λ).
GainProblem with_steps(const GainProblem &file, const std::vector<double> &knots,
                       const std::vector<int> &step)
{
    GainProblem gp = file;
    gp.solved.clear();
    gp.weights.clear();
    for (size_t i = 0; i < knots.size(); i++) {
        gp.weights.push_back({knots[i], path_weights(weights_at(file, knots[i]),
                                                     kLambdaSteps[step[i]])});
    }
    return gp;
}

// Drop interior knots whose weights lie on the line between their neighbours (λ = 0 there and
// around it on a straight piece of the file's schedule): no kink, so no segment boundary.
void drop_straight_knots(GainProblem *gp)
{
    std::vector<WeightPoint> &w = gp->weights;
    for (size_t i = 1; i + 1 < w.size();) {
        const double f = (w[i].v_m_s - w[i - 1].v_m_s) / (w[i + 1].v_m_s - w[i - 1].v_m_s);
        const Vec4 q = w[i - 1].w.q + f * (w[i + 1].w.q - w[i - 1].w.q);
        const double r = w[i - 1].w.r + f * (w[i + 1].w.r - w[i - 1].w.r);
        const double tol = 1e-12 * (1.0 + w[i].w.q.cwiseAbs().maxCoeff() + std::fabs(w[i].w.r));
        if ((q - w[i].w.q).cwiseAbs().maxCoeff() <= tol && std::fabs(r - w[i].w.r) <= tol) {
            w.erase(w.begin() + std::ptrdiff_t(i));
        } else {
            i++;
        }
    }
}

}  // namespace

Corners corners_from(const vehicle_file_t &vf)
{
    return {double(vf.min_delay_margin_s), double(vf.min_stiffness_factor_low),
            double(vf.min_stiffness_factor_high)};
}

LqrWeights path_weights(const LqrWeights &base, double lambda)
{
    LqrWeights w = base;
    w.q(3) += lambda * base.q(2);
    w.r *= 1.0 + lambda;
    return w;
}

bool corners_met(const GainProblem &gp, double vx_m_s, const Eigen::RowVectorXd &k,
                 const Corners &c)
{
    for (double s : {c.stiffness_low, 1.0, c.stiffness_high}) {
        if (closed_loop_unstable(gp, vx_m_s, k, s, c.extra_delay_s)) {
            return false;
        }
    }
    return true;
}

RobustDesign robust_design(GainProblem *gp, const Corners &c)
{
    RobustDesign d;
    if (gp->method != LAT_METHOD_DARE_ACTUATOR) {
        d.ok = true;
        return d;
    }
    const std::vector<double> knots = knot_speeds(*gp);
    const size_t n = knots.size();
    std::vector<int> step(n, 0);
    std::vector<bool> met(n, true);
    GainProblem trial = *gp;
    for (;;) {
        trial = with_steps(*gp, knots, step);
        // per interval: the index of its first check speed short of a corner, or −1
        std::vector<int> first_short(n - 1, -1);
        for (size_t i = 0; i + 1 < n; i++) {
            for (int j = 0; j < kChecksPerInterval; j++) {
                const double v =
                    knots[i] + (knots[i + 1] - knots[i]) * double(j) / (kChecksPerInterval - 1);
                const RiccatiSolution s = solve_gain(trial, v);
                if (!s.ok) {
                    d.bad_speed = v;
                    d.error = s.error;
                    return d;
                }
                if (!corners_met(trial, v, s.k, c)) {
                    first_short[i] = j;
                    break;
                }
            }
        }
        // raise the knot nearer the short speed (both at the middle; the other when the nearer
        // one is at the path's end)
        bool raised = false;
        std::fill(met.begin(), met.end(), true);
        for (size_t i = 0; i + 1 < n; i++) {
            const int j = first_short[i];
            if (j < 0) {
                continue;
            }
            met[i] = met[i + 1] = false;
            const int mid = (kChecksPerInterval - 1) / 2;
            std::vector<size_t> ends;
            if (j <= mid) {
                ends.push_back(i);
            }
            if (j >= mid) {
                ends.push_back(i + 1);
            }
            if (std::all_of(ends.begin(), ends.end(), [&](size_t e) { return step[e] == kLastStep; })) {
                ends = {i, i + 1};
            }
            for (size_t e : ends) {
                if (step[e] < kLastStep) {
                    step[e]++;
                    raised = true;
                }
            }
        }
        if (!raised) {
            break;
        }
    }
    d.ok = true;
    d.changed = std::any_of(step.begin(), step.end(), [](int s) { return s > 0; });
    for (size_t i = 0; i < n; i++) {
        d.knots.push_back({knots[i], kLambdaSteps[step[i]], trial.weights[i].w, met[i]});
    }
    if (d.changed) {
        *gp = trial;
        drop_straight_knots(gp);
        gp->solved.clear();
    }
    return d;
}

}  // namespace latctl
