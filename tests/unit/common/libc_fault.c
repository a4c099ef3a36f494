/* libc_fault.c — the wrapped libc calls of libc_fault.h. */
#include "libc_fault.h"

#include <errno.h>
#include <pthread.h>
#include <stddef.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* ld's --wrap=SYMBOL sends our objects' SYMBOL calls to __wrap_SYMBOL; __real_SYMBOL is libc's. */
void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
int __real_pthread_create(pthread_t *thread, const pthread_attr_t *attr, void *(*start)(void *),
                          void *arg);
ssize_t __real_read(int fd, void *buf, size_t len);
ssize_t __real_pread(int fd, void *buf, size_t len, off_t offset);
ssize_t __real_pwrite(int fd, const void *buf, size_t len, off_t offset);
int __real_fstat(int fd, struct stat *st);
int __real_close(int fd);

void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
int __wrap_pthread_create(pthread_t *thread, const pthread_attr_t *attr, void *(*start)(void *),
                          void *arg);
ssize_t __wrap_read(int fd, void *buf, size_t len);
ssize_t __wrap_pread(int fd, void *buf, size_t len, off_t offset);
ssize_t __wrap_pwrite(int fd, const void *buf, size_t len, off_t offset);
int __wrap_fstat(int fd, struct stat *st);
int __wrap_close(int fd);

typedef struct {
    bool armed;
    unsigned after; /* calls still let through */
    int error;
} fault_t;

static fault_t faults[LIBC_FAULT_CALLS];

void libc_fault_arm(libc_fault_call_t call, unsigned after, int error)
{
    faults[call] = (fault_t){.armed = true, .after = after, .error = error};
}

bool libc_fault_pending(libc_fault_call_t call) { return faults[call].armed; }

/* True when this call is the armed one (errno is then set to its error). */
static bool take(libc_fault_call_t call)
{
    fault_t *const f = &faults[call];
    if (!f->armed) {
        return false;
    }
    if (f->after > 0u) {
        f->after--;
        return false;
    }
    f->armed = false;
    errno = f->error;
    return true;
}

/* -1 for an errno, 0 for "error 0" (end of file, nothing written). */
static ssize_t io_result(libc_fault_call_t call) { return faults[call].error != 0 ? -1 : 0; }

void *__wrap_malloc(size_t size) { return take(LIBC_FAULT_ALLOC) ? NULL : __real_malloc(size); }

void *__wrap_calloc(size_t n, size_t size)
{
    return take(LIBC_FAULT_ALLOC) ? NULL : __real_calloc(n, size);
}

int __wrap_pthread_create(pthread_t *thread, const pthread_attr_t *attr, void *(*start)(void *),
                          void *arg)
{
    if (take(LIBC_FAULT_PTHREAD_CREATE)) {
        return faults[LIBC_FAULT_PTHREAD_CREATE].error;
    }
    return __real_pthread_create(thread, attr, start, arg);
}

ssize_t __wrap_read(int fd, void *buf, size_t len)
{
    return take(LIBC_FAULT_READ) ? io_result(LIBC_FAULT_READ) : __real_read(fd, buf, len);
}

ssize_t __wrap_pread(int fd, void *buf, size_t len, off_t offset)
{
    return take(LIBC_FAULT_PREAD) ? io_result(LIBC_FAULT_PREAD)
                                  : __real_pread(fd, buf, len, offset);
}

ssize_t __wrap_pwrite(int fd, const void *buf, size_t len, off_t offset)
{
    return take(LIBC_FAULT_PWRITE) ? io_result(LIBC_FAULT_PWRITE)
                                   : __real_pwrite(fd, buf, len, offset);
}

int __wrap_fstat(int fd, struct stat *st) { return take(LIBC_FAULT_FSTAT) ? -1 : __real_fstat(fd, st); }

int __wrap_close(int fd)
{
    if (take(LIBC_FAULT_CLOSE)) {
        const int error = errno;
        (void)__real_close(fd);
        errno = error;
        return -1;
    }
    return __real_close(fd);
}
