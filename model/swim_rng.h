/* A small deterministic generator (splitmix64): the same seed gives the
 * same numbers on every machine, which reproducible runs need. */
#ifndef SWIM_RNG_H
#define SWIM_RNG_H

#include <math.h>
#include <stdint.h>

typedef struct {
    uint64_t s;
} swim_rng;

static inline void swim_rng_seed(swim_rng *r, uint64_t seed)
{
    r->s = seed;
}

static inline uint64_t swim_rng_next(swim_rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static inline double swim_rng_uniform(swim_rng *r)
{
    return (double)(swim_rng_next(r) >> 11) * 0x1.0p-53;
}

/* Standard normal (Box-Muller, one of the pair). */
static inline double swim_rng_gaussian(swim_rng *r)
{
    double u1 = swim_rng_uniform(r), u2 = swim_rng_uniform(r);
    return sqrt(-2 * log(1 - u1)) * cos(2 * M_PI * u2);
}

#endif
