/* The trajectory CSV rows. */
#include "swim_csv.h"

#include <math.h>

void swim_csv_trajectory_header(FILE *f)
{
    fputs("t,x,y,theta,theta_dot,phi,phi_dot,vx,vy,open_flap\n", f);
}

void swim_csv_trajectory_row(FILE *f, const swim_sample *s)
{
    /* 10 significant digits: the integrator's tolerances go to 1e-10. */
    fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n",
            s->t, s->x, s->y, s->theta, s->theta_dot, s->phi, s->phi_dot,
            s->vx, s->vy, s->open_flap);
}

void swim_csv_tracked_row(FILE *f, const swim_sample *s)
{
    fprintf(f, "%.10g,%.10g,%.10g,", s->t, s->x, s->y);
    if (isfinite(s->theta))
        fprintf(f, "%.10g", s->theta);
    fputs(",,,,,,,\n", f);
}
