/* libFuzzer harness: controller table files. The input is read as a C
 * header and as a CSV, the CSV also with its checksum line made right so
 * that the parser behind it is fuzzed. An error must be one non-empty
 * line; a table that loads must be one the board can use: its shape is a
 * table's and every entry a gait. */
#include <inttypes.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"
#include "swim_table_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static swim_table_values table;

static void one(const char *name, const char *text, size_t size)
{
    swim_error err = {{0}};
    if (swim_table_parse(name, text, size, NULL, NULL, &table, &err) == SWIM_OK) {
        if (!swim_table_shape_ok(table.n, table.m))
            abort();
        for (int k = 0; k < table.n * table.m; k++) {
            int q15 = table.type == SWIM_TABLE_Q15;
            double w1 = q15 ? swim_table_omega_of_q15(table.q1[k]) : table.f1[k];
            double w2 = q15 ? swim_table_omega_of_q15(table.q2[k]) : table.f2[k];
            if (!(w1 > 0 && w2 > 0 && isfinite(w1) && isfinite(w2)))
                abort();
        }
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
    buf[size] = '\0';
    one("fuzz.h", buf, size);
    one("fuzz.csv", buf, size);
    int n = snprintf(buf + size, 64, "# checksum fnv1a64 = %016" PRIx64 "\n",
                     swim_fnv1a64(buf, size));
    one("fuzz.csv", buf, size + (size_t)n);
    free(buf);
    return 0;
}
