/* pp_stance.c: the stance-foot speed rule (see pp_stance.h). */
#include "pp_stance.h"

#include <math.h>

int32_t pp_stance_foot(const pp_vec3 *feet, const uint8_t *contact, uint32_t count) {
    int32_t best = -1;
    for (uint32_t f = 0; f < count; ++f) {
        bool stance = contact[f] == PP_STANCE_CONTACT_YES;
        if (contact[f] == PP_STANCE_CONTACT_UNKNOWN) {
            stance = true;
            for (uint32_t g = 0; g < count; ++g)
                if (g != f && feet[g].y < feet[f].y) stance = false;
        }
        if (!stance) continue;
        if (best < 0 || feet[f].y < feet[best].y) best = (int32_t)f;
    }
    return best;
}

pp_ground_velocity pp_stance_ground_velocity(pp_vec3 from, pp_vec3 to, double dt) {
    pp_ground_velocity g;
    g.x = -((double)to.x - (double)from.x) / dt;
    g.z = -((double)to.z - (double)from.z) / dt;
    return g;
}

double pp_stance_speed(pp_ground_velocity g) { return sqrt(g.x * g.x + g.z * g.z); }

float pp_stance_speed_along(pp_ground_velocity g, pp_vec3 dir) {
    const double l = sqrt((double)dir.x * (double)dir.x + (double)dir.z * (double)dir.z);
    if (!(l > 1e-4)) return (float)g.z;
    return (float)((g.x * (double)dir.x + g.z * (double)dir.z) / l);
}
