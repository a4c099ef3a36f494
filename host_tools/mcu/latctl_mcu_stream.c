/*
 * latctl-mcu-stream — turn a recorded `latctld --trigger frame` session (candump log, its
 * trajectory CSV, the vehicle file it ran with) into the MCU replay's frame stream
 * (platform/cortex-m/mcu_stream.h).
 *
 * The input frames are taken in log order from the sample latctld first answered (its
 * VEHICLE_SPEED frame before the first STEERING_CMD, as latctl-replay does); the trajectory is
 * converted to float32 local-frame points by traj_csv (the rule latctl-traj publish uses, so
 * the points are latctld's bit for bit).
 *
 *   latctl-mcu-stream --vehicle V.toml --traj PATH.csv [--rate HZ] [--engage-hold-ms MS] LOG OUT
 * Exit status: 0 written; 1 bad usage; 2 bad input or I/O error.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can_frames.h"
#include "candump_log.h"
#include "mcu_stream.h"
#include "traj_csv.h"

static void usage(FILE *to)
{
    fprintf(to,
            "usage: latctl-mcu-stream --vehicle V.toml --traj PATH.csv [--rate HZ]\n"
            "                         [--engage-hold-ms MS] LOG OUT\n"
            "Writes the MCU replay's frame stream from a recorded latctld session.\n"
            "example:\n"
            "  latctl-mcu-stream --vehicle tables/sedan-track.toml --traj rec/iso-dlc-60.path.csv \\\n"
            "      rec/iso-dlc-60.can.log build/mcu/iso-dlc-60.stream\n");
}

static bool is_input_id(uint32_t id)
{
    for (int k = 0; k < CAN_INPUT_KINDS; k++) {
        if (can_input_frame_id((can_input_kind_t)k) == id) {
            return true;
        }
    }
    return false;
}

static char *read_text(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    static char buf[65536];
    *len = fread(buf, 1, sizeof buf, f);
    const bool ok = ferror(f) == 0 && feof(f) != 0;
    fclose(f);
    return ok ? buf : NULL;
}

int main(int argc, char **argv)
{
    const char *vehicle_path = NULL, *traj_path = NULL;
    unsigned rate_hz = 100u, hold_ms = 500u;
    static const struct option opts[] = {
        {"vehicle", required_argument, NULL, 'v'}, {"traj", required_argument, NULL, 'j'},
        {"rate", required_argument, NULL, 'r'},    {"engage-hold-ms", required_argument, NULL, 'e'},
        {"help", no_argument, NULL, 'h'},          {NULL, 0, NULL, 0},
    };
    int c;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        switch (c) {
        case 'v': vehicle_path = optarg; break;
        case 'j': traj_path = optarg; break;
        case 'r': rate_hz = (unsigned)strtoul(optarg, NULL, 10); break;
        case 'e': hold_ms = (unsigned)strtoul(optarg, NULL, 10); break;
        case 'h': usage(stdout); return 0;
        default: usage(stderr); return 1;
        }
    }
    if (vehicle_path == NULL || traj_path == NULL || argc - optind != 2 || rate_hz < 1u ||
        rate_hz > 1000u) {
        usage(stderr);
        return 1;
    }
    size_t vlen = 0;
    const char *vtext = read_text(vehicle_path, &vlen);
    char err[512];
    traj_csv_t traj = {0};
    if (vtext == NULL) {
        fprintf(stderr, "latctl-mcu-stream: %s: cannot read (or larger than 64 KiB)\n", vehicle_path);
        return 2;
    }
    if (!traj_csv_load(traj_path, 1u, &traj, err, sizeof err)) {
        fprintf(stderr, "latctl-mcu-stream: trajectory: %s\n", err);
        return 2;
    }
    FILE *log = fopen(argv[optind], "r");
    if (log == NULL) {
        perror(argv[optind]);
        return 2;
    }
    /* pass 1: the inputs, and how many came before the first STEERING_CMD */
    size_t cap = 4096, n = 0, before_cmd = 0;
    bool seen_cmd = false;
    mcu_stream_frame_t *frames = malloc(cap * sizeof *frames);
    char line[256];
    int rc = 0;
    while (frames != NULL && fgets(line, sizeof line, log) != NULL) {
        candump_frame_t fr;
        const candump_status_t st = candump_parse_line(line, &fr);
        if (st == CANDUMP_BLANK) {
            continue;
        }
        if (st != CANDUMP_OK) {
            fprintf(stderr, "latctl-mcu-stream: %s: not a classic CAN log line: %s", argv[optind], line);
            rc = 2;
            break;
        }
        if (fr.id == can_steering_cmd_frame_id && !seen_cmd) {
            seen_cmd = true;
            before_cmd = n;
        }
        if (!is_input_id(fr.id)) {
            continue;
        }
        if (n == cap) {
            cap *= 2u;
            mcu_stream_frame_t *p = realloc(frames, cap * sizeof *frames);
            if (p == NULL) {
                break;
            }
            frames = p;
        }
        memset(&frames[n], 0, sizeof frames[n]);
        frames[n].id = fr.id;
        frames[n].len = fr.len;
        memcpy(frames[n].data, fr.data, sizeof frames[n].data);
        n++;
    }
    fclose(log);
    if (frames == NULL || rc != 0 || !seen_cmd) {
        if (rc == 0) {
            fprintf(stderr, "latctl-mcu-stream: %s\n", frames == NULL ? "out of memory"
                                                     : "no STEERING_CMD: not a latctld session");
        }
        free(frames);
        traj_csv_free(&traj);
        return 2;
    }
    size_t first = 0;
    const uint32_t speed_id = can_input_frame_id(CAN_INPUT_VEHICLE_SPEED);
    for (size_t i = before_cmd; i > 0; i--) {
        if (frames[i - 1u].id == speed_id) {
            first = i - 1u;
            break;
        }
    }
    const mcu_stream_header_t h = {
        .magic = MCU_STREAM_MAGIC, .version = MCU_STREAM_VERSION,
        .cycle_ns = (1000000000ll + rate_hz / 2u) / (int64_t)rate_hz,
        .hold_ns = (int64_t)hold_ms * 1000000ll, .vehicle_bytes = (uint32_t)vlen,
        .n_points = traj.view.count, .origin_x_mm = traj.view.origin_x_mm,
        .origin_y_mm = traj.view.origin_y_mm, .n_frames = (uint32_t)(n - first),
    };
    static const uint8_t zeros[4] = {0};
    FILE *out = fopen(argv[optind + 1], "wb");
    const bool ok = out != NULL && fwrite(&h, sizeof h, 1, out) == 1 &&
                    fwrite(vtext, 1, vlen, out) == vlen &&
                    fwrite(zeros, 1, (4u - vlen % 4u) % 4u, out) == (4u - vlen % 4u) % 4u &&
                    fwrite(traj.view.points, sizeof traj.view.points[0], traj.view.count, out) ==
                        traj.view.count &&
                    fwrite(frames + first, sizeof *frames, n - first, out) == n - first;
    if (out == NULL || fclose(out) != 0 || !ok) {
        fprintf(stderr, "latctl-mcu-stream: %s: write error\n", argv[optind + 1]);
        rc = 2;
    }
    free(frames);
    traj_csv_free(&traj);
    return rc;
}
