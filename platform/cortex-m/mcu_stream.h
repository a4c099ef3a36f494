/*
 * mcu_stream.h — the frame stream the MCU replay reads, and the frames it writes back.
 *
 * Input (written on the host by latctl-mcu-stream from a recorded candump log, its trajectory
 * CSV and the vehicle file latctld ran with), little-endian, no padding:
 *   mcu_stream_header_t
 *   vehicle_bytes of vehicle-file text, then zero bytes up to a multiple of 4
 *   n_points × lat_traj_point_t (float32 x, y, θ, κ in the local frame: exactly the points
 *            latctld read from shm, converted by the same code as latctl-replay's)
 *   n_frames × mcu_stream_frame_t: the input frames from the first sample latctld heard
 * Output: per closed sample (POSE_HEADING) the cycle's STEERING_CMD, LATCTL_STATUS and
 * LATCTL_ENGAGE_STATUS as mcu_stream_frame_t, then the shutdown STEERING_CMD.
 */
#ifndef MCU_STREAM_H
#define MCU_STREAM_H

#include <stdint.h>

#define MCU_STREAM_MAGIC 0x53434D4Cu /* "LMCS" read as little-endian bytes */
#define MCU_STREAM_VERSION 1u

typedef struct {
    uint32_t magic;
    uint32_t version;
    int64_t cycle_ns;        /**< latctld's period (its --rate), the frame-mode clock step */
    int64_t hold_ns;         /**< its --engage-hold-ms in ns */
    uint32_t vehicle_bytes;  /**< vehicle-file text length */
    uint32_t n_points;       /**< trajectory points, ≥ 2 */
    int32_t origin_x_mm;     /**< the local frame's origin on the map */
    int32_t origin_y_mm;
    uint32_t n_frames;
    uint32_t reserved;       /**< 0 */
} mcu_stream_header_t;

typedef struct {
    uint32_t id;
    uint8_t len;
    uint8_t pad[3];          /**< 0 */
    uint8_t data[8];
} mcu_stream_frame_t;

_Static_assert(sizeof(mcu_stream_header_t) == 48, "stream header layout");
_Static_assert(sizeof(mcu_stream_frame_t) == 16, "stream frame layout");

#endif /* MCU_STREAM_H */
