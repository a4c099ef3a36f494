/* test_paths.c — analytic paths (double precision) that the drive tests sample. */
#include "core_test.h"

test_path_sample_t test_path_at(const test_path_t *path, double u)
{
    test_path_sample_t p = { 0, 0, 0, 0 };
    switch (path->shape) {
    case TEST_PATH_STRAIGHT:
        p.x = u * cos(0.3);
        p.y = u * sin(0.3);
        p.theta = 0.3;
        break;
    case TEST_PATH_CIRCLE: {
        const double r = path->radius_m;
        p.x = r * sin(u / r);
        p.y = r * (1.0 - cos(u / r));
        p.theta = u / r;
        p.kappa = 1.0 / r;
        break;
    }
    case TEST_PATH_LANE_CHANGE: {
        const double w = 2.0 * M_PI / 120.0, amp = 1.75;
        const double dy = amp * w * sin(w * u), ddy = amp * w * w * cos(w * u);
        p.x = u;
        p.y = amp * (1.0 - cos(w * u));
        p.theta = atan(dy);
        p.kappa = ddy / pow(1.0 + dy * dy, 1.5);
        break;
    }
    }
    return p;
}

void test_path_points(const test_path_t *path, double u0, double du, uint32_t n, double noise_m,
                      test_rng_t *rng, lat_traj_point_t *out)
{
    for (uint32_t i = 0; i < n; i++) {
        const test_path_sample_t p = test_path_at(path, u0 + du * i);
        const double nx = noise_m > 0.0 ? test_rng_gauss(rng, noise_m) : 0.0;
        const double ny = noise_m > 0.0 ? test_rng_gauss(rng, noise_m) : 0.0;
        out[i].x_m = (float)(p.x + nx);
        out[i].y_m = (float)(p.y + ny);
        out[i].theta_rad = (float)p.theta;
        out[i].kappa_1_m = (float)p.kappa;
    }
}

/* Oracle: brute force over every point, same float arithmetic, lowest index wins a tie. */
uint32_t test_nearest_brute_force(const lat_traj_point_t *pts, uint32_t n, float x, float y)
{
    uint32_t best = 0;
    float best_d2 = INFINITY;
    for (uint32_t i = 0; i < n; i++) {
        const float dx = x - pts[i].x_m, dy = y - pts[i].y_m;
        const float d2 = dx * dx + dy * dy;
        if (d2 < best_d2) {
            best_d2 = d2;
            best = i;
        }
    }
    return best;
}
