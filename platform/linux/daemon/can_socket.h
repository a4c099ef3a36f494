/*
 * can_socket.h — one SocketCAN raw socket, the idiomatic way (as candump does it).
 *
 * socket(PF_CAN, SOCK_RAW, CAN_RAW) bound to one interface; CAN_RAW_FILTER passes exactly the
 * given 11-bit IDs (data frames only); CAN_RAW_ERR_FILTER passes the error frames that say the
 * controller went error-passive, bus-off, restarted or timed out a transmit; SO_TIMESTAMPING
 * gives each frame the kernel's software receive time; SO_RXQ_OVFL counts frames the socket
 * queue dropped. The socket is non-blocking: recv and send never wait.
 * Every setsockopt is checked: a refusal is a start-up error.
 */
#ifndef DAEMON_CAN_SOCKET_H
#define DAEMON_CAN_SOCKET_H

#include <linux/can.h>
#include <net/if.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    int fd;                  /**< -1 when closed */
    int ifindex;
    char iface[IFNAMSIZ];
    uint32_t rx_dropped;     /**< kernel queue drops so far (SO_RXQ_OVFL, cumulative) */
} daemon_can_socket_t;

typedef enum {
    CAN_OPEN_OK = 0,
    CAN_OPEN_NO_IFACE,   /**< no network interface of that name */
    CAN_OPEN_NO_CAN,     /**< the kernel has no PF_CAN / CAN_RAW */
    CAN_OPEN_NOT_CAN,    /**< the interface is not a CAN interface */
    CAN_OPEN_DOWN,       /**< the interface is not up */
    CAN_OPEN_SYSTEM,     /**< socket option, bind or ioctl refused */
} daemon_can_open_status_t;

/**
 * Open and bind a socket on `iface` passing only data frames with the `n_ids` standard IDs in
 * `ids` (n_ids ≤ 16) and the error frames above. On failure writes one line into err naming
 * the interface and the reason (e.g. "CAN interface 'vcan9' does not exist") and returns the
 * status; `s->fd` is then -1.
 */
daemon_can_open_status_t can_socket_open(daemon_can_socket_t *s, const char *iface,
                                         const uint32_t *ids, size_t n_ids, char *err,
                                         size_t err_len);

typedef enum {
    CAN_RX_NONE = 0,  /**< nothing queued (EAGAIN) */
    CAN_RX_FRAME,     /**< a data frame */
    CAN_RX_ERROR,     /**< an error frame (CAN_ERR_FLAG set; class bits in can_id) */
    CAN_RX_FAILED,    /**< recvmsg failed or returned a short frame; errno tells */
} daemon_can_rx_kind_t;

typedef struct {
    struct can_frame frame;
    int64_t rx_realtime_ns; /**< kernel receive time, CLOCK_REALTIME; 0 if none was given */
} daemon_can_rx_t;

/** Read one frame without waiting (EINTR retried). Updates s->rx_dropped. */
daemon_can_rx_kind_t can_socket_recv(daemon_can_socket_t *s, daemon_can_rx_t *out);

/** Send one classic frame without waiting. False (errno set) when the kernel refused it. */
bool can_socket_send(daemon_can_socket_t *s, const struct can_frame *frame);

/** Close (idempotent). */
void can_socket_close(daemon_can_socket_t *s);

typedef enum {
    CAN_BUS_NO_CHANGE = 0,
    CAN_BUS_DEGRADED,  /**< error-passive, bus-off or a transmit timeout */
    CAN_BUS_RECOVERED, /**< controller restarted or back to error-active */
} daemon_can_bus_event_t;

/** What an error frame says about the bus. Pure. */
daemon_can_bus_event_t can_error_frame_event(const struct can_frame *frame);

#endif /* DAEMON_CAN_SOCKET_H */
