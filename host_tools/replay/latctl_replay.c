/*
 * latctl-replay — re-run a recorded latctld session offline and check its STEERING_CMD frames
 * bit for bit.
 *
 * The log is a candump/python-can `.log` of the bus during a `latctld --trigger frame` run: the
 * input frames the vehicle sent and the STEERING_CMD frames latctld answered with. The replay
 * feeds the input frames, in log order, through the very code latctld runs between its socket
 * and its socket (firmware/app: frame checks, sample assembly, fault state machine, the core,
 * the frame encoders) on the same frame-mode clock (closed samples × cycle time), with the
 * run's trajectory from its CSV, and compares each STEERING_CMD it builds with the one that was
 * on the bus. The first differing cycle is reported with both frames.
 * A logger started before latctld records samples the daemon never heard: the replay starts at
 * the sample (its VEHICLE_SPEED frame) that the first recorded STEERING_CMD answers.
 *
 * Exit status: 0 every frame identical; 1 bad usage; 2 bad input (vehicle, table, trajectory,
 * log); 3 mismatch.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "candump_log.h"
#include "cycle.h"
#include "table_source.h"
#include "traj_csv.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

enum { EXIT_OK = 0, EXIT_USAGE = 1, EXIT_INPUT = 2, EXIT_MISMATCH = 3 };

typedef struct {
    const char *vehicle_path, *table_spec, *traj_path, *log_path;
    unsigned rate_hz, engage_hold_ms;
    bool quiet;
} replay_args_t;

static void usage(FILE *to)
{
    fprintf(to,
            "usage: latctl-replay --vehicle V.toml --table SPEC --traj PATH.csv [--rate HZ]\n"
            "                     [--engage-hold-ms MS] [--quiet] LOG\n"
            "Re-runs a recorded `latctld --trigger frame` session offline (same frame checks,\n"
            "faults, core and encoders) and checks every STEERING_CMD bit for bit.\n"
            "  --rate HZ            the run's --rate (default 100)\n"
            "  --engage-hold-ms MS  the run's --engage-hold-ms (default 500)\n"
            "example:\n"
            "  latctl-replay --vehicle tables/sedan.toml --table tables/sedan.bin \\\n"
            "      --traj out/iso_lane_change/path.csv out/iso_lane_change/can.log\n");
}

static int parse_args(int argc, char **argv, replay_args_t *a)
{
    *a = (replay_args_t){.rate_hz = 100u, .engage_hold_ms = 500u};
    static const struct option opts[] = {
        {"vehicle", required_argument, NULL, 'v'}, {"table", required_argument, NULL, 't'},
        {"traj", required_argument, NULL, 'j'},    {"rate", required_argument, NULL, 'r'},
        {"engage-hold-ms", required_argument, NULL, 'e'},
        {"quiet", no_argument, NULL, 'q'},         {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int c;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        char *end = NULL;
        switch (c) {
        case 'v': a->vehicle_path = optarg; break;
        case 't': a->table_spec = optarg; break;
        case 'j': a->traj_path = optarg; break;
        case 'q': a->quiet = true; break;
        case 'r':
        case 'e': {
            const unsigned long v = strtoul(optarg, &end, 10);
            if (*optarg == '\0' || *end != '\0' || v > 60000ul || (c == 'r' && (v < 1ul || v > 1000ul))) {
                fprintf(stderr, "latctl-replay: bad --%s '%s'\n", c == 'r' ? "rate" : "engage-hold-ms",
                        optarg);
                return EXIT_USAGE;
            }
            *(c == 'r' ? &a->rate_hz : &a->engage_hold_ms) = (unsigned)v;
            break;
        }
        case 'h': usage(stdout); exit(EXIT_OK);
        default: usage(stderr); return EXIT_USAGE;
        }
    }
    if (optind != argc - 1 || a->vehicle_path == NULL || a->table_spec == NULL ||
        a->traj_path == NULL) {
        usage(stderr);
        return EXIT_USAGE;
    }
    a->log_path = argv[optind];
    return EXIT_OK;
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

static void print_frame(const char *label, const uint8_t data[CAN_FRAME_DLC])
{
    fprintf(stderr, "  %s %03X#", label, (unsigned)can_steering_cmd_frame_id);
    for (unsigned i = 0; i < CAN_FRAME_DLC; i++) {
        fprintf(stderr, "%02X", data[i]);
    }
    fputc('\n', stderr);
}

/** Recorded frames of one kind, in log order. */
typedef struct {
    candump_frame_t *frames;
    size_t count, cap;
} frame_list_t;

static bool frame_list_push(frame_list_t *l, const candump_frame_t *f)
{
    if (l->count == l->cap) {
        const size_t cap = l->cap == 0 ? 4096u : l->cap * 2u;
        candump_frame_t *p = realloc(l->frames, cap * sizeof *p);
        if (p == NULL) {
            return false;
        }
        l->frames = p;
        l->cap = cap;
    }
    l->frames[l->count++] = *f;
    return true;
}

/**
 * Read the log: input frames go to `inputs`, STEERING_CMD frames to `steering`;
 * *inputs_before_cmd is how many input frames came before the first STEERING_CMD.
 */
static bool read_log(const char *path, frame_list_t *inputs, frame_list_t *steering,
                     size_t *inputs_before_cmd)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        perror(path);
        return false;
    }
    char line[256];
    size_t lineno = 0;
    bool ok = true;
    while (ok && fgets(line, sizeof line, f) != NULL) {
        lineno++;
        candump_frame_t fr;
        switch (candump_parse_line(line, &fr)) {
        case CANDUMP_BLANK:
            break;
        case CANDUMP_MALFORMED:
        case CANDUMP_UNSUPPORTED:
            fprintf(stderr, "latctl-replay: %s:%zu: not a classic CAN log line\n", path, lineno);
            ok = false;
            break;
        case CANDUMP_OK:
            if (is_input_id(fr.id)) {
                ok = frame_list_push(inputs, &fr);
            } else if (fr.id == can_steering_cmd_frame_id) {
                if (steering->count == 0) {
                    *inputs_before_cmd = inputs->count;
                }
                ok = frame_list_push(steering, &fr);
            }
            break;
        }
    }
    fclose(f);
    return ok;
}

/** Index of the VEHICLE_SPEED frame opening the sample answered by the first STEERING_CMD. */
static size_t first_heard_input(const frame_list_t *inputs, size_t inputs_before_cmd)
{
    const uint32_t speed_id = can_input_frame_id(CAN_INPUT_VEHICLE_SPEED);
    for (size_t i = inputs_before_cmd; i > 0; i--) {
        if (inputs->frames[i - 1u].id == speed_id) {
            return i - 1u;
        }
    }
    return 0;
}

static int replay(const replay_args_t *a, const vehicle_file_t *vf, const lat_table_t *table,
                  const lat_traj_t *traj, const frame_list_t *inputs, size_t first_input,
                  const frame_list_t *steering)
{
    const int64_t cycle_ns = (1000000000ll + a->rate_hz / 2u) / (int64_t)a->rate_hz;
    static app_cycle_t cycle; /* large (the core context and counters): keep it off the stack */
    if (!app_cycle_init(&cycle, vf, table, cycle_ns, (int64_t)a->engage_hold_ms * 1000000ll)) {
        fprintf(stderr, "latctl-replay: the vehicle file's figures make no safety envelope or "
                        "actuator monitor\n");
        return EXIT_INPUT;
    }
    size_t cycles = 0;
    for (size_t i = first_input; i < inputs->count; i++) {
        const candump_frame_t *fr = &inputs->frames[i];
        const int64_t t_ns = (int64_t)cycles * cycle_ns;
        if (!app_frame_rx_handle(&cycle.rx, &cycle.inputs, fr->id, fr->data, fr->len, t_ns)) {
            continue;
        }
        app_cycle_output_t out;
        app_cycle_run(&cycle, t_ns, traj, 0, &out);
        if (cycles >= steering->count) {
            fprintf(stderr, "latctl-replay: cycle %zu: the log ends before its STEERING_CMD\n",
                    cycles);
            return EXIT_MISMATCH;
        }
        const candump_frame_t *rec = &steering->frames[cycles];
        if (rec->len != out.steering.len || memcmp(rec->data, out.steering.data, rec->len) != 0) {
            fprintf(stderr, "latctl-replay: first mismatch at cycle %zu (t = %.3f s, log time %.6f)\n",
                    cycles, (double)t_ns * 1e-9, rec->time_s);
            print_frame("recorded:", rec->data);
            print_frame("replayed:", out.steering.data);
            fprintf(stderr, "  replayed state %s, faults 0x%04X, delta %.6f rad\n",
                    latctl_state_name(out.state), (unsigned)out.faults,
                    out.core_ran ? (double)out.result.delta_rad : 0.0);
            return EXIT_MISMATCH;
        }
        cycles++;
    }
    /* latctld's last frame is its shutdown command (ACTIVE = 0, the held angle). */
    app_frame_t final_frame;
    app_output_build_final(&cycle.out, &final_frame);
    const size_t extra = steering->count - cycles;
    if (extra > 1u || (extra == 1u && memcmp(steering->frames[cycles].data, final_frame.data,
                                             CAN_FRAME_DLC) != 0)) {
        fprintf(stderr, "latctl-replay: %zu STEERING_CMD frame(s) after the last sample, expected "
                        "at most the shutdown frame\n", extra);
        return EXIT_MISMATCH;
    }
    if (!a->quiet) {
        printf("latctl-replay: %zu cycles, %zu STEERING_CMD frames identical bit for bit%s\n",
               cycles, cycles + extra, extra == 1u ? " (shutdown frame included)" : "");
    }
    return EXIT_OK;
}

int main(int argc, char **argv)
{
    replay_args_t a;
    const int rc_args = parse_args(argc, argv, &a);
    if (rc_args != EXIT_OK) {
        return rc_args;
    }
    char err[512];
    static vehicle_file_t vf;
    if (!vehicle_file_load(a.vehicle_path, &vf, err, sizeof err)) {
        fprintf(stderr, "latctl-replay: %s\n", err);
        return EXIT_INPUT;
    }
    table_source_t src;
    if (!table_source_load(a.table_spec, &src, err, sizeof err)) {
        fprintf(stderr, "latctl-replay: table: %s\n", err);
        return EXIT_INPUT;
    }
    int rc = EXIT_INPUT;
    traj_csv_t traj = {0};
    frame_list_t inputs = {0}, steering = {0};
    size_t inputs_before_cmd = 0;
    if (!vehicle_file_matches_table(&vf, &src.table, err, sizeof err)) {
        fprintf(stderr, "latctl-replay: table '%s' does not match '%s': %s\n", a.table_spec,
                a.vehicle_path, err);
    } else if (!traj_csv_load(a.traj_path, 1u, &traj, err, sizeof err)) {
        fprintf(stderr, "latctl-replay: trajectory: %s\n", err);
    } else if (read_log(a.log_path, &inputs, &steering, &inputs_before_cmd)) {
        if (steering.count == 0) {
            fprintf(stderr, "latctl-replay: %s: no STEERING_CMD frame: not a latctld session\n",
                    a.log_path);
        } else {
            rc = replay(&a, &vf, &src.table, &traj.view, &inputs,
                        first_heard_input(&inputs, inputs_before_cmd), &steering);
        }
    }
    free(inputs.frames);
    free(steering.frames);
    traj_csv_free(&traj);
    table_source_release(&src);
    return rc;
}
