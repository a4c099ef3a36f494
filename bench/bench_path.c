/* bench_path.c — see bench_path.h. */
#include "bench_path.h"

#include <math.h>

void bench_lane_change(double x_m, double *y_m, double *theta_rad, double *kappa_1_m)
{
    const double w = 2.0 * M_PI / 120.0, dy = 1.75 * w * sin(w * x_m);
    *y_m = 1.75 * (1.0 - cos(w * x_m));
    *theta_rad = atan(dy);
    *kappa_1_m = 1.75 * w * w * cos(w * x_m) / pow(1.0 + dy * dy, 1.5);
}
