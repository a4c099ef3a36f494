/* lat_angle.c — wrapping angles to (−π, π]. */
#include "lat_angle.h"

#include <math.h>

/* 2π split into the float nearest it and the remainder (Cody–Waite), so subtracting whole
 * turns does not add the 1.7e-7 rad error of the float constant once per turn. */
#define TWO_PI_HI 6.28318548202514648f
#define TWO_PI_LO (-1.74845553146951715e-7f)

float lat_angle_wrap(float angle_rad)
{
    if (angle_rad > -LAT_PI_F && angle_rad <= LAT_PI_F) {
        return angle_rad;
    }
    if (!isfinite(angle_rad)) {
        return NAN;
    }
    const float turns = roundf(angle_rad / LAT_TWO_PI_F);
    float r = (angle_rad - turns * TWO_PI_HI) - turns * TWO_PI_LO;
    if (r <= -LAT_PI_F) {
        r += LAT_TWO_PI_F;
    } else if (r > LAT_PI_F) {
        r -= LAT_TWO_PI_F;
    }
    return r;
}
