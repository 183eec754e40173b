/* libFuzzer harness: campaign shards. The input is read as it is and with
 * its checksum line made right, so that the header and row checks behind
 * it are fuzzed. An error must be one non-empty line; a shard that loads
 * holds only rows a campaign writes, and writing it again and reading it
 * back gives the same rows. */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_campaign_file.h"
#include "swim_checked.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void one(const char *text, size_t size)
{
    swim_campaign_id id, id2;
    swim_campaign_row *rows = NULL, *again = NULL;
    long n = 0, cap = 0, n2 = 0, cap2 = 0;
    swim_error err = {{0}};
    if (swim_campaign_file_parse("fuzz.csv", text, size, &id, &rows, &n, &cap, &err) == SWIM_OK) {
        for (long i = 0; i < n; i++)
            if (rows[i].waypoints_reached > rows[i].waypoints_total || rows[i].variant >= id.variants ||
                (rows[i].completed != (rows[i].stop == SWIM_STOP_COMPLETED)))
                abort();
        char *out = NULL;
        size_t osize = 0;
        FILE *f = open_memstream(&out, &osize);
        if (f) {
            swim_campaign_file_write(f, &id, rows, n);
            fclose(f);
            if (swim_campaign_file_parse("again.csv", out, osize, &id2, &again, &n2, &cap2, &err) !=
                    SWIM_OK ||
                n2 != n || id2.variants != id.variants || strcmp(id2.config, id.config) != 0)
                abort();
            for (long i = 0; i < n; i++)
                if (again[i].variant != rows[i].variant || again[i].kind != rows[i].kind ||
                    again[i].stop != rows[i].stop)
                    abort();
        }
        free(out);
    } else if (err.msg[0] == '\0' || strchr(err.msg, '\n')) {
        abort();
    }
    free(rows);
    free(again);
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
