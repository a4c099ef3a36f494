/*
 * test_rt.c — SCHED_FIFO and mlockall when permitted (platform/linux/daemon/rt.h): without the
 * privilege neither is set, each refusal is one warning naming what was not done and why, and
 * nothing fails. Run in a child that has given up the privilege (RLIMIT_RTPRIO and
 * RLIMIT_MEMLOCK 0, and CAP_SYS_NICE and CAP_IPC_LOCK dropped from its effective set: root keeps
 * its uid, so a coverage build can still write its counters), so the test process itself never
 * runs SCHED_FIFO nor locks its memory.
 */
#include <setjmp.h>
#include <stdbool.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>
#include <linux/capability.h>
#include <sys/syscall.h>

#include "rt.h"

/** Drop `cap` from this process's effective capabilities. */
static bool drop_capability(unsigned cap)
{
    struct __user_cap_header_struct hdr = {_LINUX_CAPABILITY_VERSION_3, 0};
    struct __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3];
    if (syscall(SYS_capget, &hdr, data) != 0) {
        return false;
    }
    data[cap / 32u].effective &= ~(1u << (cap % 32u));
    return syscall(SYS_capset, &hdr, data) == 0;
}

static void test_without_the_privilege_both_are_warnings(void **state)
{
    (void)state;
    FILE *log = tmpfile();
    assert_non_null(log);
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        const struct rlimit none = {0, 0};
        if (setrlimit(RLIMIT_RTPRIO, &none) != 0 || setrlimit(RLIMIT_MEMLOCK, &none) != 0 ||
            !drop_capability(CAP_SYS_NICE) || !drop_capability(CAP_IPC_LOCK)) {
            exit(10);
        }
        const daemon_rt_status_t st = rt_setup(50, log);
        fflush(log);
        exit((st.fifo ? 1 : 0) | (st.locked ? 2 : 0)); /* exit, not _exit: gcov writes at exit */
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    rewind(log);
    char text[512];
    const size_t n = fread(text, 1, sizeof text - 1, log);
    text[n] = '\0';
    fclose(log);
    static const char fifo_warning[] = "latctld: warning: SCHED_FIFO 50 not set (Operation not "
                                       "permitted): cycle timing is best-effort\n";
#ifdef __SANITIZE_ADDRESS__
    /* ASan's own mlockall does nothing and succeeds: only SCHED_FIFO is refused */
    assert_int_equal(WEXITSTATUS(status), 2);
    assert_string_equal(text, fifo_warning);
#else
    assert_int_equal(WEXITSTATUS(status), 0); /* neither set */
    assert_memory_equal(text, fifo_warning, sizeof fifo_warning - 1);
    assert_string_equal(text + sizeof fifo_warning - 1,
                        "latctld: warning: mlockall failed (Operation not permitted): page faults "
                        "may delay cycles\n");
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_without_the_privilege_both_are_warnings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
