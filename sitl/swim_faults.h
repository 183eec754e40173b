/* Failure injection for the board in the loop ([faults]): what a tank
 * does to a robot, at given times of the run, the same on every run. */
#ifndef SWIM_FAULTS_H
#define SWIM_FAULTS_H

#include "swim_keys.h"
#include "swim_section.h"

typedef enum { SWIM_CUT_BOTH = 0, SWIM_CUT_TO_BOARD, SWIM_CUT_TO_HOST } swim_cut;

/* Times in s of the run; a time < 0 is never. */
typedef struct {
    double link_cut_at, link_cut_for;   /* the link cut; for INFINITY: for good */
    swim_cut link_cut;                  /* which way */
    double board_reset_at;              /* the reset pin pulled (the board restarts) */
    double servo_stuck_at;              /* the servo stops where it is, whatever it is told */
    double sensor_stuck_at;             /* the heading sensor reads what it read then */
    double link_burst_at, link_burst_for; /* every byte both ways damaged */
    double link_delay;                  /* s every byte takes each way (a radio's latency) */
    double control_lost_at;             /* the host's GAIT, REF and KEEP lost from then on (its
                                         * HELLO asks and STOPs pass) */
    int acks_lost;                      /* the board's first ACKs lost on the way to the host */
    double servo_max_rate;              /* rad/s: the servo's true rate limit, when it is slower
                                         * than [servo] max_rate says (0: as it says) */
} swim_faults;

/* None. */
void swim_faults_default(swim_faults *f);
/* [faults]: link_cut, board_reset_at, servo_stuck_at, sensor_stuck_at,
 * link_delay, acks_lost, control_lost_at (the
 * keys of two numbers, link_cut_at T [DURATION] and link_burst_at T
 * DURATION, are the scenario reader's). */
extern const swim_key_table swim_faults_keys;
extern const swim_names swim_cuts;
swim_status swim_faults_validate(const swim_faults *f, const char **bad_key, char *why,
                                 size_t why_size);
/* Any fault set at all. */
int swim_faults_any(const swim_faults *f);
/* Is t inside the window that starts at `at` and lasts `span`? */
int swim_faults_during(double t, double at, double span);

/* The board in the loop's link damaged at random ([controller]). */
typedef struct {
    double link_corruption;             /* share of the bytes damaged, each way */
} swim_link_damage;

/* The scenario's parts: [faults] (its keys, link_cut_at, link_burst_at) and
 * [controller] link_corruption. */
extern const swim_section_part swim_faults_part, swim_link_damage_part;

#endif
