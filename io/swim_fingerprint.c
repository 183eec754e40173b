/* Fingerprints of what a board program was made for. */
#include "swim_fingerprint.h"

#include <stdio.h>
#include <stdlib.h>

#include "swim_checked.h"
#include "swim_params_file.h"

static uint32_t fold(uint64_t h)
{
    return (uint32_t)(h ^ (h >> 32));
}

uint32_t swim_fingerprint_robot(const swim_robot *robot, double amplitude, double max_rate)
{
    char *text = NULL;
    size_t size = 0;
    FILE *mem = open_memstream(&text, &size);
    if (!mem)
        return 0;
    swim_params_write(mem, robot, amplitude, max_rate);
    fclose(mem);
    uint32_t id = text ? fold(swim_fnv1a64(text, size)) : 0;
    free(text);
    return id;
}

uint32_t swim_fingerprint_table(const swim_table_values *v)
{
    return fold(swim_table_values_checksum(v));
}
