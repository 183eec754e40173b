/* libFuzzer harness: map files. The input is taken twice: as it is (the
 * checksum refuses nearly everything) and as the body of a file whose
 * checksum line is made right, so that the parser behind it is fuzzed. An
 * error must be one non-empty line; a map that loads must be usable. */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"
#include "swim_map_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void one(const char *text, size_t size)
{
    swim_map map;
    swim_error err = {{0}};
    if (swim_map_parse("fuzz.csv", text, size, NULL, NULL, &map, &err) == SWIM_OK) {
        double v = swim_map_eval(&map, SWIM_MAP_DTHETA, 3.0, 4.0, NULL, NULL);
        double t = swim_map_transient(&map, SWIM_TR_OFFSET, 3.0, 4.0, 0.2, NULL, NULL, NULL);
        (void)v;
        (void)t;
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
