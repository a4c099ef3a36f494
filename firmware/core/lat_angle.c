/* lat_angle.c — wrapping angles to (−π, π]. */
#include "lat_angle.h"

#include <math.h>

/* 2π in three parts (Cody–Waite): HI and MID have 12 significant bits, so turns·HI and
 * turns·MID are exact for |turns| < 4096, and a − turns·HI is exact (Sterbenz); only the
 * small MID and LO terms round. One float constant for 2π would add its 1.7e-7 rad error per
 * turn and round the product. */
#define TWO_PI_HI 6.283203125f
#define TWO_PI_MID (-1.7814338207244873e-05f)
#define TWO_PI_LO (-3.4822065231310262e-09f)
/* 4096 turns: up to here turns·HI and turns·MID are exact */
#define WRAP_EXACT_RAD 25735.0f

float lat_angle_wrap(float angle_rad)
{
    if (angle_rad > -LAT_PI_F && angle_rad <= LAT_PI_F) {
        return angle_rad;
    }
    if (!isfinite(angle_rad)) {
        return NAN;
    }
    /* beyond 4096 turns the split products are no longer exact and, for a huge angle, the
     * difference below is not even small: fmodf (exact in every C library) first brings the
     * angle within one turn of float32 2π, about |angle|·2^-25 rad off the exact reduction */
    const float a = fabsf(angle_rad) < WRAP_EXACT_RAD ? angle_rad
                                                      : fmodf(angle_rad, LAT_TWO_PI_F);
    const float turns = roundf(a / LAT_TWO_PI_F);
    float r = ((a - turns * TWO_PI_HI) - turns * TWO_PI_MID) - turns * TWO_PI_LO;
    if (r <= -LAT_PI_F) {
        r += LAT_TWO_PI_F;
    } else if (r > LAT_PI_F) {
        r -= LAT_TWO_PI_F;
    } else {
        /* within (−π, π] already */
    }
    return r;
}
