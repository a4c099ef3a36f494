/*
 * libc_fault.h — make one libc call of the code under test fail, to run the error paths that a
 * real file, directory or device cannot reach (a read that fails after the open succeeded, a
 * close that reports EIO, an allocation or a thread start that fails).
 *
 * A test program linked with $(LIBC_FAULT_LDFLAGS) (mk/05-unit-tests.mk: ld's --wrap for each
 * call below) has those calls of its own objects routed through libc_fault.c; calls made inside
 * shared libraries (libc's own fopen, liblcm, cmocka) are not wrapped. Every call goes straight
 * to libc until a test arms a failure, which then hits one call only. Not thread-safe: arm it
 * from the thread that makes the call, and only while no other thread of the test makes it.
 */
#ifndef LIBC_FAULT_H
#define LIBC_FAULT_H

#include <stdbool.h>

typedef enum {
    LIBC_FAULT_ALLOC,          /**< malloc or calloc: NULL, errno = error */
    LIBC_FAULT_PTHREAD_CREATE, /**< returns error, starts no thread */
    LIBC_FAULT_READ,           /**< read, pread, pwrite: -1 with errno = error, or with error 0 */
    LIBC_FAULT_PREAD,          /**< they return 0 (end of file, nothing written) */
    LIBC_FAULT_PWRITE,
    LIBC_FAULT_FSTAT,          /**< -1, errno = error */
    LIBC_FAULT_CLOSE,          /**< closes the descriptor (as Linux does on EIO), then -1, errno */
    LIBC_FAULT_CALLS
} libc_fault_call_t;

/** Let `after` more calls of `call` through, then fail the next one as described above. */
void libc_fault_arm(libc_fault_call_t call, unsigned after, int error);

/** True while an armed failure of `call` has not been taken (the test checks its call was hit). */
bool libc_fault_pending(libc_fault_call_t call);

#endif /* LIBC_FAULT_H */
