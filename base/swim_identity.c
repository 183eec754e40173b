/* Board program identities: their layout. */
#include "swim_identity.h"

#include <inttypes.h>
#include <stdio.h>

uint64_t swim_identity_make(uint32_t robot, uint32_t table)
{
    return (uint64_t)robot << 32 | table;
}

uint32_t swim_identity_robot_part(uint64_t id)
{
    return (uint32_t)(id >> 32);
}

uint32_t swim_identity_table_part(uint64_t id)
{
    return (uint32_t)id;
}

void swim_identity_text(uint64_t id, char *buf, size_t size)
{
    snprintf(buf, size, "robot %08" PRIx32 ", table %08" PRIx32, swim_identity_robot_part(id),
             swim_identity_table_part(id));
}

void swim_identity_to_bytes(uint64_t id, uint8_t out[8])
{
    for (int i = 0; i < 8; i++)
        out[i] = (uint8_t)(id >> (8 * i));
}

uint64_t swim_identity_from_bytes(const uint8_t in[8])
{
    uint64_t id = 0;
    for (int i = 7; i >= 0; i--)
        id = id << 8 | in[i];
    return id;
}
