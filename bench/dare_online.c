/* dare_online.c — Tustin discretisation and the iterative DARE solve (see dare_online.h). */
#include "dare_online.h"

#include <math.h>
#include <string.h>

#include "lat_model.h"

enum { N = LAT_N_STATES };

/* Solve M·X = R for X (both N×N) by Gauss–Jordan with partial pivoting; false if singular. */
static bool solve_matrix(double m[N][N], double rhs[N][N], double x[N][N])
{
    for (int c = 0; c < N; c++) {
        int piv = c;
        for (int r = c + 1; r < N; r++) {
            if (fabs(m[r][c]) > fabs(m[piv][c])) {
                piv = r;
            }
        }
        if (!(fabs(m[piv][c]) > 0.0)) {
            return false;
        }
        for (int j = 0; j < N; j++) {
            double t = m[c][j];
            m[c][j] = m[piv][j];
            m[piv][j] = t;
            t = rhs[c][j];
            rhs[c][j] = rhs[piv][j];
            rhs[piv][j] = t;
        }
        for (int r = 0; r < N; r++) {
            if (r == c) {
                continue;
            }
            const double f = m[r][c] / m[c][c];
            for (int j = 0; j < N; j++) {
                m[r][j] -= f * m[c][j];
                rhs[r][j] -= f * rhs[c][j];
            }
        }
    }
    for (int r = 0; r < N; r++) {
        for (int j = 0; j < N; j++) {
            x[r][j] = rhs[r][j] / m[r][r];
        }
    }
    return true;
}

bool dare_tustin_model(const lat_vehicle_t *veh, float vx_m_s, double ts_s, dare_model_t *out)
{
    lat_model_t c;
    if (!lat_model_at(veh, vx_m_s, &c)) {
        return false;
    }
    double lhs[N][N], rhs[N][N];
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            const double half = 0.5 * ts_s * (double)c.a[i][j];
            lhs[i][j] = (i == j ? 1.0 : 0.0) - half;
            rhs[i][j] = (i == j ? 1.0 : 0.0) + half;
        }
        out->bd[i] = (double)c.b[i] * ts_s;
    }
    return solve_matrix(lhs, rhs, out->ad);
}

/* K = (R + BᵀPB)⁻¹·BᵀPA for P (only read), and optionally the Riccati step P_next */
static double gain_and_step(const dare_model_t *m, double p[N][N], const double q[N],
                            double r, double k[N], double p_next[N][N])
{
    double pa[N][N], pb[N];
    for (int i = 0; i < N; i++) {
        pb[i] = 0.0;
        for (int j = 0; j < N; j++) {
            double s = 0.0;
            for (int l = 0; l < N; l++) {
                s += p[i][l] * m->ad[l][j];
            }
            pa[i][j] = s;
            pb[i] += p[i][j] * m->bd[j];
        }
    }
    double btpb = 0.0;
    for (int i = 0; i < N; i++) {
        btpb += m->bd[i] * pb[i];
    }
    const double denom = r + btpb;
    double btpa[N];
    for (int j = 0; j < N; j++) {
        double s = 0.0;
        for (int i = 0; i < N; i++) {
            s += m->bd[i] * pa[i][j];
        }
        btpa[j] = s;
        k[j] = s / denom;
    }
    if (p_next == NULL) {
        return 0.0;
    }
    double change = 0.0;
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            double atpa = 0.0;
            for (int l = 0; l < N; l++) {
                atpa += m->ad[l][i] * pa[l][j];
            }
            /* AᵀPB (R + BᵀPB)⁻¹ BᵀPA = btpa[i]·btpa[j]/denom (PB's transpose times A is BᵀPA) */
            p_next[i][j] = atpa - btpa[i] * btpa[j] / denom + (i == j ? q[i] : 0.0);
            change = fmax(change, fabs(p_next[i][j] - p[i][j]));
        }
    }
    return change;
}

dare_gain_t dare_solve(const dare_model_t *m, const double q[LAT_N_STATES], double r,
                       double tolerance, unsigned max_iterations)
{
    double p[N][N] = { { 0 } }, next[N][N];
    for (int i = 0; i < N; i++) {
        p[i][i] = q[i];
    }
    dare_gain_t g = { .iterations = 0, .last_change = INFINITY, .converged = false };
    while (g.iterations < max_iterations) {
        g.last_change = gain_and_step(m, p, q, r, g.k, next);
        memcpy(p, next, sizeof p);
        g.iterations++;
        if (g.last_change < tolerance) {
            g.converged = true;
            break;
        }
    }
    (void)gain_and_step(m, p, q, r, g.k, NULL);
    return g;
}
