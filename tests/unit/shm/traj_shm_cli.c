/*
 * traj_shm_cli.c — the C trajectory shm reader and writer from the command line, so the Python
 * tests can check them against latctl.traj_shm (tests/python/test_traj_shm_c_interop.py).
 * Not a product tool.
 *   traj_shm_cli read NAME
 *       -> status=S seq=N count=N capacity=N time=NS ox=MM oy=MM bad=I
 *          then, when status=OK, one line "x y theta kappa" (%.9g) per point
 *   traj_shm_cli write NAME CAPACITY ORIGIN_X_MM ORIGIN_Y_MM TIME_NS  < "x y theta kappa" lines
 *       -> status=S
 * Exit status 0 when the command ran (whatever the status), 2 on bad usage. `write` reads
 * points until the first line that is not four numbers.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "traj_shm_reader.h"
#include "traj_shm_writer.h"

#define CLI_MAX_POINTS 65536u

static lat_traj_point_t points[CLI_MAX_POINTS];

static int do_read(const char *name)
{
    traj_shm_reader_t r;
    traj_shm_status_t st = traj_shm_reader_open(&r, name);
    traj_shm_snapshot_t s = {0};
    if (st == TRAJ_SHM_OK) {
        st = traj_shm_reader_snapshot(&r, points, CLI_MAX_POINTS, &s);
    }
    printf("status=%s seq=%llu count=%u capacity=%u time=%lld ox=%d oy=%d bad=%u\n",
           traj_shm_status_name(st), (unsigned long long)s.seq, s.count, s.capacity,
           (long long)s.publish_time_ns, s.origin_x_mm, s.origin_y_mm, s.bad_index);
    for (uint32_t i = 0; st == TRAJ_SHM_OK && i < s.count; ++i) {
        printf("%.9g %.9g %.9g %.9g\n", (double)points[i].x_m, (double)points[i].y_m,
               (double)points[i].theta_rad, (double)points[i].kappa_1_m);
    }
    traj_shm_reader_close(&r);
    return 0;
}

static int do_write(char **argv)
{
    uint32_t n = 0;
    lat_traj_point_t p;
    while (n < CLI_MAX_POINTS &&
           scanf("%f %f %f %f", &p.x_m, &p.y_m, &p.theta_rad, &p.kappa_1_m) == 4) {
        points[n++] = p;
    }
    traj_shm_writer_t w;
    traj_shm_status_t st = traj_shm_writer_open(&w, argv[2], (uint32_t)strtoul(argv[3], NULL, 0));
    if (st == TRAJ_SHM_OK) {
        st = traj_shm_writer_publish(&w, points, n, (int32_t)strtol(argv[4], NULL, 0),
                                     (int32_t)strtol(argv[5], NULL, 0),
                                     (int64_t)strtoll(argv[6], NULL, 0));
        traj_shm_writer_close(&w);
    }
    printf("status=%s\n", traj_shm_status_name(st));
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "read") == 0) {
        return do_read(argv[2]);
    }
    if (argc == 7 && strcmp(argv[1], "write") == 0) {
        return do_write(argv);
    }
    fprintf(stderr, "usage: traj_shm_cli read NAME | write NAME CAPACITY OX_MM OY_MM TIME_NS\n");
    return 2;
}
