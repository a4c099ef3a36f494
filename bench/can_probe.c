/*
 * can_probe.c — the vehicle side of benchmark 4: replays pre-encoded CAN frames in groups at a
 * fixed period (clock_nanosleep to absolute deadlines) and records, from a second raw socket
 * with kernel receive stamps (SO_TIMESTAMPNS), every frame of the IDs asked for. C so that the
 * sender costs the machine (or the VM under emulation) next to nothing and keeps its period.
 *
 *   bench-can-probe IFACE FRAMES.bin GROUP PERIOD_US OUT.csv ID[,ID...] [UNTIL_ID:COUNT]
 *
 * FRAMES.bin: struct can_frame records (16 bytes each, as SocketCAN), GROUP of them per period,
 * played to the end or until COUNT frames of UNTIL_ID have been recorded.
 * OUT.csv: id,stamp_ns,byte2 per recorded frame (stamps CLOCK_REALTIME as the kernel gives
 * them; only differences matter). Exit 0 ok, 1 bad use, 2 I/O or socket error.
 */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define MAX_IDS 8
#define DRAIN_NS 1000000000LL /* after the last group: wait this long for the last replies */

typedef struct {
    uint32_t id;
    int64_t stamp_ns;
    uint8_t byte2;
} record_t;

static int fail(const char *what)
{
    fprintf(stderr, "bench-can-probe: %s: %s\n", what, strerror(errno));
    return 2;
}

static int open_can(const char *iface, int *fd)
{
    *fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (*fd < 0) {
        return fail("socket");
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface);
    if (ioctl(*fd, SIOCGIFINDEX, &ifr) != 0) {
        return fail(iface);
    }
    struct sockaddr_can addr = { .can_family = AF_CAN, .can_ifindex = ifr.ifr_ifindex };
    if (bind(*fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        return fail("bind");
    }
    return 0;
}

static int64_t now_ns(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* every frame waiting on the sniffer socket into recs (up to cap) */
static size_t drain(int fd, record_t *recs, size_t n, size_t cap)
{
    for (;;) {
        struct can_frame f;
        char ctrl[CMSG_SPACE(sizeof(struct timespec))];
        struct iovec iov = { &f, sizeof f };
        struct msghdr msg = { .msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctrl,
                              .msg_controllen = sizeof ctrl };
        const ssize_t got = recvmsg(fd, &msg, MSG_DONTWAIT);
        if (got < 0) {
            return n; /* EAGAIN: empty (other errors end the drain too) */
        }
        for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c != NULL; c = CMSG_NXTHDR(&msg, c)) {
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS && n < cap) {
                struct timespec ts;
                memcpy(&ts, CMSG_DATA(c), sizeof ts);
                recs[n++] = (record_t){ f.can_id & CAN_SFF_MASK,
                                        (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec,
                                        f.data[2] };
            }
        }
    }
}

int main(int argc, char **argv)
{
    if (argc != 7 && argc != 8) {
        fputs("usage: bench-can-probe IFACE FRAMES.bin GROUP PERIOD_US OUT.csv ID[,ID...] "
              "[UNTIL_ID:COUNT]\n", stderr);
        return 1;
    }
    unsigned long until_id = 0, until_count = 0;
    if (argc == 8) {
        char *colon = NULL;
        until_id = strtoul(argv[7], &colon, 0);
        until_count = colon != NULL && *colon == ':' ? strtoul(colon + 1, NULL, 10) : 0;
    }
    const long group = strtol(argv[3], NULL, 10), period_us = strtol(argv[4], NULL, 10);
    struct can_filter filters[MAX_IDS];
    size_t n_ids = 0;
    for (char *t = strtok(argv[6], ","); t != NULL && n_ids < MAX_IDS; t = strtok(NULL, ",")) {
        filters[n_ids++] = (struct can_filter){ (canid_t)strtoul(t, NULL, 0), CAN_SFF_MASK };
    }
    FILE *in = fopen(argv[2], "rb");
    if (group < 1 || period_us < 1 || n_ids == 0 || in == NULL) {
        fputs("bench-can-probe: bad GROUP, PERIOD_US, ID list or FRAMES.bin\n", stderr);
        return 1;
    }
    if (fseek(in, 0, SEEK_END) != 0) {
        return fail("FRAMES.bin");
    }
    const size_t n_frames = (size_t)ftell(in) / sizeof(struct can_frame);
    rewind(in);
    struct can_frame *frames = calloc(n_frames, sizeof *frames);
    record_t *recs = calloc(4 * n_frames + 64, sizeof *recs);
    if (frames == NULL || recs == NULL ||
        fread(frames, sizeof *frames, n_frames, in) != n_frames) {
        return fail("FRAMES.bin");
    }
    fclose(in);
    int tx, rx;
    int on = 1, rcvbuf = 8 << 20;
    if (open_can(argv[1], &tx) != 0 || open_can(argv[1], &rx) != 0) {
        return 2;
    }
    const socklen_t filters_len = (socklen_t)(n_ids * sizeof filters[0]);
    if (setsockopt(rx, SOL_CAN_RAW, CAN_RAW_FILTER, filters, filters_len) != 0 ||
        setsockopt(rx, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0 ||
        setsockopt(rx, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf) != 0) {
        return fail("setsockopt");
    }
    const size_t cap = 4 * n_frames + 64;
    size_t n = 0;
    unsigned long seen = 0; /* recorded frames of until_id */
    struct timespec next;
    (void)clock_gettime(CLOCK_MONOTONIC, &next);
    for (size_t i = 0; i < n_frames; i += (size_t)group) {
        for (size_t j = i; j < i + (size_t)group && j < n_frames; j++) {
            if (write(tx, &frames[j], sizeof frames[j]) != (ssize_t)sizeof frames[j]) {
                return fail("write");
            }
        }
        const size_t before = n;
        n = drain(rx, recs, n, cap);
        for (size_t k = before; k < n; k++) {
            seen += recs[k].id == until_id;
        }
        if (until_count > 0 && seen >= until_count) {
            break;
        }
        next.tv_nsec += period_us * 1000L;
        while (next.tv_nsec >= 1000000000L) {
            next.tv_nsec -= 1000000000L;
            next.tv_sec++;
        }
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR) {
        }
    }
    for (const int64_t end = now_ns() + DRAIN_NS; now_ns() < end;) {
        n = drain(rx, recs, n, cap);
        usleep(1000);
    }
    FILE *out = fopen(argv[5], "w");
    if (out == NULL) {
        return fail(argv[5]);
    }
    fputs("id,stamp_ns,byte2\n", out);
    for (size_t i = 0; i < n; i++) {
        fprintf(out, "%u,%lld,%u\n", recs[i].id, (long long)recs[i].stamp_ns, recs[i].byte2);
    }
    if (fclose(out) != 0) {
        return fail(argv[5]);
    }
    free(frames);
    free(recs);
    return 0;
}
