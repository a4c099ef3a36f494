/* bench_path.h — the trajectory the C benchmarks drive along. */
#ifndef BENCH_PATH_H
#define BENCH_PATH_H

/** y = 1.75·(1 − cos(2πx/120)), a 3.5 m lane change every 60 m: y, heading and curvature at x. */
void bench_lane_change(double x_m, double *y_m, double *theta_rad, double *kappa_1_m);

#endif /* BENCH_PATH_H */
