// grid_design.cpp — uniform and auto (segmented) grids, and the interpolation-error check.
#include "grid_design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace latctl {
namespace {

constexpr int kCandidateStride = 20;  // every 20th curvature sample may be a segment boundary

double relative_error(const float k_interp[LAT_MAX_GAINS], const Eigen::RowVectorXd &exact,
                      const Gains &scale, int *worst)
{
    double e = 0.0;
    for (int i = 0; i < int(scale.size()); i++) {
        const double s = scale[size_t(i)] > 0.0 ? scale[size_t(i)] : 1.0;
        const double ei = std::fabs(double(k_interp[i]) - exact[i]) / s;
        if (ei > e) {
            e = ei;
            *worst = i;
        }
    }
    return e;
}

// Largest |k_i''|/scale_i at each sample (second divided differences; 0 at the ends and at the
// samples in `kinks`, where the weight schedule bends the gains: segments end there).
bool curvature(const GainProblem &gp, const Gains &scale, const std::vector<double> &v,
               const std::vector<size_t> &kinks, std::vector<double> *c, std::string *why)
{
    std::vector<Eigen::RowVectorXd> k;
    for (double s : v) {
        const RiccatiSolution sol = solve_gain(gp, s);
        if (!sol.ok) {
            *why = "v = " + std::to_string(s) + " m/s: " + sol.error;
            return false;
        }
        k.push_back(sol.k);
    }
    c->assign(v.size(), 0.0);
    for (size_t j = 1; j + 1 < v.size(); j++) {
        if (std::find(kinks.begin(), kinks.end(), j) != kinks.end()) {
            continue;
        }
        const double h1 = v[j] - v[j - 1], h2 = v[j + 1] - v[j];
        for (int i = 0; i < int(scale.size()); i++) {
            const double d2 = 2.0 * ((k[j + 1][i] - k[j][i]) / h2 - (k[j][i] - k[j - 1][i]) / h1) /
                              (h1 + h2);
            const double s = scale[size_t(i)] > 0.0 ? scale[size_t(i)] : 1.0;
            (*c)[j] = std::max((*c)[j], std::fabs(d2) / s);
        }
    }
    return true;
}

uint32_t estimated_points(double width, double curv, double tolerance)
{
    const double cells = std::ceil(width * std::sqrt(curv / (8.0 * tolerance)));
    return uint32_t(std::max(1.0, cells)) + 1u;
}

GridSegment make_segment(double v0, double v1, uint32_t n)
{
    return {float(v0), float((v1 - v0) / double(n - 1u)), n};
}

// Does a segment from v0 to v1 with n points meet the tolerance? Checked on a table of just that
// segment, through the core's own open and lookup.
bool segment_passes(const vehicle_file_t &vf, const GainProblem &gp, const Gains &scale,
                    double v0, double v1, uint32_t n, double tolerance, bool *solve_failed)
{
    const GridSegment s = make_segment(v0, v1, n);
    const SolvedRows rows = solve_rows(gp, {s});
    *solve_failed = !rows.ok;
    if (!rows.ok) {
        return false;
    }
    vehicle_file_t part = vf;
    part.v_min_m_s = s.v0_m_s;
    part.v_max_m_s = float(v1);
    const TableImage img = table_image(part, {s}, rows, {});
    lat_table_t t;
    if (lat_table_open(&t, img.data(), img.bytes) != LAT_TABLE_OK) {
        *solve_failed = true;  // cannot happen unless generator and core disagree on the format
        return false;
    }
    const InterpolationError e = interpolation_error(gp, t, scale, tolerance);
    *solve_failed = !e.ok;
    return e.ok && e.max_error <= tolerance;
}

}  // namespace

InterpolationError interpolation_error(const GainProblem &gp, const lat_table_t &t,
                                       const Gains &scale, double stop_above)
{
    InterpolationError r;
    auto check = [&](double v_double) {
        const float v = float(v_double);
        float k[LAT_MAX_GAINS];
        lat_table_gain_at(&t, v, k);
        const RiccatiSolution sol = solve_gain(gp, double(v));
        if (!sol.ok) {
            r.bad_speed = double(v);
            r.why = sol.error;
            return false;
        }
        int worst = 0;
        const double e = relative_error(k, sol.k, scale, &worst);
        r.checks++;
        if (e >= r.max_error) {
            r.max_error = e;
            r.at_speed = double(v);
            r.gain = worst;
        }
        if (e > stop_above) {
            r.ok = r.stopped = true;
            return false;
        }
        return true;
    };
    for (uint32_t si = 0; si < t.n_segments; si++) {
        const lat_table_segment_t &s = t.segments[si];
        const GridSegment g{s.v0_m_s, s.dv_m_s, s.n_points};
        for (uint32_t j = 0; j + 1u < s.n_points; j++) {
            for (int f = 0; f < kChecksPerCell; f++) {
                if (!check(row_speed(g, j) + double(f) / kChecksPerCell * double(s.dv_m_s))) {
                    return r;
                }
            }
        }
    }
    if (!check(double(t.v_max_m_s))) {
        return r;
    }
    r.ok = true;
    return r;
}

GridDesign uniform_grid(double v_min, double v_max, double step)
{
    GridDesign g;
    const double steps = std::round((v_max - v_min) / step);
    if (!(steps >= 1.0) || steps > double(std::numeric_limits<uint32_t>::max() - 1u)) {
        g.error = "grid_step gives no usable uniform grid";
        return g;
    }
    g.segments.push_back({float(v_min), float(step), uint32_t(steps) + 1u});
    g.ok = true;
    return g;
}

GridDesign auto_grid(const vehicle_file_t &vf, const GainProblem &gp, const Gains &scale,
                     double tolerance, size_t max_rows)
{
    GridDesign g;
    // The samples, with the weight schedule's interior speeds added: a boundary must fall on
    // each (linear interpolation across a kink in the gains errs to first order).
    std::vector<double> v = geometric_speeds(gp.v_min_m_s, gp.v_max_m_s, kScaleSamples);
    const std::vector<double> kink_speeds = weight_kinks(gp);
    v.insert(v.end(), kink_speeds.begin(), kink_speeds.end());
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    std::vector<size_t> kinks;
    for (double k : kink_speeds) {
        kinks.push_back(size_t(std::lower_bound(v.begin(), v.end(), k) - v.begin()));
    }
    std::vector<double> c;
    if (!curvature(gp, scale, v, kinks, &c, &g.error)) {
        return g;
    }
    // Boundaries: DP over candidates cand[0] = v_min … cand.back() = v_max, minimising the
    // estimated rows with at most LAT_TABLE_MAX_SEGMENTS segments, none across a kink.
    std::vector<size_t> cand;
    for (size_t j = 0; j < v.size(); j += kCandidateStride) {
        cand.push_back(j);
    }
    cand.insert(cand.end(), kinks.begin(), kinks.end());
    cand.push_back(v.size() - 1u);
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    const size_t nc = cand.size();
    auto crosses_kink = [&](size_t a, size_t b) {
        return std::any_of(kinks.begin(), kinks.end(),
                           [&](size_t k) { return k > cand[a] && k < cand[b]; });
    };
    auto est = [&](size_t a, size_t b) {
        const double cmax = *std::max_element(c.begin() + long(cand[a]), c.begin() + long(cand[b]) + 1);
        return estimated_points(v[cand[b]] - v[cand[a]], cmax, tolerance);
    };
    constexpr uint32_t kInf = std::numeric_limits<uint32_t>::max();
    const size_t ns = LAT_TABLE_MAX_SEGMENTS;
    std::vector<std::vector<uint32_t>> best(ns + 1u, std::vector<uint32_t>(nc, kInf));
    std::vector<std::vector<size_t>> from(ns + 1u, std::vector<size_t>(nc, 0u));
    best[0][0] = 0;
    for (size_t s = 1; s <= ns; s++) {
        for (size_t b = 1; b < nc; b++) {
            for (size_t a = 0; a < b; a++) {
                if (best[s - 1u][a] == kInf || crosses_kink(a, b)) {
                    continue;
                }
                const uint32_t total = best[s - 1u][a] + est(a, b);
                if (total < best[s][b]) {
                    best[s][b] = total;
                    from[s][b] = a;
                }
            }
        }
    }
    size_t segs = 1;  // fewest segments among the cheapest totals (deterministic tie-break)
    for (size_t s = 1; s <= ns; s++) {
        if (best[s][nc - 1u] < best[segs][nc - 1u]) {
            segs = s;
        }
    }
    if (best[segs][nc - 1u] == kInf) {
        g.error = "the weight schedule has more speeds inside (v_min, v_max) than the " +
                  std::to_string(LAT_TABLE_MAX_SEGMENTS - 1u) + " segment boundaries allow";
        return g;
    }
    std::vector<size_t> bounds{nc - 1u};
    for (size_t s = segs, b = nc - 1u; s > 0; s--) {
        b = from[s][b];
        bounds.insert(bounds.begin(), b);
    }
    // Point counts: grow from the estimate until the exact check passes, then bisect down.
    size_t rows = 0;
    for (size_t i = 0; i + 1u < bounds.size(); i++) {
        const double v0 = v[cand[bounds[i]]], v1 = v[cand[bounds[i + 1u]]];
        uint32_t hi = est(bounds[i], bounds[i + 1u]);
        uint32_t lo = 1;  // "fails" sentinel: a segment needs 2 points
        bool failed = false;
        while (!segment_passes(vf, gp, scale, v0, v1, hi, tolerance, &failed)) {
            if (failed || hi > max_rows) {
                g.error = failed ? "a Riccati solve failed between " + std::to_string(v0) +
                                       " and " + std::to_string(v1) + " m/s"
                                 : "the tolerance needs more rows than the size limit allows";
                return g;
            }
            lo = hi;
            hi = hi + std::max(1u, hi / 4u);
        }
        while (hi - lo > 1u) {
            const uint32_t mid = lo + (hi - lo) / 2u;
            if (segment_passes(vf, gp, scale, v0, v1, mid, tolerance, &failed)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        g.segments.push_back(make_segment(v0, v1, hi));
        rows += hi;
    }
    if (rows > max_rows) {
        g.error = "the tolerance needs " + std::to_string(rows) + " rows, more than the " +
                  std::to_string(max_rows) + " the size limit allows";
        return g;
    }
    g.ok = true;
    return g;
}

}  // namespace latctl
