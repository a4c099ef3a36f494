// latctl-table — solve, inspect and query LQR gain tables (format: tables/README.md).
//
//   latctl-table gen VEHICLE.toml -o OUT.bin [--tolerance T] [--max-bytes N]
//                                               solve K(v) over the file's grid, write the table
//   latctl-table dump TABLE.bin --csv           grid rows: v,k1,…,kN
//   latctl-table dump TABLE.bin --at 0.5,7.3    the core's interpolated K at those speeds
//   latctl-table info TABLE.bin                 the header, weights and stability certificate
//
// gen first makes its own margins (robust_design.hpp, dare-actuator): where the file's weights
// leave a speed short of the corners the file declares (min_delay_margin of extra EPS delay
// with the stiffness factor at either end of min_stiffness_factor_range), it moves them along
// the fixed yaw-damping path and reports, per knot speed, what it changed.
// gen refuses (exit 2) a table whose closed loop (certificate.hpp) is unstable at any grid
// speed, and warns on stderr, one line per speed, where the delay margin is below the file's
// min_delay_margin, the stiffness range does not cover min_stiffness_factor_range, or (at the
// path's end) a corner is still unstable.
//
// Exit status: 0 ok, 1 bad use (usage on stderr), 2 bad input (one line naming the problem).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "actuator_model.hpp"
#include "grid_design.hpp"
#include "robust_design.hpp"
extern "C" {
#include "vehicle_file_load.h"
}

namespace {

using namespace latctl;

constexpr int kExitUsage = 1;
constexpr int kExitInput = 2;
constexpr double kAutoTolerance = 1e-4;    // issue 2: within 1e-4 of the exact gains
constexpr size_t kAutoMaxBytes = 8192;     // issue 2: in at most 8 KiB
// The auto grid is designed to 95 % of its bound: the check speeds are a dense sample (20 per
// cell, where the error of linear interpolation is a smooth hump), not every speed, and the
// margin keeps an independent check at other speeds inside the bound (measured: 3000 random
// speeds with scipy stay below 0.94e-4 for the heaviest sweep car).
constexpr double kDesignMargin = 0.95;

/** The auto grid's bounds (the defaults are issue 2's; the options exist to measure trade-offs). */
struct AutoBounds {
    double tolerance = kAutoTolerance;
    size_t max_bytes = kAutoMaxBytes;
};

const char kUsage[] =
    "usage: latctl-table gen VEHICLE.toml -o OUT.bin [--tolerance T] [--max-bytes N]\n"
    "       latctl-table dump TABLE.bin --csv\n"
    "       latctl-table dump TABLE.bin --at V1,V2,...\n"
    "       latctl-table info TABLE.bin\n"
    "  --tolerance, --max-bytes: the auto grid's bounds (default 1e-4 of each gain's max |k|,\n"
    "  8192 bytes); a uniform grid ignores them\n"
    "examples:\n"
    "  latctl-table gen tables/sedan.toml -o build/tables/sedan.bin\n"
    "  latctl-table dump tables/sedan.bin --csv > k.csv\n"
    "  latctl-table dump tables/sedan.bin --at 0.5,7.3,30\n";

int usage(const char *why)
{
    std::fprintf(stderr, "latctl-table: %s\n%s", why, kUsage);
    return kExitUsage;
}

int input_error(const std::string &why)
{
    std::fprintf(stderr, "latctl-table: %s\n", why.c_str());
    return kExitInput;
}

/** The worst certificate figures over the rows, with their speeds. */
struct WorstCertificate {
    double rho = 0.0, rho_v = 0.0;
    double delay = INFINITY, delay_v = 0.0;
    double low = 0.0, low_v = 0.0;
    double high = INFINITY, high_v = 0.0;
};

WorstCertificate worst_of(const std::vector<double> &v, const std::vector<Certificate> &c)
{
    WorstCertificate w;
    for (size_t i = 0; i < c.size(); i++) {
        if (c[i].spectral_radius >= w.rho) {
            w.rho = c[i].spectral_radius;
            w.rho_v = v[i];
        }
        if (c[i].delay_margin_s < w.delay) {
            w.delay = c[i].delay_margin_s;
            w.delay_v = v[i];
        }
        if (c[i].stiffness_low >= w.low) {
            w.low = c[i].stiffness_low;
            w.low_v = v[i];
        }
        if (c[i].stiffness_high < w.high) {
            w.high = c[i].stiffness_high;
            w.high_v = v[i];
        }
    }
    return w;
}

void print_worst(const WorstCertificate &w)
{
    std::printf("max_spectral_radius: %.6f (at v = %.6g m/s)\n", w.rho, w.rho_v);
    std::printf("min_delay_margin: %.1f ms (at v = %.6g m/s; searched up to %.0f ms)\n",
                1e3 * w.delay, w.delay_v, 1e3 * kMaxDelayMargin);
    std::printf("stiffness_factor_range: [%.4f, %.4f] (at v = %.6g and %.6g m/s; searched "
                "%.1f … %.0f)\n", w.low, w.high, w.low_v, w.high_v, 1.0 / kMaxStiffnessFactor,
                kMaxStiffnessFactor);
}

std::vector<double> grid_speeds(const std::vector<GridSegment> &segments)
{
    std::vector<double> v;
    for (const GridSegment &s : segments) {
        for (uint32_t j = 0; j < s.n_points; j++) {
            v.push_back(row_speed(s, j));
        }
    }
    return v;
}

// Refuse an unstable row; warn about thin margins. Returns false (after the message) to refuse.
bool check_certificate(const std::string &in, const vehicle_file_t &vf,
                       const std::vector<double> &v, const std::vector<Certificate> &c)
{
    for (size_t i = 0; i < c.size(); i++) {
        if (!(c[i].spectral_radius < 1.0)) {
            std::fprintf(stderr, "latctl-table: %s: v = %.6g m/s: the closed loop is unstable "
                         "(spectral radius %.6f >= 1 with the actuator's %.0f ms delay and %.0f ms "
                         "lag): raise r or lower q at this speed\n", in.c_str(), v[i],
                         c[i].spectral_radius, 1e3 * double(vf.actuator_delay_s),
                         1e3 * double(vf.actuator_lag_s));
            return false;
        }
    }
    for (size_t i = 0; i < c.size(); i++) {
        if (c[i].delay_margin_s < double(vf.min_delay_margin_s)) {
            std::fprintf(stderr, "latctl-table: warning: v = %.6g m/s: delay margin %.1f ms < "
                         "min_delay_margin %.1f ms\n", v[i], 1e3 * c[i].delay_margin_s,
                         1e3 * double(vf.min_delay_margin_s));
        }
        if (c[i].stiffness_low > double(vf.min_stiffness_factor_low) ||
            c[i].stiffness_high < double(vf.min_stiffness_factor_high)) {
            std::fprintf(stderr, "latctl-table: warning: v = %.6g m/s: stable for stiffness "
                         "factors [%.4f, %.4f], not all of min_stiffness_factor_range [%.4g, "
                         "%.4g]\n", v[i], c[i].stiffness_low, c[i].stiffness_high,
                         double(vf.min_stiffness_factor_low),
                         double(vf.min_stiffness_factor_high));
        }
    }
    return true;
}

// Rows whose loop misses a corner (only possible where the path's end was reached): one
// warning naming their speeds (first … last) and count; returns the count.
size_t warn_corners(const GainProblem &gp, const Corners &c, const std::vector<double> &v,
                    const SolvedRows &rows)
{
    if (gp.method != LAT_METHOD_DARE_ACTUATOR) {
        return 0;
    }
    size_t n = 0;
    double first = 0.0, last = 0.0;
    for (size_t i = 0; i < v.size(); i++) {
        Eigen::RowVectorXd k(rows.n_gains);
        for (int g = 0; g < rows.n_gains; g++) {
            k(g) = double(rows.k[i * size_t(rows.n_gains) + size_t(g)]);
        }
        if (!corners_met(gp, v[i], k, c)) {
            first = n == 0 ? v[i] : first;
            last = v[i];
            n++;
        }
    }
    if (n > 0) {
        std::fprintf(stderr, "latctl-table: warning: %zu rows between v = %.6g and %.6g m/s are "
                     "unstable at a corner (%.1f ms more delay, stiffness factor %.4g or %.4g) "
                     "even at the path's end\n", n, first, last, 1e3 * c.extra_delay_s,
                     c.stiffness_low, c.stiffness_high);
    }
    return n;
}

// What the robust design did: one line, then one per knot when it changed the weights.
void print_robust(const GainProblem &gp, const RobustDesign &d, const Corners &c,
                  size_t short_rows, size_t rows)
{
    if (gp.method != LAT_METHOD_DARE_ACTUATOR) {
        std::printf("robust_design: off (method %s: its loop has no EPS model)\n",
                    lat_table_method_name(gp.method));
        return;
    }
    std::printf("robust_design: corners +%.1f ms delay, stiffness factor [%.4g, %.4g]: %s; "
                "%zu of %zu rows miss a corner\n", 1e3 * c.extra_delay_s, c.stiffness_low,
                c.stiffness_high, d.changed ? "weights moved along the path" : "file weights kept",
                short_rows, rows);
    if (!d.changed) {
        return;
    }
    for (const RobustKnot &k : d.knots) {
        std::printf("robust_knot: v %.9g lambda %.9g q [%.9g, %.9g, %.9g, %.9g] r %.9g %s\n",
                    k.v_m_s, k.lambda, k.weights.q(0), k.weights.q(1), k.weights.q(2),
                    k.weights.q(3), k.weights.r, k.met ? "met" : "short");
    }
}

int cmd_gen(const std::string &in, const std::string &out, const AutoBounds &bounds)
{
    vehicle_file_t vf;
    char err[256];
    if (!vehicle_file_load(in.c_str(), &vf, err, sizeof err)) {
        return input_error(err);
    }
    GainProblem gp = gain_problem_from(vf);
    const Corners corners = corners_from(vf);
    const RobustDesign robust = robust_design(&gp, corners);
    if (!robust.ok) {
        return input_error(in + ": v = " + std::to_string(robust.bad_speed) + " m/s: " +
                           robust.error);
    }
    Gains scale;
    double bad = 0.0;
    std::string why;
    if (!gain_scale(gp, &scale, &bad, &why)) {
        return input_error(in + ": v = " + std::to_string(bad) + " m/s: " + why);
    }
    const size_t n_gains = size_t(gain_count(gp));
    const size_t row_bytes = 4u * n_gains + LAT_TABLE_CERT_BYTES;
    const size_t max_rows = bounds.max_bytes > table_bytes(0, n_gains)
                                ? (bounds.max_bytes - table_bytes(0, n_gains)) / row_bytes
                                : 0u;
    const GridDesign grid = vf.grid == VEHICLE_GRID_AUTO
                                ? auto_grid(vf, gp, scale, kDesignMargin * bounds.tolerance, max_rows)
                                : uniform_grid(gp.v_min_m_s, gp.v_max_m_s, double(vf.grid_step_m_s));
    if (!grid.ok) {
        return input_error(in + ": grid: " + grid.error);
    }
    const SolvedRows rows = solve_rows(gp, grid.segments);
    if (!rows.ok) {
        return input_error(in + ": v = " + std::to_string(rows.bad_speed) + " m/s: " + rows.error);
    }
    const std::vector<Certificate> cert = certify_rows(gp, grid.segments, rows);
    const std::vector<double> speeds = grid_speeds(grid.segments);
    if (!check_certificate(in, vf, speeds, cert)) {
        return kExitInput;
    }
    const size_t short_rows = warn_corners(gp, corners, speeds, rows);
    const TableImage img = table_image(vf, grid.segments, rows, cert);
    lat_table_t t;
    const lat_table_status_t st = lat_table_open(&t, img.data(), img.bytes);
    if (st != LAT_TABLE_OK) {  // the generator and the core disagree on the format: a bug
        return input_error(std::string("internal: the core rejects the image: ") +
                           lat_table_status_name(st));
    }
    const InterpolationError e = interpolation_error(gp, t, scale);
    if (!e.ok) {
        return input_error(in + ": v = " + std::to_string(e.bad_speed) + " m/s: " + e.why);
    }
    if (vf.grid == VEHICLE_GRID_AUTO &&
        (e.max_error > bounds.tolerance || img.bytes > bounds.max_bytes)) {
        return input_error(in + ": internal: auto grid misses its bound");
    }
    if (!write_table_file(out, img, &why)) {
        return input_error(why);
    }
    std::printf("table: %s -> %s\n", in.c_str(), out.c_str());
    std::printf("method: %s\n", lat_table_method_name(vf.method));
    std::printf("gains: %u (%u delay states)\n", t.n_gains, t.n_delay);
    std::printf("grid: %s, %zu segments\n", vf.grid == VEHICLE_GRID_AUTO ? "auto" : "uniform",
                grid.segments.size());
    std::printf("rows: %u\n", t.n_rows);
    std::printf("bytes: %zu\n", img.bytes);
    std::printf("max_residual: %.3g (at v = %.6g m/s; limit %.0e)\n", rows.max_residual,
                rows.max_residual_speed, kMaxRelativeResidual);
    std::printf("max_interp_error: %.3g (k%d at v = %.6g m/s; relative to max|k|; %zu speeds checked)\n",
                e.max_error, e.gain + 1, e.at_speed, e.checks);
    print_worst(worst_of(speeds, cert));
    print_robust(gp, robust, corners, short_rows, speeds.size());
    return 0;
}

bool open_table(const std::string &path, TableImage *img, lat_table_t *t, std::string *why)
{
    if (!read_table_file(path, img, why)) {
        return false;
    }
    const lat_table_status_t st = lat_table_open(t, img->data(), img->bytes);
    if (st != LAT_TABLE_OK) {
        *why = path + ": not a valid gain table: " + lat_table_status_name(st);
        return false;
    }
    return true;
}

void print_row(double v, const float *k, uint32_t n)
{
    std::printf("%.9g", v);
    for (uint32_t i = 0; i < n; i++) {
        std::printf(",%.9g", double(k[i]));
    }
    std::printf("\n");
}

void print_header(uint32_t n)
{
    std::printf("v");
    for (uint32_t i = 0; i < n; i++) {
        std::printf(",k%u", i + 1u);
    }
    std::printf("\n");
}

// "0.5,7.3" → speeds; false on anything that is not a comma-separated list of finite numbers.
bool parse_speeds(const std::string &list, std::vector<float> *out)
{
    size_t pos = 0;
    while (pos <= list.size()) {
        const size_t comma = std::min(list.find(',', pos), list.size());
        const std::string item = list.substr(pos, comma - pos);
        char *end = nullptr;
        errno = 0;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
            return false;
        }
        out->push_back(float(v));
        pos = comma + 1u;
    }
    return !out->empty();
}

// gen's options after index `from`: --tolerance in (0, 1), --max-bytes ≥ one row's table.
bool parse_bounds(const std::vector<std::string> &a, size_t from, AutoBounds *b)
{
    for (size_t i = from; i < a.size(); i += 2) {
        if (i + 1 >= a.size()) {
            return false;
        }
        char *end = nullptr;
        errno = 0;
        const double v = std::strtod(a[i + 1].c_str(), &end);
        if (end == a[i + 1].c_str() || *end != '\0' || errno != 0) {
            return false;
        }
        if (a[i] == "--tolerance" && v > 0.0 && v < 1.0) {
            b->tolerance = v;
        } else if (a[i] == "--max-bytes" && v >= double(table_bytes(2, LAT_N_STATES)) && v <= 1e9 &&
                   v == std::floor(v)) {
            b->max_bytes = size_t(v);
        } else {
            return false;
        }
    }
    return true;
}

int cmd_dump(const std::string &path, const std::string &mode, const std::string &arg)
{
    std::vector<float> speeds;
    if (mode == "--at" && !parse_speeds(arg, &speeds)) {
        return usage(("--at wants comma-separated speeds in m/s, got '" + arg + "'").c_str());
    }
    TableImage img;
    lat_table_t t;
    std::string why;
    if (!open_table(path, &img, &t, &why)) {
        return input_error(why);
    }
    print_header(t.n_gains);
    if (mode == "--csv") {
        for (uint32_t si = 0; si < t.n_segments; si++) {
            const lat_table_segment_t &s = t.segments[si];
            for (uint32_t j = 0; j < s.n_points; j++) {
                print_row(row_speed({s.v0_m_s, s.dv_m_s, s.n_points}, j),
                          t.rows + size_t(s.first_row + j) * t.n_gains, t.n_gains);
            }
        }
        return 0;
    }
    for (float v : speeds) {
        float k[LAT_MAX_GAINS];
        lat_table_gain_at(&t, v, k);
        print_row(double(v), k, t.n_gains);
    }
    return 0;
}

int cmd_info(const std::string &path)
{
    TableImage img;
    lat_table_t t;
    std::string why;
    if (!open_table(path, &img, &t, &why)) {
        return input_error(why);
    }
    const lat_table_params_t &p = t.params;
    std::printf("file: %s\nversion: %u\nbytes: %zu\nrows: %u\nmethod: %s\ngains: %u\n"
                "delay_states: %u\nts: %.9g\n", path.c_str(), LAT_TABLE_VERSION, img.bytes,
                t.n_rows, lat_table_method_name(p.method), t.n_gains, t.n_delay, double(p.ts_s));
    std::printf("a: %.9g\nb: %.9g\ncf: %.9g\ncr: %.9g\nm: %.9g\niz: %.9g\n", double(p.a_m),
                double(p.b_m), double(p.cf_n_rad), double(p.cr_n_rad), double(p.m_kg),
                double(p.iz_kg_m2));
    std::printf("actuator_delay: %.9g\nactuator_lag: %.9g\n", double(p.actuator_delay_s),
                double(p.actuator_lag_s));
    std::printf("actuator_model: delta[k+1] = %.9g delta[k] + %.9g u[k-%u] + %.9g u[k-%u]\n",
                double(t.act_phi), double(t.act_g0), t.act_m, double(t.act_g1), t.act_m + 1u);
    std::printf("weights: %u\n", p.n_weights);
    for (uint32_t w = 0; w < p.n_weights; w++) {
        std::printf("weight %u: v %.9g q [%.9g, %.9g, %.9g, %.9g] r %.9g\n", w,
                    double(p.weight_speeds_m_s[w]), double(p.q[w][0]), double(p.q[w][1]),
                    double(p.q[w][2]), double(p.q[w][3]), double(p.r[w]));
    }
    std::printf("v_min: %.9g\nv_max: %.9g\nsegments: %u\n", double(t.v_min_m_s),
                double(t.v_max_m_s), t.n_segments);
    std::vector<double> speeds;
    std::vector<Certificate> cert;
    for (uint32_t i = 0; i < t.n_segments; i++) {
        const lat_table_segment_t &s = t.segments[i];
        std::printf("segment %u: v0 %.9g dv %.9g points %u first_row %u\n", i, double(s.v0_m_s),
                    double(s.dv_m_s), s.n_points, s.first_row);
        for (uint32_t j = 0; j < s.n_points; j++) {
            speeds.push_back(row_speed({s.v0_m_s, s.dv_m_s, s.n_points}, j));
        }
    }
    std::printf("certificate: row,v,spectral_radius,delay_margin_ms,stiffness_low,stiffness_high\n");
    for (uint32_t i = 0; i < t.n_rows; i++) {
        const lat_table_certificate_t &c = t.certificate[i];
        cert.push_back({double(c.spectral_radius), double(c.delay_margin_s),
                        double(c.stiffness_factor_low), double(c.stiffness_factor_high)});
        std::printf("certificate %u: %.6g,%.6f,%.1f,%.4f,%.4f\n", i, speeds[i],
                    double(c.spectral_radius), 1e3 * double(c.delay_margin_s),
                    double(c.stiffness_factor_low), double(c.stiffness_factor_high));
    }
    print_worst(worst_of(speeds, cert));
    return 0;
}

}  // namespace

int main(int argc, char **argv)
{
    const std::vector<std::string> a(argv + 1, argv + argc);
    if (a.empty() || a[0] == "-h" || a[0] == "--help") {
        std::fputs(kUsage, a.empty() ? stderr : stdout);
        return a.empty() ? kExitUsage : 0;
    }
    if (a[0] == "gen") {
        AutoBounds bounds;
        if (a.size() < 4 || a[2] != "-o" || !parse_bounds(a, 4, &bounds)) {
            return usage("gen wants VEHICLE.toml -o OUT.bin [--tolerance T] [--max-bytes N]");
        }
        return cmd_gen(a[1], a[3], bounds);
    }
    if (a[0] == "dump") {
        if (a.size() == 3 && a[2] == "--csv") {
            return cmd_dump(a[1], a[2], "");
        }
        if (a.size() == 4 && a[2] == "--at") {
            return cmd_dump(a[1], a[2], a[3]);
        }
        return usage("dump wants TABLE.bin --csv, or TABLE.bin --at V1,V2,...");
    }
    if (a[0] == "info") {
        if (a.size() == 2) {
            return cmd_info(a[1]);
        }
        return usage("info wants TABLE.bin");
    }
    return usage(("unknown command '" + a[0] + "'").c_str());
}
