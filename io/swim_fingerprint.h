/* The two fingerprints of a board program's identity (swim_identity.h):
 * of the robot and servo keys it was made for, and of its table. */
#ifndef SWIM_FINGERPRINT_H
#define SWIM_FINGERPRINT_H

#include <stdint.h>

#include "swim_identity.h"
#include "swim_params.h"
#include "swim_table_data.h"

/* The keys' canonical text (swim_params_write) hashed; 0 when out of memory. */
uint32_t swim_fingerprint_robot(const swim_robot *robot, double amplitude, double max_rate);
/* The values' checksum (swim_table_values_checksum), folded. */
uint32_t swim_fingerprint_table(const swim_table_values *v);

#endif
