/* SUNDIALS CVODE on the benchmark problem: Adams (fixed-point iteration)
 * or BDF (Newton, dense direct solver, difference-quotient Jacobian), the
 * flap switch by CVODE's own root-finding, and a restart (CVodeReInit) at
 * every gait breakpoint and every switch. */
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "ode_problem.h"

static int f_cv(realtype t, N_Vector y, N_Vector f, void *p)
{
    return bench_rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(f), p);
}

static int g_cv(realtype t, N_Vector y, realtype *g, void *p)
{
    g[0] = bench_switch(p, t, N_VGetArrayPointer(y));
    return 0;
}

int bench_cvode(int bdf, double rtol, double *y_out, bench_problem *p)
{
    SUNContext ctx;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return -1;
    N_Vector y = N_VNew_Serial(BENCH_N, ctx);
    N_VConst(0.0, y);
    void *mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    SUNNonlinearSolver NLS = NULL;
    int rc = CVodeInit(mem, f_cv, 0.0, y);
    rc |= CVodeSStolerances(mem, rtol, rtol * 1e-2);
    rc |= CVodeSetUserData(mem, p);
    rc |= CVodeSetMaxNumSteps(mem, 10000000);
    rc |= CVodeRootInit(mem, 1, g_cv);
    if (bdf) {
        A = SUNDenseMatrix(BENCH_N, BENCH_N, ctx);
        LS = SUNLinSol_Dense(y, A, ctx);
        rc |= CVodeSetLinearSolver(mem, LS, A);
    } else {
        NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
        rc |= CVodeSetNonlinearSolver(mem, NLS);
    }
    double t = 0, t0c = 0;
    long steps_done = 0;
    for (int c = 0; c < BENCH_CYCLES && rc == 0; c++) {
        for (int half = 0; half < 2 && rc == 0; half++) {
            swim_lobe l = bench_lobe(half, t0c);
            bench_enter_lobe(p, &l, t, N_VGetArrayPointer(y));
            long ns;
            CVodeGetNumSteps(mem, &ns);
            steps_done += ns;
            rc |= CVodeReInit(mem, t, y);
            rc |= CVodeSetStopTime(mem, l.t_end);
            while (rc == 0 && t < l.t_end) {
                int r = CVode(mem, l.t_end, y, &t, CV_NORMAL);
                if (r == CV_ROOT_RETURN) {
                    p->rhs.mode = -p->rhs.mode;
                    p->events++;
                    CVodeGetNumSteps(mem, &ns);
                    steps_done += ns;
                    rc |= CVodeReInit(mem, t, y);
                    rc |= CVodeSetStopTime(mem, l.t_end);
                } else if (r < 0) {
                    rc = -1;
                }
            }
            t = l.t_end;
            if (half == 1)
                t0c = l.t_end;
        }
        N_VGetArrayPointer(y)[SWIM_S_QTHETA] = 0;
    }
    long ns = 0;
    CVodeGetNumSteps(mem, &ns);
    p->steps = steps_done + ns;
    memcpy(y_out, N_VGetArrayPointer(y), sizeof(double) * BENCH_N);
    CVodeFree(&mem);
    if (LS)
        SUNLinSolFree(LS);
    if (A)
        SUNMatDestroy(A);
    if (NLS)
        SUNNonlinSolFree(NLS);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
    return rc;
}
