/* fit.svg: the fit's numbers (estimates, stderr, initial values, bounds,
 * the chi-square, warnings), and for each experiment the measured and
 * fitted paths, the heading against time, and the residuals of position
 * and heading with the tracker's sigma as a band. */
#ifndef SWIM_FIT_PLOT_H
#define SWIM_FIT_PLOT_H

#include <stdio.h>

#include "swim_fit_file.h"

/* model[e]: the fitted model at experiment e's instants. SWIM_ERR_NOMEM
 * when there is no memory for the drawing (f then holds no figure). */
swim_status swim_fit_plot(FILE *f, const swim_fit_config *cfg, const swim_fit_result *r,
                          const swim_sample *const *model, const char *title);

#endif
