/* A stand-in for an overhead camera's tracker: reads swim simulate's
 * trajectory CSV on standard input and writes a DATA.csv for swim fit
 * (t,x,y[,theta]) with seeded Gaussian noise, optionally dropping samples
 * (irregular instants), blanking cells (missing samples) and wrapping
 * theta to (-pi, pi]. The same seed gives the same file on every machine
 * (splitmix64, Box-Muller).
 *
 *   tracker [--seed N] [--position-sigma M] [--heading-sigma-deg D]
 *           [--drop P] [--missing P] [--no-theta] [--wrap] [--clock-behind S]
 *           < traj.csv > data.csv
 * --clock-behind S stamps each pose S seconds early (a tracker whose clock
 * runs S behind the servo's; negative: ahead); a stamp below 0 is dropped. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_number.h"
#include "swim_rng.h"

typedef struct {
    unsigned long long seed;
    double position_sigma, heading_sigma, drop, missing, clock_behind;
    int theta, wrap;
} options;

static int parse(int argc, char **argv, options *o)
{
    *o = (options){1, 0.002, M_PI / 180, 0, 0, 0, 1, 0};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        double v = 0; /* by the one rule for numbers */
        int has_value = i + 1 < argc && swim_parse_double(argv[i + 1], &v);
        if (strcmp(a, "--no-theta") == 0)
            o->theta = 0;
        else if (strcmp(a, "--wrap") == 0)
            o->wrap = 1;
        else if (has_value && strcmp(a, "--seed") == 0 && v >= 0)
            o->seed = (unsigned long long)v, i++;
        else if (has_value && strcmp(a, "--position-sigma") == 0 && v >= 0)
            o->position_sigma = v, i++;
        else if (has_value && strcmp(a, "--heading-sigma-deg") == 0 && v >= 0)
            o->heading_sigma = v * M_PI / 180, i++;
        else if (has_value && strcmp(a, "--drop") == 0 && v >= 0 && v < 1)
            o->drop = v, i++;
        else if (has_value && strcmp(a, "--missing") == 0 && v >= 0 && v < 1)
            o->missing = v, i++;
        else if (has_value && strcmp(a, "--clock-behind") == 0 && fabs(v) < 10)
            o->clock_behind = v, i++;
        else {
            fprintf(stderr, "tracker: bad argument '%s' (see the comment in scripts/tracker.c)\n",
                    a);
            return 2;
        }
    }
    return 0;
}

/* A cell, or nothing when the tracker lost it. */
static void cell(swim_rng *r, const options *o, double v, const char *sep)
{
    if (swim_rng_uniform(r) < o->missing)
        printf("%s", sep);
    else
        printf("%.6f%s", v, sep);
}

int main(int argc, char **argv)
{
    options o;
    if (parse(argc, argv, &o))
        return 2;
    swim_rng rng;
    swim_rng_seed(&rng, o.seed);
    char line[1024];
    if (!fgets(line, sizeof line, stdin) || strncmp(line, "t,x,y,theta,", 12) != 0) {
        fprintf(stderr, "tracker: standard input is not swim simulate's trajectory CSV\n");
        return 2;
    }
    printf("# tracked: seed %llu, position noise %g m, heading noise %g deg, dropped %g, "
           "missing %g",
           o.seed, o.position_sigma, o.heading_sigma * 180 / M_PI, o.drop, o.missing);
    if (o.clock_behind != 0)
        printf(", clock %g s behind", o.clock_behind);
    putchar('\n');
    printf(o.theta ? "t,x,y,theta\n" : "t,x,y\n");
    while (fgets(line, sizeof line, stdin)) {
        double t, x, y, th;
        if (sscanf(line, "%lf,%lf,%lf,%lf", &t, &x, &y, &th) != 4) {
            fprintf(stderr, "tracker: malformed row: %s", line);
            return 2;
        }
        /* every draw happens for every row, so that --drop changes which
         * rows are written and nothing else */
        double nx = o.position_sigma * swim_rng_gaussian(&rng);
        double ny = o.position_sigma * swim_rng_gaussian(&rng);
        double nh = o.heading_sigma * swim_rng_gaussian(&rng);
        if ((swim_rng_uniform(&rng) < o.drop && t > 0) || t - o.clock_behind < 0)
            continue;
        double h = th + nh;
        if (o.wrap)
            h = h - 2 * M_PI * ceil((h - M_PI) / (2 * M_PI));
        if (o.clock_behind != 0)
            printf("%.10g,", t - o.clock_behind);
        else
            printf("%.*s,", (int)strcspn(line, ","), line); /* the instant as simulate wrote it */
        cell(&rng, &o, x + nx, ",");
        cell(&rng, &o, y + ny, o.theta ? "," : "\n");
        if (o.theta)
            cell(&rng, &o, h, "\n");
    }
    return ferror(stdout) ? 1 : 0;
}
