// gain_table.cpp — row solving and the little-endian file image of a gain table.
#include "gain_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

#include "actuator_model.hpp"

extern "C" {
#include "lat_crc32.h"
}

namespace latctl {
namespace {

constexpr size_t kMaxFileBytes = 64u << 20;

class ImageWriter {
public:
    explicit ImageWriter(std::vector<uint8_t> *out) : out_(out) {}
    void u8(uint32_t v) { out_->push_back(uint8_t(v)); }
    void u16(uint32_t v) { u8(v & 0xffu); u8(v >> 8); }
    void u32(uint32_t v) { u16(v & 0xffffu); u16(v >> 16); }
    void f32(float f)
    {
        uint32_t bits;
        std::memcpy(&bits, &f, sizeof bits);
        u32(bits);
    }

private:
    std::vector<uint8_t> *out_;
};

}  // namespace

SolvedRows solve_rows(const GainProblem &gp, const std::vector<GridSegment> &segments)
{
    SolvedRows r;
    r.n_gains = gain_count(gp);
    for (const GridSegment &s : segments) {
        for (uint32_t j = 0; j < s.n_points; j++) {
            const double v = row_speed(s, j);
            const RiccatiSolution sol = solve_gain(gp, v);
            if (!sol.ok) {
                r.bad_speed = v;
                r.error = sol.error;
                return r;
            }
            if (sol.relative_residual >= r.max_residual) {
                r.max_residual = sol.relative_residual;
                r.max_residual_speed = v;
            }
            for (int i = 0; i < r.n_gains; i++) {
                r.k.push_back(float(sol.k[i]));
            }
        }
    }
    r.ok = true;
    return r;
}

std::vector<Certificate> certify_rows(const GainProblem &gp,
                                      const std::vector<GridSegment> &segments,
                                      const SolvedRows &rows)
{
    std::vector<double> speeds;
    for (const GridSegment &s : segments) {
        for (uint32_t j = 0; j < s.n_points; j++) {
            speeds.push_back(row_speed(s, j));
        }
    }
    std::vector<Certificate> out(speeds.size());
    auto work = [&](size_t first, size_t stride) {
        for (size_t i = first; i < speeds.size(); i += stride) {
            Eigen::RowVectorXd k(rows.n_gains);
            for (int g = 0; g < rows.n_gains; g++) {
                k(g) = double(rows.k[i * size_t(rows.n_gains) + size_t(g)]);
            }
            out[i] = certify(gp, speeds[i], k);
        }
    };
    const size_t n_threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (size_t t = 1; t < n_threads; t++) {
        pool.emplace_back(work, t, n_threads);
    }
    work(0, n_threads);
    for (std::thread &t : pool) {
        t.join();
    }
    return out;
}

TableImage table_image(const vehicle_file_t &vf, const std::vector<GridSegment> &segments,
                       const SolvedRows &rows, const std::vector<Certificate> &certificate)
{
    const size_t n_gains = size_t(rows.n_gains);
    const size_t n_rows = rows.k.size() / n_gains;
    const DelaySplit split = split_delay(double(vf.actuator_delay_s), double(vf.ts_s));
    const ActuatorCoefficients act = actuator_coefficients(
        double(vf.ts_s), double(vf.actuator_lag_s), double(vf.actuator_delay_s));
    std::vector<uint8_t> b;
    ImageWriter w(&b);
    for (int i = 0; i < 4; i++) {
        w.u8(uint8_t(LAT_TABLE_MAGIC[i]));
    }
    w.u16(LAT_TABLE_VERSION);
    w.u16(LAT_TABLE_HEADER_BYTES);
    w.u32(uint32_t(table_bytes(n_rows, n_gains)));
    w.u32(uint32_t(n_rows));
    w.u8(uint32_t(vf.method));
    w.u8(uint32_t(segments.size()));
    w.u8(uint32_t(n_gains));
    w.u8(vf.method == LAT_METHOD_DARE_ACTUATOR ? uint32_t(split.n_delay) : 0u);
    const lat_vehicle_t &v = vf.vehicle;
    for (float f : {v.a_m, v.b_m, v.cf_n_rad, v.cr_n_rad, v.m_kg, v.iz_kg_m2, vf.ts_s,
                    vf.v_min_m_s, vf.v_max_m_s, vf.actuator_delay_s, vf.actuator_lag_s,
                    float(act.phi), float(act.g0), float(act.g1)}) {
        w.f32(f);
    }
    w.u32(uint32_t(act.m));
    w.u32(vf.n_weights);
    for (float f : vf.weight_speeds_m_s) {
        w.f32(f);
    }
    for (const float(&q)[LAT_N_STATES] : vf.q) {
        for (float f : q) {
            w.f32(f);
        }
    }
    for (float f : vf.r) {
        w.f32(f);
    }
    uint32_t first_row = 0;
    for (uint32_t i = 0; i < LAT_TABLE_MAX_SEGMENTS; i++) {
        const GridSegment s = i < segments.size() ? segments[i] : GridSegment{0.0f, 0.0f, 0u};
        w.f32(s.v0_m_s);
        w.f32(s.dv_m_s);
        w.u32(s.n_points);
        w.u32(s.n_points == 0u ? 0u : first_row);
        first_row += s.n_points;
    }
    for (float f : rows.k) {
        w.f32(f);
    }
    for (size_t i = 0; i < n_rows; i++) {
        const Certificate c = i < certificate.size() ? certificate[i] : Certificate{0.0, 0.0, 1.0, 1.0};
        for (double x : {c.spectral_radius, c.delay_margin_s, c.stiffness_low, c.stiffness_high}) {
            w.f32(float(x));
        }
    }
    w.u32(lat_crc32_update(0, b.data(), b.size()));
    TableImage img;
    img.bytes = b.size();
    img.words.resize((b.size() + 3u) / 4u);
    std::memcpy(img.words.data(), b.data(), b.size());
    return img;
}

bool read_table_file(const std::string &path, TableImage *out, std::string *why)
{
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        *why = path + ": cannot open: " + std::strerror(errno);
        return false;
    }
    std::vector<uint8_t> b;
    uint8_t chunk[65536];
    size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0 && b.size() <= kMaxFileBytes) {
        b.insert(b.end(), chunk, chunk + n);
    }
    const bool failed = std::ferror(f) != 0;
    const int saved = errno;
    std::fclose(f);
    if (failed) {
        *why = path + ": cannot read: " + std::strerror(saved);
        return false;
    }
    if (b.size() > kMaxFileBytes) {
        *why = path + ": larger than 64 MiB, not a gain table";
        return false;
    }
    out->bytes = b.size();
    out->words.assign((b.size() + 3u) / 4u, 0u);
    std::memcpy(out->words.data(), b.data(), b.size());
    return true;
}

bool write_table_file(const std::string &path, const TableImage &img, std::string *why)
{
    std::FILE *f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
        *why = path + ": cannot create: " + std::strerror(errno);
        return false;
    }
    const bool wrote = std::fwrite(img.data(), 1, img.bytes, f) == img.bytes;
    const int saved = errno;
    const bool closed = std::fclose(f) == 0;
    if (!wrote || !closed) {
        *why = path + ": cannot write: " + std::strerror(wrote ? errno : saved);
        return false;
    }
    return true;
}

}  // namespace latctl
