/* One tracker for a fleet: its datagrams on udp://HOST:PORT, each line
 * "id,t,x,y[,theta[,phi]]" (the robot's tracker id first, then a pose as
 * swim_pose_feed.h reads it), handed on by id, each robot's lines to a
 * pipe of its own, which its pose feed reads as a stream (SWIM_SOURCE_FD).
 * A thread of its own reads the socket, so that no robot waits for
 * another's poses. A line whose id is no robot's is counted (the first
 * kept, for the warning); a robot whose pipe is full loses the pose (a
 * robot whose loop stalls is stopped by its own tracker timeout). */
#ifndef SWIM_TRACKER_DEMUX_H
#define SWIM_TRACKER_DEMUX_H

#include <stddef.h>

#include "swim_drive_settings.h"
#include "swim_status.h"

#define SWIM_DEMUX_MAX 128
#define SWIM_DEMUX_ID_MAX SWIM_TRACKER_ID_MAX

typedef struct swim_tracker_demux swim_tracker_demux;

/* Listens on the source (udp:// only; a port another program has is
 * refused, SWIM_ERR_INVALID) for n robots of tracker ids ids[0..n); each
 * robot's settings out[k] are `source` made its pipe's (SWIM_SOURCE_FD).
 * SWIM_ERR_IO, SWIM_ERR_NOMEM with why. */
swim_status swim_tracker_demux_open(const swim_tracker_settings *source,
                                    const char (*ids)[SWIM_DEMUX_ID_MAX], int n,
                                    swim_tracker_settings *out, swim_tracker_demux **demux,
                                    char *why, size_t why_size);
/* Stops the thread and closes the socket and every pipe. */
void swim_tracker_demux_close(swim_tracker_demux *d);

typedef struct {
    long lines;             /* lines read */
    long unknown;           /* of no robot's id, or with no id */
    long dropped;           /* a robot's pipe was full */
    long per_robot[SWIM_DEMUX_MAX];
    char first_unknown[96]; /* the first such line */
} swim_demux_stats;
void swim_tracker_demux_stats(swim_tracker_demux *d, swim_demux_stats *out);

#endif
