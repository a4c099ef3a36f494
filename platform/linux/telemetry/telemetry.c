/* telemetry.c — see telemetry.h. One worker thread drains an SPSC ring into lcm_publish. */
#include "telemetry.h"

#include <lcm/lcm.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* 256 records ≈ 2.5 s at 100 Hz: enough to ride out a scheduling hiccup of the worker. */
#define RING_SLOTS 256u

typedef enum { RECORD_CYCLE, RECORD_TRAJ } record_kind_t;

typedef struct {
    record_kind_t kind;
    latctl_lcm_cycle_t cycle;
    latctl_lcm_traj_event_t traj;
    char reason[TELEMETRY_REASON_MAX];
} record_t;

struct telemetry {
    lcm_t *lcm;
    pthread_t worker;
    record_t slots[RING_SLOTS];
    /* head: next slot the producer writes; tail: next slot the worker reads. Each index is
     * written by one side only, so acquire/release on them orders the slot contents. */
    _Atomic uint32_t head;
    _Atomic uint32_t tail;
    _Atomic bool stop;
    _Atomic uint64_t dropped;
    _Atomic uint64_t publish_errors;
};

static record_t *ring_claim(telemetry_t *tel)
{
    const uint32_t head = atomic_load_explicit(&tel->head, memory_order_relaxed);
    const uint32_t tail = atomic_load_explicit(&tel->tail, memory_order_acquire);
    if (head - tail >= RING_SLOTS) {
        atomic_fetch_add_explicit(&tel->dropped, 1u, memory_order_relaxed);
        return NULL;
    }
    return &tel->slots[head % RING_SLOTS];
}

static void ring_commit(telemetry_t *tel)
{
    const uint32_t head = atomic_load_explicit(&tel->head, memory_order_relaxed);
    atomic_store_explicit(&tel->head, head + 1u, memory_order_release);
}

static void publish(telemetry_t *tel, record_t *rec)
{
    int rc;
    if (rec->kind == RECORD_CYCLE) {
        rc = latctl_lcm_cycle_t_publish(tel->lcm, TELEMETRY_CHANNEL_CYCLE, &rec->cycle);
    } else {
        rec->traj.reason = rec->reason;
        rc = latctl_lcm_traj_event_t_publish(tel->lcm, TELEMETRY_CHANNEL_TRAJ, &rec->traj);
    }
    if (rc != 0) {
        atomic_fetch_add_explicit(&tel->publish_errors, 1u, memory_order_relaxed);
    }
}

static void *worker_main(void *arg)
{
    telemetry_t *const tel = arg;
    /* Process signals (latctld's SIGINT/SIGTERM/SIGHUP go to its signalfd) must never be taken
     * by this thread, whose default action would end the process without the final frame. */
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, NULL);
    /* Poll every 2 ms: the worker needs no wake-up from the cycle, so the producer side stays
     * free of system calls. */
    const struct timespec idle = {.tv_sec = 0, .tv_nsec = 2000000};
    for (;;) {
        const uint32_t tail = atomic_load_explicit(&tel->tail, memory_order_relaxed);
        const uint32_t head = atomic_load_explicit(&tel->head, memory_order_acquire);
        if (tail == head) {
            if (atomic_load_explicit(&tel->stop, memory_order_acquire)) {
                return NULL;
            }
            nanosleep(&idle, NULL);
            continue;
        }
        publish(tel, &tel->slots[tail % RING_SLOTS]);
        atomic_store_explicit(&tel->tail, tail + 1u, memory_order_release);
    }
}

telemetry_t *telemetry_open(const char *url, char *err, size_t err_len)
{
    telemetry_t *tel = calloc(1, sizeof *tel);
    if (tel == NULL) {
        (void)snprintf(err, err_len, "telemetry: out of memory");
        return NULL;
    }
    tel->lcm = lcm_create(url);
    if (tel->lcm == NULL) {
        (void)snprintf(err, err_len, "telemetry: LCM could not open provider '%s'", url);
        free(tel);
        return NULL;
    }
    const int rc = pthread_create(&tel->worker, NULL, worker_main, tel);
    if (rc != 0) {
        (void)snprintf(err, err_len, "telemetry: cannot start the publisher thread: %s",
                       strerror(rc));
        lcm_destroy(tel->lcm);
        free(tel);
        return NULL;
    }
    return tel;
}

bool telemetry_push_cycle(telemetry_t *tel, const latctl_lcm_cycle_t *cycle)
{
    record_t *const rec = ring_claim(tel);
    if (rec == NULL) {
        return false;
    }
    rec->kind = RECORD_CYCLE;
    rec->cycle = *cycle;
    ring_commit(tel);
    return true;
}

bool telemetry_push_traj_event(telemetry_t *tel, int64_t utime, int64_t seq, int32_t count,
                               int8_t kind, const char *reason)
{
    record_t *const rec = ring_claim(tel);
    if (rec == NULL) {
        return false;
    }
    rec->kind = RECORD_TRAJ;
    rec->traj = (latctl_lcm_traj_event_t){.utime = utime, .seq = seq, .count = count, .kind = kind};
    (void)snprintf(rec->reason, sizeof rec->reason, "%s", reason != NULL ? reason : "");
    ring_commit(tel);
    return true;
}

uint64_t telemetry_dropped(const telemetry_t *tel)
{
    return atomic_load_explicit(&tel->dropped, memory_order_relaxed);
}

uint64_t telemetry_publish_errors(const telemetry_t *tel)
{
    return atomic_load_explicit(&tel->publish_errors, memory_order_relaxed);
}

void telemetry_close(telemetry_t *tel)
{
    if (tel == NULL) {
        return;
    }
    atomic_store_explicit(&tel->stop, true, memory_order_release);
    pthread_join(tel->worker, NULL);
    lcm_destroy(tel->lcm);
    free(tel);
}
