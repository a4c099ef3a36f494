/* can_socket.c — the SocketCAN raw socket (see can_socket.h). */
#include "can_socket.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/if_arp.h>
#include <linux/net_tstamp.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#define CAN_SOCKET_MAX_FILTERS 16u

static daemon_can_open_status_t fail(daemon_can_socket_t *s, daemon_can_open_status_t st,
                                     char *err, size_t err_len, const char *what)
{
    (void)snprintf(err, err_len, "CAN interface '%s': %s: %s", s->iface, what, strerror(errno));
    if (s->fd >= 0) {
        close(s->fd);
        s->fd = -1;
    }
    return st;
}

static bool set_opt(int fd, int level, int name, const void *val, size_t len)
{
    return setsockopt(fd, level, name, val, (socklen_t)len) == 0;
}

daemon_can_open_status_t can_socket_open(daemon_can_socket_t *s, const char *iface,
                                         const uint32_t *ids, size_t n_ids, char *err,
                                         size_t err_len)
{
    memset(s, 0, sizeof *s);
    s->fd = -1;
    /* for the messages only: a name too long for it is no interface, if_nametoindex refuses it */
    (void)snprintf(s->iface, sizeof s->iface, "%s", iface);
    if (n_ids > CAN_SOCKET_MAX_FILTERS) {
        errno = EINVAL;
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "too many receive filters");
    }
    /* Asked before the socket so that a kernel without CAN still names the missing interface. */
    const unsigned idx = if_nametoindex(iface);
    if (idx == 0) {
        (void)snprintf(err, err_len, "CAN interface '%s' does not exist (%s)", iface,
                       strerror(errno));
        return CAN_OPEN_NO_IFACE;
    }
    s->ifindex = (int)idx;
    s->fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (s->fd < 0) {
        return fail(s, CAN_OPEN_NO_CAN, err, err_len,
                    "this kernel has no SocketCAN raw sockets (modprobe can-raw)");
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    (void)snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface); /* fits: it has an index */
    if (ioctl(s->fd, SIOCGIFHWADDR, &ifr) != 0) {
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "SIOCGIFHWADDR");
    }
    if (ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
        errno = EPROTOTYPE;
        return fail(s, CAN_OPEN_NOT_CAN, err, err_len, "not a CAN interface");
    }
    if (ioctl(s->fd, SIOCGIFFLAGS, &ifr) != 0) {
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "SIOCGIFFLAGS");
    }
    if ((ifr.ifr_flags & IFF_UP) == 0) {
        (void)snprintf(err, err_len,
                       "CAN interface '%s' is down (ip link set %s up type can bitrate 500000)",
                       iface, iface);
        close(s->fd);
        s->fd = -1;
        return CAN_OPEN_DOWN;
    }

    struct can_filter filters[CAN_SOCKET_MAX_FILTERS];
    for (size_t i = 0; i < n_ids; i++) {
        filters[i].can_id = ids[i] & CAN_SFF_MASK;
        filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF |
                                    CAN_ERR_RESTARTED;
    const int on = 1;
    const int ts_flags = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
    if (!set_opt(s->fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, n_ids * sizeof filters[0])) {
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "CAN_RAW_FILTER");
    }
    if (!set_opt(s->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask)) {
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "CAN_RAW_ERR_FILTER");
    }
    if (!set_opt(s->fd, SOL_SOCKET, SO_TIMESTAMPING, &ts_flags, sizeof ts_flags)) {
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "SO_TIMESTAMPING");
    }
    if (!set_opt(s->fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on)) {
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "SO_RXQ_OVFL");
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = s->ifindex;
    if (bind(s->fd, (const struct sockaddr *)&addr, sizeof addr) != 0) {
        return fail(s, CAN_OPEN_SYSTEM, err, err_len, "bind");
    }
    return CAN_OPEN_OK;
}

/** Walk the control messages for the receive time and the drop counter. */
static void read_cmsgs(daemon_can_socket_t *s, struct msghdr *msg, daemon_can_rx_t *out)
{
    for (struct cmsghdr *c = CMSG_FIRSTHDR(msg); c != NULL; c = CMSG_NXTHDR(msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) {
            continue;
        }
        if (c->cmsg_type == SO_TIMESTAMPING) {
            struct timespec ts[3]; /* [0] software, [2] raw hardware */
            memcpy(ts, CMSG_DATA(c), sizeof ts);
            out->rx_realtime_ns = (int64_t)ts[0].tv_sec * 1000000000LL + ts[0].tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
            uint32_t dropped = 0;
            memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
            s->rx_dropped = dropped;
        }
    }
}

daemon_can_rx_kind_t can_socket_recv(daemon_can_socket_t *s, daemon_can_rx_t *out)
{
    union {
        char buf[CMSG_SPACE(3 * sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
        struct cmsghdr align;
    } control;
    struct iovec iov = {.iov_base = &out->frame, .iov_len = sizeof out->frame};
    struct sockaddr_can addr;
    struct msghdr msg = {
        .msg_name = &addr,
        .msg_namelen = sizeof addr,
        .msg_iov = &iov,
        .msg_iovlen = 1,
        .msg_control = control.buf,
        .msg_controllen = sizeof control.buf,
        .msg_flags = 0,
    };
    ssize_t n;
    do {
        n = recvmsg(s->fd, &msg, MSG_DONTWAIT);
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
        return errno == EAGAIN || errno == EWOULDBLOCK ? CAN_RX_NONE : CAN_RX_FAILED;
    }
    if ((size_t)n != CAN_MTU) { /* the frame kind is told by its size: only classic CAN here */
        errno = EPROTO;
        return CAN_RX_FAILED;
    }
    out->rx_realtime_ns = 0;
    read_cmsgs(s, &msg, out);
    return (out->frame.can_id & CAN_ERR_FLAG) != 0 ? CAN_RX_ERROR : CAN_RX_FRAME;
}

bool can_socket_send(daemon_can_socket_t *s, const struct can_frame *frame)
{
    ssize_t n;
    do {
        n = write(s->fd, frame, sizeof *frame);
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
        return false;
    }
    if ((size_t)n != sizeof *frame) {
        errno = EIO;
        return false;
    }
    return true;
}

void can_socket_close(daemon_can_socket_t *s)
{
    if (s->fd >= 0) {
        close(s->fd);
        s->fd = -1;
    }
}

daemon_can_bus_event_t can_error_frame_event(const struct can_frame *frame)
{
    const canid_t cls = frame->can_id & CAN_ERR_MASK;
    const uint8_t ctrl = frame->data[1];
    if ((cls & CAN_ERR_BUSOFF) != 0 || (cls & CAN_ERR_TX_TIMEOUT) != 0) {
        return CAN_BUS_DEGRADED;
    }
    if ((cls & CAN_ERR_CRTL) != 0 &&
        (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
        return CAN_BUS_DEGRADED;
    }
    if ((cls & CAN_ERR_RESTARTED) != 0 ||
        ((cls & CAN_ERR_CRTL) != 0 && (ctrl & CAN_ERR_CRTL_ACTIVE) != 0)) {
        return CAN_BUS_RECOVERED;
    }
    return CAN_BUS_NO_CHANGE;
}
