/* libFuzzer harness: map files. The input is taken twice: as it is (the
 * checksum refuses nearly everything) and as the body of a file whose
 * checksum line is made right, so that the parser behind it is fuzzed. An
 * error must be one non-empty line; a map that loads must be usable. */
#include <inttypes.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"
#include "swim_map_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A map that loads is usable: its interpolant is exact at the nodes and
 * the transient table at its h0 nodes, as the rows say. */
static void check_usable(const swim_map *m)
{
    int n = m->n;
    for (int k = 0; k < n * n; k += 1 + n * n / 16) {
        const swim_steady_cycle *p = &m->point[k];
        double v = swim_map_eval(m, SWIM_MAP_DTHETA, p->omega1, p->omega2, NULL, NULL);
        if (!(fabs(v - p->dtheta) <= 1e-9 * (1 + fabs(p->dtheta))))
            abort();
        double h0 = swim_map_h0_node(m, 1);
        double t = swim_map_transient(m, SWIM_TR_OFFSET, p->omega1, p->omega2, h0, NULL, NULL, NULL);
        double want = swim_map_transient_at(m, k / n, k % n, 1)[SWIM_TR_OFFSET];
        if (!(fabs(t - want) <= 1e-9 * (1 + fabs(want))))
            abort();
    }
}

static void one(const char *text, size_t size)
{
    swim_map map;
    swim_error err = {{0}};
    if (swim_map_parse("fuzz.csv", text, size, NULL, NULL, &map, &err) == SWIM_OK) {
        check_usable(&map);
        swim_map_free(&map);
    } else if (err.msg[0] == '\0' || strchr(err.msg, '\n')) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 64);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    one(buf, size);
    int n = snprintf(buf + size, 64, "# checksum fnv1a64 = %016" PRIx64 "\n",
                     swim_fnv1a64(buf, size));
    one(buf, size + (size_t)n);
    free(buf);
    return 0;
}
