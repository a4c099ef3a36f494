/* traj_input.c — trajectory snapshots from shm, last-good and staleness (see traj_input.h). */
#include "traj_input.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fault_bits.h"

#define REOPEN_PERIOD_NS 1000000000LL

bool traj_input_init(daemon_traj_input_t *ti, const char *shm_name, int64_t stale_ns,
                     bool publish_time_is_clock, FILE *log)
{
    memset(ti, 0, sizeof *ti);
    (void)snprintf(ti->name, sizeof ti->name, "%s", shm_name); /* for the log; cli.c bounds it */
    ti->stale_ns = stale_ns;
    ti->publish_time_is_clock = publish_time_is_clock;
    ti->reader = (traj_shm_reader_t){.fd = -1, .header = NULL, .map_bytes = 0};
    ti->log = log;
    for (unsigned i = 0; i < 2; i++) {
        ti->buf[i] = calloc(TRAJ_INPUT_MAX_POINTS, sizeof(lat_traj_point_t));
        if (ti->buf[i] == NULL) {
            traj_input_close(ti);
            errno = ENOMEM;
            return false;
        }
    }
    return true;
}

void traj_input_close(daemon_traj_input_t *ti)
{
    traj_shm_reader_close(&ti->reader);
    for (unsigned i = 0; i < 2; i++) {
        free(ti->buf[i]);
        ti->buf[i] = NULL;
    }
    ti->have_good = false;
}

void traj_input_accept(daemon_traj_input_t *ti, const traj_shm_snapshot_t *snap,
                       int64_t published_ns)
{
    ti->good_buf ^= 1u;
    ti->good = (lat_traj_t){
        .points = ti->buf[ti->good_buf],
        .count = snap->count,
        .origin_x_mm = snap->origin_x_mm,
        .origin_y_mm = snap->origin_y_mm,
        .id = (uint32_t)snap->seq,
    };
    ti->have_good = true;
    ti->good_published_ns = published_ns;
    ti->seq_known = true;
    ti->seq_seen = snap->seq;
    ti->latest_rejected = false;
    if (ti->log != NULL) {
        (void)fprintf(ti->log, "latctld: trajectory %s seq %llu: %u points, origin (%d, %d) mm\n",
                      ti->name, (unsigned long long)snap->seq, (unsigned)snap->count,
                      (int)snap->origin_x_mm, (int)snap->origin_y_mm);
    }
}

void traj_input_reject(daemon_traj_input_t *ti, uint64_t seq, traj_shm_status_t status,
                       uint32_t bad_index)
{
    ti->seq_known = true;
    ti->seq_seen = seq;
    ti->latest_rejected = true;
    ti->latest_reject_reason = traj_shm_status_name(status);
    if (ti->log != NULL) {
        (void)fprintf(ti->log, "latctld: trajectory %s seq %llu rejected: %s", ti->name,
                      (unsigned long long)seq, traj_shm_status_name(status));
        if (status == TRAJ_SHM_NONFINITE || status == TRAJ_SHM_ZERO_SEGMENT ||
            status == TRAJ_SHM_BAD_KAPPA) {
            (void)fprintf(ti->log, " at point %u", (unsigned)bad_index);
        }
        (void)fprintf(ti->log, "%s\n", ti->have_good ? " (keeping the last good one)" : "");
    }
}

static bool is_stale(const daemon_traj_input_t *ti, int64_t now_ns)
{
    return ti->have_good && ti->stale_ns > 0 && now_ns - ti->good_published_ns > ti->stale_ns;
}

static bool same_object(const traj_shm_reader_t *a, const traj_shm_reader_t *b)
{
    struct stat sa, sb;
    return fstat(a->fd, &sa) == 0 && fstat(b->fd, &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

/**
 * Open the object when it is not open (tried every cycle: one failing shm_open). While it is
 * open but gives nothing fresh, look once per second whether the name now holds another object
 * (the planner restarted and recreated it) and switch to it.
 */
static bool ensure_open(daemon_traj_input_t *ti, int64_t now_ns)
{
    if (ti->reader.header == NULL) {
        if (traj_shm_reader_open(&ti->reader, ti->name) != TRAJ_SHM_OK) {
            return false;
        }
        ti->seq_known = false;
        ti->last_open_try_ns = now_ns;
        return true;
    }
    const bool fresh = ti->have_good && !is_stale(ti, now_ns);
    if (fresh || now_ns - ti->last_open_try_ns < REOPEN_PERIOD_NS) {
        return true;
    }
    ti->last_open_try_ns = now_ns;
    traj_shm_reader_t other;
    if (traj_shm_reader_open(&other, ti->name) != TRAJ_SHM_OK) {
        return true; /* name gone: keep reading what we have */
    }
    if (same_object(&ti->reader, &other)) {
        traj_shm_reader_close(&other);
        return true;
    }
    traj_shm_reader_close(&ti->reader);
    ti->reader = other;
    ti->seq_known = false; /* a new object restarts its sequence */
    return true;
}

void traj_input_poll(daemon_traj_input_t *ti, int64_t now_ns)
{
    if (!ensure_open(ti, now_ns)) {
        return;
    }
    const uint64_t seq = traj_shm_reader_seq(&ti->reader);
    if ((seq & 1u) != 0 || (ti->seq_known && seq == ti->seq_seen)) {
        return; /* mid-write (next cycle), or nothing new */
    }
    traj_shm_snapshot_t snap;
    memset(&snap, 0, sizeof snap);
    const traj_shm_status_t st =
        traj_shm_reader_snapshot(&ti->reader, ti->buf[ti->good_buf ^ 1u], TRAJ_INPUT_MAX_POINTS,
                                 &snap);
    switch (st) {
    case TRAJ_SHM_OK: {
        int64_t published = now_ns;
        if (ti->publish_time_is_clock && snap.publish_time_ns < now_ns) {
            published = snap.publish_time_ns;
        }
        traj_input_accept(ti, &snap, published);
        break;
    }
    case TRAJ_SHM_EMPTY:
    case TRAJ_SHM_BUSY:
        break; /* nothing to judge yet: look again next cycle */
    case TRAJ_SHM_NO_OBJECT:
    case TRAJ_SHM_SYS_ERROR:
        traj_shm_reader_close(&ti->reader);
        break;
    case TRAJ_SHM_TOO_SMALL:
    case TRAJ_SHM_BAD_MAGIC:
    case TRAJ_SHM_BAD_VERSION:
    case TRAJ_SHM_BAD_HEADER_BYTES:
    case TRAJ_SHM_BAD_CAPACITY:
    case TRAJ_SHM_BAD_COUNT:
    case TRAJ_SHM_BUFFER_TOO_SMALL:
    case TRAJ_SHM_NONFINITE:
    case TRAJ_SHM_ZERO_SEGMENT:
    case TRAJ_SHM_BAD_KAPPA:
        traj_input_reject(ti, seq, st, snap.bad_index);
        break;
    }
}

uint16_t traj_input_faults(const daemon_traj_input_t *ti, int64_t now_ns)
{
    uint16_t bits = 0;
    if (!ti->have_good) {
        bits |= FAULT_NO_TRAJ;
    }
    if (ti->latest_rejected) {
        bits |= FAULT_TRAJ_INVALID;
    }
    if (is_stale(ti, now_ns)) {
        bits |= FAULT_TRAJ_STALE;
    }
    return bits;
}

const lat_traj_t *traj_input_view(const daemon_traj_input_t *ti, int64_t now_ns)
{
    return ti->have_good && !is_stale(ti, now_ns) ? &ti->good : NULL;
}
