/* What a board program was made for, in 64 bits: the high 32 are the robot
 * and servo keys (their canonical text, as every file header gives them,
 * hashed: swim_fingerprint_robot), the low 32 its table (the table's values
 * hashed as its header's checksum is: swim_fingerprint_table). swim export
 * writes it into the table header, the Uno program keeps it in flash (the
 * symbol swim_identity) and says it in its HELLO; the host compares it with
 * the scenario's before the board swims. */
#ifndef SWIM_IDENTITY_H
#define SWIM_IDENTITY_H

#include <stddef.h>
#include <stdint.h>

uint64_t swim_identity_make(uint32_t robot, uint32_t table);
uint32_t swim_identity_robot_part(uint64_t id);
uint32_t swim_identity_table_part(uint64_t id);
/* "robot 1a2b3c4d, table 5e6f7a8b" */
void swim_identity_text(uint64_t id, char *buf, size_t size);
/* The 8 bytes a board keeps, least significant first, and back. */
void swim_identity_to_bytes(uint64_t id, uint8_t out[8]);
uint64_t swim_identity_from_bytes(const uint8_t in[8]);

#endif
