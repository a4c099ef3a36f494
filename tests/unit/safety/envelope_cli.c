/*
 * envelope_cli — firmware/safety's envelope for an independent Python oracle
 * (tests/python/test_safety_envelope.py).
 *
 * argv: a b cf cr m max_lat_accel max_lat_jerk max_steer max_steer_rate cycle_s lsb
 * stdin: lines "vx yaw_rate raw prev_raw"; stdout: lines "out clamped" (clamped 0/1), one per
 * input.
 * Exit 2 when the limits are refused (prints "refused" and the limits struct, which must then be
 * zeroed: its eight fields).
 */
#include <stdio.h>
#include <stdlib.h>

#include "safety_envelope.h"

int main(int argc, char **argv)
{
    if (argc != 12) {
        fputs("usage: envelope_cli a b cf cr m max_lat_accel max_lat_jerk max_steer "
              "max_steer_rate cycle_s lsb < 'vx yaw_rate raw prev' lines\n",
              stderr);
        return 1;
    }
    float p[11];
    for (int i = 0; i < 11; i++) {
        p[i] = strtof(argv[i + 1], NULL);
    }
    const safety_vehicle_t v = {p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10]};
    safety_limits_t lim;
    if (!safety_limits_init(&lim, &v)) {
        printf("refused %g %g %g %g %g %g %g %g\n", (double)lim.wheelbase_m,
               (double)lim.understeer_gradient_rad_m_s2, (double)lim.max_lat_accel_m_s2,
               (double)lim.max_lat_jerk_m_s3, (double)lim.max_steer_rad,
               (double)lim.max_steer_rate_rad_s, (double)lim.cycle_s, (double)lim.angle_lsb_rad);
        return 2;
    }
    float vx, yaw_rate;
    long raw, prev;
    while (scanf("%f %f %ld %ld", &vx, &yaw_rate, &raw, &prev) == 4) {
        bool clamped = false;
        const int32_t out = safety_envelope_check_raw(&lim, vx, yaw_rate, (int32_t)raw,
                                                      (int32_t)prev, &clamped);
        printf("%ld %d\n", (long)out, clamped ? 1 : 0);
    }
    return 0;
}
