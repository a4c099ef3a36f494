/*
 * traj_shm_seqlock.h — (internal to platform/linux/shm) atomic access to traj_shm_header_t.seq.
 *
 * The layout in traj_shm.h is a plain struct shared between processes, so `seq` is not
 * declared _Atomic; these helpers access it through a lock-free 64-bit atomic of the same size
 * and alignment (checked below), which is what makes cross-process use sound: a lock-free
 * atomic works on any mapping of the same memory. Pairing (C11 fences, as in Boehm's seqlock):
 *   writer: seq = odd (relaxed); release fence; write data; seq = odd + 1 (release)
 *   reader: s1 = seq (acquire); copy data; acquire fence; s2 = seq (relaxed); ok if s1 == s2, even
 */
#ifndef TRAJ_SHM_SEQLOCK_H
#define TRAJ_SHM_SEQLOCK_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "traj_shm.h"

_Static_assert(ATOMIC_LLONG_LOCK_FREE == 2, "the shm seqlock needs a lock-free 64-bit atomic");
_Static_assert(sizeof(atomic_uint_least64_t) == sizeof(uint64_t), "atomic seq has the plain size");
_Static_assert(offsetof(traj_shm_header_t, seq) % _Alignof(atomic_uint_least64_t) == 0,
               "seq is aligned for an atomic");

static inline atomic_uint_least64_t *traj_shm_seq_atomic(const traj_shm_header_t *header)
{
    /* Read-only mappings are only ever loaded through this pointer, never stored. */
    return (atomic_uint_least64_t *)(uintptr_t)&header->seq;
}

static inline uint64_t traj_shm_seq_load(const traj_shm_header_t *header, memory_order order)
{
    return (uint64_t)atomic_load_explicit(traj_shm_seq_atomic(header), order);
}

/**
 * Writer: make seq odd (an update is under way) and return that odd value. seq only grows: an
 * odd value left by a writer that died mid-update is stepped over, never reused.
 */
static inline uint64_t traj_shm_write_begin(traj_shm_header_t *header)
{
    const uint64_t s = traj_shm_seq_load(header, memory_order_relaxed);
    const uint64_t busy = (s & 1u) == 0u ? s + 1u : s + 2u;
    atomic_store_explicit(traj_shm_seq_atomic(header), busy, memory_order_relaxed);
    atomic_thread_fence(memory_order_release);
    return busy;
}

/** Writer: publish the update begun with `busy` (seq = busy + 1, even; release). */
static inline void traj_shm_write_end(traj_shm_header_t *header, uint64_t busy)
{
    atomic_store_explicit(traj_shm_seq_atomic(header), busy + 1u, memory_order_release);
}

#endif /* TRAJ_SHM_SEQLOCK_H */
