/* The benchmark's problem: the full model's right-hand side and our driver on it. */
#include "ode_problem.h"

#include <math.h>
#include <string.h>

#include "swim_sim.h"

void bench_problem_init(bench_problem *p)
{
    swim_robot r;
    swim_robot_preset("paper", &r);
    swim_coeffs c;
    swim_coeffs_from_robot(&r, &c);
    memset(p, 0, sizeof *p);
    swim_rhs_ctx_dimensional(&p->rhs, &c, 0, 0);
}

swim_lobe bench_lobe(int half, double t0)
{
    return swim_lobe_make(t0, BENCH_W1, BENCH_W2, half, M_PI / 4);
}

void bench_enter_lobe(bench_problem *p, const swim_lobe *l, double t, const double *y)
{
    p->rhs.lobe = *l;
    double phi, phi_dot;
    swim_lobe_eval(l, t, &phi, &phi_dot);
    double td = y[SWIM_S_H] - p->rhs.inertia_ratio * phi_dot;
    p->rhs.mode = td != 0 ? (td > 0 ? 1.0 : -1.0) : (phi_dot > 0 ? -1.0 : 1.0);
}

double bench_switch(const bench_problem *p, double t, const double *y)
{
    return p->rhs.mode * swim_theta_dot(&p->rhs, t, y);
}

int bench_rhs(double t, const double *y, double *f, void *user)
{
    bench_problem *p = user;
    p->rhs_evals++;
    return swim_rhs(t, y, f, &p->rhs);
}

double bench_error(const double *y, const double *ref)
{
    const double scale[6] = {0.1, 0.1, 1, 1, 0.05, 0.05};
    double e = 0;
    for (int i = 0; i < 6; i++)
        e = fmax(e, fabs(y[i] - ref[i]) / scale[i]);
    return e;
}

/* Ours: the project's driver, as swim simulate runs it, with either
 * integrator. */
int bench_ours(const swim_ode_type *method, double rtol, double *y, bench_problem *p)
{
    swim_robot r;
    swim_robot_preset("paper", &r);
    swim_sim_settings s;
    swim_sim_settings_default(&s);
    s.integrator = method;
    s.rtol = rtol;
    s.atol = rtol * 1e-2;
    s.sample_dt = 0;
    swim_sim sim;
    swim_pose o = {0, 0, 0};
    int rc = swim_sim_init(&sim, &r, M_PI / 4, &s, o) == SWIM_OK ? 0 : -1;
    for (int c = 0; c < BENCH_CYCLES && rc == 0; c++)
        if (swim_sim_cycle(&sim, BENCH_W1, BENCH_W2, NULL, NULL) != SWIM_OK)
            rc = -1;
    swim_sim_free(&sim);
    if (rc)
        return rc;
    swim_sim_state_si(&sim, y);
    p->rhs_evals = sim.counts.ode.rhs_evals;
    p->steps = sim.counts.ode.steps;
    p->events = sim.counts.events;
    return 0;
}
