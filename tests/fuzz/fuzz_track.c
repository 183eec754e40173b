/* libFuzzer harness: a tracker's DATA.csv (swim fit). A track that loads
 * has increasing finite instants within the gait (or the rest before it)
 * and finite cells, its phi samples counted; an error is one non-empty
 * line. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "swim_track_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    swim_track tr;
    swim_error err = {{0}};
    const double t_end = 20.0;
    if (swim_track_parse("fuzz.csv", (const char *)data, size, t_end, "fuzz.ini", &tr, &err) ==
        SWIM_OK) {
        if (tr.n < 1)
            abort();
        long phis = 0;
        for (long k = 0; k < tr.n; k++) {
            const swim_track_point *p = &tr.point[k];
            if (!(isfinite(p->t) && p->t >= -SWIM_TRACK_REST_MAX &&
                  p->t <= t_end + swim_track_end_slack(t_end)) ||
                (k && !(p->t > tr.point[k - 1].t)) || !isfinite(p->x) || !isfinite(p->y) ||
                !isfinite(p->theta) || !isfinite(p->phi) || p->has_x > 1 || p->has_y > 1 ||
                p->has_theta > 1 || p->has_phi > 1)
                abort();
            phis += p->has_phi;
        }
        if (phis != tr.n_phi)
            abort();
        swim_track_free(&tr);
    } else if (!err.msg[0] || strchr(err.msg, '\n') || tr.point) {
        abort();
    }
    return 0;
}
