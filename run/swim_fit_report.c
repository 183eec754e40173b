/* robot.ini and fit.json of swim fit. */
#include "swim_fit_report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_json.h"
#include "swim_version.h"

static int free_index(const swim_fit_config *cfg, const swim_key *k)
{
    for (int j = 0; j < cfg->set.n_free; j++)
        if (cfg->set.key[j] == k)
            return j;
    return -1;
}

/* A fitted key's comment line: its error, and whether it can be trusted. */
static void fitted_comment(FILE *f, const swim_fit_result *r, int j)
{
    const char *doubt = r->misfit ? "; NOT TRUSTED: the model does not explain the data" : "";
    if (isfinite(r->stderr_[j]))
        fprintf(f, "; fitted: standard error %.3g, scaled by the misfit (start %.10g)%s\n",
                r->stderr_[j], r->initial[j], doubt);
    else
        fprintf(f, "; fitted: standard error not determined (see fit.json warnings; start "
                   "%.10g)%s\n", r->initial[j], doubt);
}

void swim_fit_write_robot(FILE *f, const swim_fit_config *cfg, const swim_fit_result *r)
{
    const swim_fit_settings *set = &cfg->set;
    if (r->misfit)
        fprintf(f, "; NOT TRUSTED: the model does not explain the data (reduced chi-square "
                   "%.3g, p = %.2g): see fit.json's warnings before using this robot\n",
                r->chi2_reduced, r->p_value);
    fprintf(f, "; The robot fitted by swim fit %s from %s (details: fit.json).\n"
               "; Every key is here, so no preset is needed: paste this section into a\n"
               "; scenario, or give the fitted keys as overrides:\n;  ",
            swim_version(), cfg->path);
    for (int j = 0; j < set->n_free; j++)
        if (set->key[j] && !swim_fit_is_extra(set, j))
            fprintf(f, " -s robot.%s=%.10g", set->key[j]->key, r->value[j]);
        else if (set->key[j] && strcmp(set->key[j]->key, "max_rate") == 0)
            fprintf(f, " -s servo.max_rate=%.10g", r->value[j]);
    fputc('\n', f);
    for (int j = 0; j < set->n_free; j++)
        if (!set->key[j]) /* the tracker's, not the robot's */
            fprintf(f, "; the tracker's clock: %s = %.6g s +- %.3g (the pose stamped t was taken "
                       "at gait time t + %s)\n",
                    set->offset_name[j], r->value[j], r->stderr_[j], set->offset_name[j]);
        else if (swim_fit_is_extra(set, j) && strcmp(set->key[j]->key, "max_rate") != 0)
            fprintf(f, "; the experiments': %s = %.6g %s +- %.3g (not the robot's)\n",
                    set->key[j]->key, r->value[j], set->key[j]->unit, r->stderr_[j]);
    fputs("[robot]\n", f);
    for (size_t i = 0; i < swim_robot_keys.count; i++) {
        const swim_key *k = &swim_robot_keys.key[i];
        int j = free_index(cfg, k);
        if (j >= 0)
            fitted_comment(f, r, j);
        fprintf(f, "%s = %.10g\n", k->key, swim_key_get(k, &r->robot));
    }
    for (int j = 0; j < set->n_free; j++)
        if (swim_fit_is_extra(set, j) && strcmp(set->key[j]->key, "max_rate") == 0) {
            fputs("[servo]\n", f);
            fitted_comment(f, r, j);
            fprintf(f, "max_rate = %.10g\n", r->value[j]);
        }
}

static cJSON *rms_object(double position_m, double heading_deg)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    cJSON_AddNumberToObject(o, "position_m", position_m);
    if (isfinite(heading_deg))
        cJSON_AddNumberToObject(o, "heading_deg", heading_deg);
    else
        cJSON_AddNullToObject(o, "heading_deg");
    return o;
}

static void add_parameters(cJSON *o, const swim_fit_config *cfg, const swim_fit_result *r)
{
    cJSON *params = cJSON_AddObjectToObject(o, "parameters");
    for (int j = 0; params && j < cfg->set.n_free; j++) {
        cJSON *p = cJSON_AddObjectToObject(params, swim_fit_name(&cfg->set, j));
        if (!p)
            return;
        static const char *const held[] = {"estimated", "at_bound", "unseen"};
        cJSON_AddStringToObject(p, "status", held[r->held[j]]);
        cJSON_AddNumberToObject(p, "value", r->value[j]);
        if (isfinite(r->stderr_[j]))
            cJSON_AddNumberToObject(p, "stderr", r->stderr_[j]);
        else
            cJSON_AddNullToObject(p, "stderr");
        if (isfinite(r->stderr_unscaled[j]))
            cJSON_AddNumberToObject(p, "stderr_unscaled", r->stderr_unscaled[j]);
        else
            cJSON_AddNullToObject(p, "stderr_unscaled");
        cJSON_AddNumberToObject(p, "initial", r->initial[j]);
        double b[2] = {cfg->set.lo[j], cfg->set.hi[j]};
        cJSON_AddItemToObject(p, "bound", cJSON_CreateDoubleArray(b, 2));
    }
    cJSON *corr = cJSON_AddObjectToObject(o, "correlation");
    for (int i = 0; corr && i < cfg->set.n_free; i++) {
        cJSON *row = cJSON_AddObjectToObject(corr, swim_fit_name(&cfg->set, i));
        for (int j = 0; row && j < cfg->set.n_free; j++) {
            double c = r->correlation[i][j];
            if (isfinite(c))
                cJSON_AddNumberToObject(row, swim_fit_name(&cfg->set, j), c);
            else
                cJSON_AddNullToObject(row, swim_fit_name(&cfg->set, j));
        }
    }
}

static void add_number_or_null(cJSON *o, const char *name, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, name, v);
    else
        cJSON_AddNullToObject(o, name);
}

/* One experiment's channel: its values, its share of the chi-square and
 * the residuals' lag-1 autocorrelation. */
static void add_channel(cJSON *x, const char *name, const swim_fit_channel *c)
{
    cJSON *o = cJSON_AddObjectToObject(x, name);
    if (!o)
        return;
    cJSON_AddNumberToObject(o, "values", (double)c->n);
    cJSON_AddNumberToObject(o, "chi2", c->chi2);
    add_number_or_null(o, "lag1_autocorrelation", c->lag1);
}

static void add_residuals(cJSON *o, const swim_fit_config *cfg, const swim_fit_result *r)
{
    cJSON *rms = rms_object(r->rms_position_m, r->rms_heading_deg);
    if (!rms)
        return;
    cJSON_AddItemToObject(o, "residual_rms", rms);
    cJSON *per = cJSON_AddArrayToObject(rms, "experiments");
    for (int e = 0; per && e < cfg->n_exp; e++) {
        cJSON *x = rms_object(r->exp_rms_position_m[e], r->exp_rms_heading_deg[e]);
        if (!x)
            return;
        cJSON_AddStringToObject(x, "scenario", cfg->scenario[e]);
        cJSON_AddStringToObject(x, "data", cfg->data[e]);
        cJSON_AddNumberToObject(x, "samples", (double)cfg->exp[e].track.n);
        add_channel(x, "position", &r->exp_position[e]);
        add_channel(x, "heading", &r->exp_heading[e]);
        cJSON_AddItemToArray(per, x);
    }
}

swim_status swim_fit_write_json(FILE *f, const char *path, const swim_fit_config *cfg,
                                const swim_fit_result *r, double time_s, swim_error *err)
{
    cJSON *o = cJSON_CreateObject();
    if (!o) {
        swim_error_set(err, path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    cJSON_AddStringToObject(o, "version", swim_version());
    cJSON_AddStringToObject(o, "fit", cfg->path);
    add_parameters(o, cfg, r);
    add_residuals(o, cfg, r);
    cJSON_AddNumberToObject(o, "chi2", r->chi2);
    add_number_or_null(o, "chi2_reduced", r->chi2_reduced);
    cJSON_AddNumberToObject(o, "degrees_of_freedom", (double)r->dof);
    add_number_or_null(o, "p_value", r->p_value);
    cJSON_AddBoolToObject(o, "misfit", r->misfit);
    cJSON_AddNumberToObject(o, "inexact_cycles", (double)r->n_inexact);
    cJSON_AddNumberToObject(o, "observations", (double)r->n_obs);
    cJSON_AddNumberToObject(o, "singular_value_ratio", r->singular_ratio);
    cJSON_AddNumberToObject(o, "evaluations", (double)r->evaluations);
    cJSON_AddNumberToObject(o, "simulations", (double)r->simulations);
    cJSON_AddNumberToObject(o, "failed_simulations", (double)r->failed_simulations);
    cJSON_AddNumberToObject(o, "iterations", r->iterations);
    cJSON_AddNumberToObject(o, "starts", cfg->set.starts);
    cJSON_AddNumberToObject(o, "best_start", r->best_start);
    cJSON_AddBoolToObject(o, "converged", r->converged);
    cJSON_AddNumberToObject(o, "time_s", time_s);
    cJSON *w = cJSON_AddArrayToObject(o, "warnings");
    for (int i = 0; w && i < r->n_warnings; i++)
        cJSON_AddItemToArray(w, cJSON_CreateString(r->warning[i]));
    return swim_json_emit(f, o, path, err);
}
