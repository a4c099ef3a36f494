/*
 * test_can_socket.c — the SocketCAN socket's host-testable parts (platform/linux/daemon/
 * can_socket.h): what each error frame says about the bus (class and controller bits from
 * <linux/can/error.h>), the open errors a machine without CAN can show (a filter list too long,
 * no such interface, an interface that is no CAN one or a kernel without PF_CAN), and recv/send
 * on a stand-in descriptor: a Unix SOCK_SEQPACKET pair keeps datagram boundaries as a CAN_RAW
 * socket does, so a frame's kind is told by its size here too. The bound CAN_RAW socket itself
 * (filters, timestamps, drop counter) runs in the VM (tests/python/test_latctld_cli.py).
 */
#include <errno.h>
#include <linux/can/error.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmocka.h>

#include "can_socket.h"

static struct can_frame error_frame(canid_t cls, uint8_t ctrl)
{
    struct can_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = CAN_ERR_FLAG | cls;
    f.len = CAN_ERR_DLC;
    f.data[1] = ctrl;
    return f;
}

static void test_error_frames_degrade_or_recover_the_bus(void **state)
{
    (void)state;
    assert_int_equal(can_error_frame_event(&(struct can_frame){0}), CAN_BUS_NO_CHANGE);
    struct can_frame f = error_frame(CAN_ERR_BUSOFF, 0);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_DEGRADED);
    f = error_frame(CAN_ERR_TX_TIMEOUT, 0);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_DEGRADED);
    f = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_DEGRADED);
    f = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_DEGRADED);
    f = error_frame(CAN_ERR_RESTARTED, 0);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_RECOVERED);
    f = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_RECOVERED);
    /* passive wins over a restart in the same frame: still not healthy */
    f = error_frame(CAN_ERR_CRTL | CAN_ERR_RESTARTED, CAN_ERR_CRTL_TX_PASSIVE);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_DEGRADED);
    /* warnings only, or controller bits without the CRTL class: nothing changes */
    f = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_NO_CHANGE);
    f = error_frame(CAN_ERR_LOSTARB, CAN_ERR_CRTL_ACTIVE | CAN_ERR_CRTL_RX_PASSIVE);
    assert_int_equal(can_error_frame_event(&f), CAN_BUS_NO_CHANGE);
}

static const uint32_t IDS[] = {0x100, 0x101, 0x102, 0x103, 0x104, 0x105};

static void test_too_many_filters_is_refused_before_anything_opens(void **state)
{
    (void)state;
    uint32_t ids[17] = {0};
    daemon_can_socket_t s;
    char err[160];
    assert_int_equal(can_socket_open(&s, "lo", ids, 17, err, sizeof err), CAN_OPEN_SYSTEM);
    assert_string_equal(err, "CAN interface 'lo': too many receive filters: Invalid argument");
    assert_int_equal(s.fd, -1);
}

static void test_a_missing_interface_is_named(void **state)
{
    (void)state;
    daemon_can_socket_t s;
    char err[160];
    assert_int_equal(can_socket_open(&s, "latctl-none9", IDS, 6, err, sizeof err),
                     CAN_OPEN_NO_IFACE);
    assert_string_equal(err, "CAN interface 'latctl-none9' does not exist (No such device)");
    assert_int_equal(s.fd, -1);
}

static void test_loopback_is_no_can_interface(void **state)
{
    (void)state;
    daemon_can_socket_t s;
    char err[160];
    const daemon_can_open_status_t st = can_socket_open(&s, "lo", IDS, 6, err, sizeof err);
    /* which of the two depends on the kernel: with PF_CAN, lo is simply no CAN interface */
    const int probe = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (probe < 0) {
        assert_int_equal(st, CAN_OPEN_NO_CAN);
        assert_string_equal(err, "CAN interface 'lo': this kernel has no SocketCAN raw sockets "
                                 "(modprobe can-raw): Address family not supported by protocol");
    } else {
        close(probe);
        assert_int_equal(st, CAN_OPEN_NOT_CAN);
        assert_string_equal(err, "CAN interface 'lo': not a CAN interface: Protocol wrong type "
                                 "for socket");
    }
    assert_int_equal(s.fd, -1);
    can_socket_close(&s); /* closed already: nothing happens */
    assert_int_equal(s.fd, -1);
}

typedef struct {
    daemon_can_socket_t s;
    int peer;
} pair_t;

static int pair_setup(void **state)
{
    static pair_t p;
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, sv) != 0) {
        return -1;
    }
    memset(&p, 0, sizeof p);
    p.s.fd = sv[0];
    p.peer = sv[1];
    *state = &p;
    return 0;
}

static int pair_teardown(void **state)
{
    pair_t *p = *state;
    can_socket_close(&p->s);
    if (p->peer >= 0) {
        close(p->peer);
    }
    return 0;
}

static void test_recv_tells_frames_error_frames_and_odd_sizes(void **state)
{
    pair_t *p = *state;
    daemon_can_rx_t rx;
    assert_int_equal(can_socket_recv(&p->s, &rx), CAN_RX_NONE);

    struct can_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = 0x103;
    f.len = 8;
    memcpy(f.data, "\x01\x02\x03\x04\x05\x06\x07\x08", 8);
    assert_int_equal(write(p->peer, &f, sizeof f), (ssize_t)CAN_MTU);
    const struct can_frame e = error_frame(CAN_ERR_BUSOFF, 0);
    assert_int_equal(write(p->peer, &e, sizeof e), (ssize_t)CAN_MTU);
    assert_int_equal(write(p->peer, &f, 8), 8); /* half a frame */

    memset(&rx, 0xff, sizeof rx);
    assert_int_equal(can_socket_recv(&p->s, &rx), CAN_RX_FRAME);
    assert_int_equal(rx.frame.can_id, 0x103);
    assert_int_equal(rx.frame.len, 8);
    assert_memory_equal(rx.frame.data, f.data, 8);
    assert_int_equal(rx.rx_realtime_ns, 0); /* no receive stamp was given */
    assert_int_equal(can_socket_recv(&p->s, &rx), CAN_RX_ERROR);
    assert_int_equal(rx.frame.can_id, CAN_ERR_FLAG | CAN_ERR_BUSOFF);
    errno = 0;
    assert_int_equal(can_socket_recv(&p->s, &rx), CAN_RX_FAILED);
    assert_int_equal(errno, EPROTO);
    assert_int_equal(can_socket_recv(&p->s, &rx), CAN_RX_NONE);
}

static void test_recv_on_a_broken_descriptor_fails_with_its_errno(void **state)
{
    (void)state;
    int fds[2];
    assert_int_equal(pipe(fds), 0); /* readable, but no socket */
    assert_int_equal(write(fds[1], "x", 1), 1);
    daemon_can_socket_t s = {.fd = fds[0]};
    daemon_can_rx_t rx;
    errno = 0;
    assert_int_equal(can_socket_recv(&s, &rx), CAN_RX_FAILED);
    assert_int_equal(errno, ENOTSOCK);
    can_socket_close(&s);
    assert_int_equal(s.fd, -1);
    close(fds[1]);
}

static void test_send_writes_one_whole_frame_or_fails(void **state)
{
    pair_t *p = *state;
    struct can_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = 0x200;
    f.len = 8;
    f.data[7] = 0x5a;
    assert_true(can_socket_send(&p->s, &f));
    struct can_frame got;
    assert_int_equal(read(p->peer, &got, sizeof got), (ssize_t)CAN_MTU);
    assert_memory_equal(&got, &f, sizeof f);
    /* the receiver gone: the kernel refuses (EPIPE; SIGPIPE ignored, as a daemon would see
     * ENOBUFS, with no signal) */
    close(p->peer);
    p->peer = -1;
    void (*old)(int) = signal(SIGPIPE, SIG_IGN);
    errno = 0;
    assert_false(can_socket_send(&p->s, &f));
    assert_int_equal(errno, EPIPE);
    signal(SIGPIPE, old);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_frames_degrade_or_recover_the_bus),
        cmocka_unit_test(test_too_many_filters_is_refused_before_anything_opens),
        cmocka_unit_test(test_a_missing_interface_is_named),
        cmocka_unit_test(test_loopback_is_no_can_interface),
        cmocka_unit_test_setup_teardown(test_recv_tells_frames_error_frames_and_odd_sizes,
                                        pair_setup, pair_teardown),
        cmocka_unit_test(test_recv_on_a_broken_descriptor_fails_with_its_errno),
        cmocka_unit_test_setup_teardown(test_send_writes_one_whole_frame_or_fails, pair_setup,
                                        pair_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
