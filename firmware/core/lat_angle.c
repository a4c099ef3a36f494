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

float lat_angle_wrap(float angle_rad)
{
    if (angle_rad > -LAT_PI_F && angle_rad <= LAT_PI_F) {
        return angle_rad;
    }
    if (!isfinite(angle_rad)) {
        return NAN;
    }
    const float turns = roundf(angle_rad / LAT_TWO_PI_F);
    float r = ((angle_rad - turns * TWO_PI_HI) - turns * TWO_PI_MID) - turns * TWO_PI_LO;
    if (r <= -LAT_PI_F) {
        r += LAT_TWO_PI_F;
    } else if (r > LAT_PI_F) {
        r -= LAT_TWO_PI_F;
    }
    return r;
}
