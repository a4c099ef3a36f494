// latctl-table — solve, inspect and query LQR gain tables (format: tables/README.md).
//
//   latctl-table gen VEHICLE.toml -o OUT.bin [--tolerance T] [--max-bytes N]
//                                               solve K(v) over the file's grid, write the table
//   latctl-table dump TABLE.bin --csv           grid rows: v,k1,k2,k3,k4
//   latctl-table dump TABLE.bin --at 0.5,7.3    the core's interpolated K at those speeds
//   latctl-table info TABLE.bin                 the header
//
// Exit status: 0 ok, 1 bad use (usage on stderr), 2 bad input (one line naming the problem).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "grid_design.hpp"

namespace {

using namespace latctl;

constexpr int kExitUsage = 1;
constexpr int kExitInput = 2;
constexpr double kAutoTolerance = 1e-4;    // issue 2: within 1e-4 of the exact gains
constexpr size_t kAutoMaxBytes = 8192;     // issue 2: in at most 8 KiB
// The auto grid is designed to 90 % of its bound: the check speeds are a dense sample, not every
// speed, and a margin keeps an independent check at other speeds inside the bound.
constexpr double kDesignMargin = 0.9;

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

const char *method_name(lat_method_t m) { return m == LAT_METHOD_DARE ? "dare" : "care"; }

int cmd_gen(const std::string &in, const std::string &out, const AutoBounds &bounds)
{
    vehicle_file_t vf;
    char err[256];
    if (!vehicle_file_load(in.c_str(), &vf, err, sizeof err)) {
        return input_error(err);
    }
    const GainProblem gp = gain_problem_from(vf);
    Gains scale;
    double bad = 0.0;
    std::string why;
    if (!gain_scale(gp, &scale, &bad, &why)) {
        return input_error(in + ": v = " + std::to_string(bad) + " m/s: " + why);
    }
    const size_t max_rows = (bounds.max_bytes - table_bytes(0)) / 16u;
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
    const TableImage img = table_image(vf, grid.segments, rows.k);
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
    std::printf("method: %s\n", method_name(vf.method));
    std::printf("grid: %s, %zu segments\n", vf.grid == VEHICLE_GRID_AUTO ? "auto" : "uniform",
                grid.segments.size());
    std::printf("rows: %u\n", t.n_rows);
    std::printf("bytes: %zu\n", img.bytes);
    std::printf("max_residual: %.3g (at v = %.6g m/s; limit %.0e)\n", rows.max_residual,
                rows.max_residual_speed, kMaxRelativeResidual);
    std::printf("max_interp_error: %.3g (k%d at v = %.6g m/s; relative to max|k|; %zu speeds checked)\n",
                e.max_error, e.gain + 1, e.at_speed, e.checks);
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

void print_row(double v, const float k[LAT_N_STATES])
{
    std::printf("%.9g,%.9g,%.9g,%.9g,%.9g\n", v, double(k[0]), double(k[1]), double(k[2]),
                double(k[3]));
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
        } else if (a[i] == "--max-bytes" && v >= double(table_bytes(2)) && v <= 1e9 &&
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
    std::printf("v,k1,k2,k3,k4\n");
    if (mode == "--csv") {
        for (uint32_t si = 0; si < t.n_segments; si++) {
            const lat_table_segment_t &s = t.segments[si];
            for (uint32_t j = 0; j < s.n_points; j++) {
                print_row(row_speed({s.v0_m_s, s.dv_m_s, s.n_points}, j),
                          t.rows + size_t(s.first_row + j) * LAT_N_STATES);
            }
        }
        return 0;
    }
    for (float v : speeds) {
        float k[LAT_N_STATES];
        lat_table_gain_at(&t, v, k);
        print_row(double(v), k);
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
    std::printf("file: %s\nversion: %u\nbytes: %zu\nrows: %u\nmethod: %s\nts: %.9g\n", path.c_str(),
                LAT_TABLE_VERSION, img.bytes, t.n_rows, method_name(p.method), double(p.ts_s));
    std::printf("a: %.9g\nb: %.9g\ncf: %.9g\ncr: %.9g\nm: %.9g\niz: %.9g\n", double(p.a_m),
                double(p.b_m), double(p.cf_n_rad), double(p.cr_n_rad), double(p.m_kg),
                double(p.iz_kg_m2));
    std::printf("q: [%.9g, %.9g, %.9g, %.9g]\nr: %.9g\nv_min: %.9g\nv_max: %.9g\nsegments: %u\n",
                double(p.q[0]), double(p.q[1]), double(p.q[2]), double(p.q[3]), double(p.r),
                double(t.v_min_m_s), double(t.v_max_m_s), t.n_segments);
    for (uint32_t i = 0; i < t.n_segments; i++) {
        const lat_table_segment_t &s = t.segments[i];
        std::printf("segment %u: v0 %.9g dv %.9g points %u first_row %u\n", i, double(s.v0_m_s),
                    double(s.dv_m_s), s.n_points, s.first_row);
    }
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
