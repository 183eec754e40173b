/* A campaign's variant written out as a scenario: the campaign's scenario
 * text with what the variant draws put in its place, so that swim run
 * swims it as the campaign did (swim campaign --variant I -o FILE). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_campaign.h"
#include "swim_number.h"

/* What the variant sets, so the scenario's own lines for it go. */
static const struct {
    const char *section, *key; /* key NULL: the whole section */
} replaced[] = {
    {"waypoints", "wp"},          {"plant", "lift_coeff"},
    {"plant", "drag_coeff"},      {"plant", "inertia_total"},
    {"plant", "flap_open_time"},  {"disturbance", "current_x"},
    {"disturbance", "current_y"}, {"disturbance", "current_change"},
    {"disturbance", "current_gradient"}, {"disturbance", "current_turbulence"},
    {"disturbance", "heading_noise_deg"}, {"disturbance", "heading_bias_deg"},
    {"disturbance", "seed"},      {"run", "max_time"},
    {"run", "hold_cycles"},       {"controller", "max_time_ms"},
    {"gait", NULL}, /* a campaign swims no gait schedule */
};

static void trim(char *s)
{
    size_t n = strlen(s);
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
        s[--n] = '\0';
    size_t k = strspn(s, " \t");
    memmove(s, s + k, strlen(s + k) + 1);
}

static int is_replaced(const char *section, const char *key, const char *const *overrides,
                       int n_overrides)
{
    for (size_t i = 0; i < sizeof replaced / sizeof replaced[0]; i++)
        if (strcmp(replaced[i].section, section) == 0 &&
            (!replaced[i].key || (key && strcmp(replaced[i].key, key) == 0)))
            return 1;
    /* a -s override of the campaign replaces the file's line too */
    for (int i = 0; key && i < n_overrides; i++) {
        const char *dot = strchr(overrides[i], '.'), *eq = strchr(overrides[i], '=');
        if (dot && eq && eq > dot && (size_t)(dot - overrides[i]) == strlen(section) &&
            strncmp(overrides[i], section, strlen(section)) == 0 &&
            (size_t)(eq - dot - 1) == strlen(key) && strncmp(dot + 1, key, strlen(key)) == 0)
            return 1;
    }
    return 0;
}

/* The file's lines, without those the variant or an override replaces. */
static void kept_lines(FILE *f, const char *text, const char *const *overrides, int n_overrides)
{
    char section[128] = "", line[1024];
    for (const char *p = text; *p;) {
        size_t n = strcspn(p, "\n");
        snprintf(line, sizeof line, "%.*s", (int)(n < sizeof line ? n : sizeof line - 1), p);
        p += n + (p[n] == '\n');
        char probe[1024];
        snprintf(probe, sizeof probe, "%s", line);
        trim(probe);
        if (probe[0] == '[') {
            char *close = strchr(probe, ']');
            snprintf(section, sizeof section, "%.*s", close ? (int)(close - probe - 1) : 0,
                     probe + 1);
            if (!is_replaced(section, NULL, NULL, 0))
                fprintf(f, "%s\n", line);
            continue;
        }
        char *eq = strchr(probe, '=');
        if (eq && probe[0] != ';' && probe[0] != '#') {
            *eq = '\0';
            trim(probe);
            if (is_replaced(section, probe, overrides, n_overrides))
                continue;
        } else if (is_replaced(section, NULL, NULL, 0)) {
            continue; /* a comment inside a section that goes */
        }
        fprintf(f, "%s\n", line);
    }
}

/* key = the n values, each in its shortest form that reads back the same. */
static void put(FILE *f, const char *key, const double *v, int n)
{
    char buf[32];
    fprintf(f, "%s =", key);
    for (int i = 0; i < n; i++)
        fprintf(f, " %s", swim_format_double(v[i], buf, sizeof buf));
    fputc('\n', f);
}

void swim_variant_write_scenario(FILE *f, const char *scenario_text, const char *const *overrides,
                                 int n_overrides, const swim_scenario *sc, const swim_variant *v,
                                 double nominal, const char *origin)
{
    fprintf(f, "; %s\n; written by swim campaign --variant %d: the campaign's scenario with the\n"
               "; variant's course, plant, water and sensor below; swim run swims it as the\n"
               "; campaign did with each kind (-s controller.kind=mpc, pid or open)\n",
            origin, v->index);
    kept_lines(f, scenario_text, overrides, n_overrides);
    fputs("\n; ---- the campaign's overrides ----\n", f);
    for (int i = 0; i < n_overrides; i++) {
        const char *dot = strchr(overrides[i], '.'), *eq = strchr(overrides[i], '=');
        if (!dot || !eq || eq < dot)
            continue;
        char section[128], key[128];
        snprintf(section, sizeof section, "%.*s", (int)(dot - overrides[i]), overrides[i]);
        snprintf(key, sizeof key, "%.*s", (int)(eq - dot - 1), dot + 1);
        if (is_replaced(section, key, NULL, 0))
            continue; /* the variant's value wins, as in the campaign */
        fprintf(f, "[%s]\n%s = %s\n", section, key, eq + 1);
    }
    fputs("\n; ---- the variant ----\n[waypoints]\n", f);
    for (int i = 0; i < v->n_wp; i++)
        put(f, "wp", (double[]){v->wp[i].x, v->wp[i].y}, 2);
    fputs("[plant]\n", f);
    put(f, "lift_coeff", (double[]){sc->plant.lift_coeff * v->lift_scale}, 1);
    put(f, "drag_coeff", (double[]){sc->plant.drag_coeff * v->drag_scale}, 1);
    put(f, "inertia_total", (double[]){sc->plant.inertia_total * v->inertia_scale}, 1);
    put(f, "flap_open_time", (double[]){v->flap_open_time}, 1);
    fputs("[disturbance]\n", f);
    put(f, "current_x", (double[]){v->current_x}, 1);
    put(f, "current_y", (double[]){v->current_y}, 1);
    put(f, "heading_noise_deg", (double[]){v->heading_noise * 180 / M_PI}, 1);
    fprintf(f, "heading_bias_deg = 0\nseed = %lu\n", v->seed);
    const swim_water *w = &v->water;
    for (int i = 0; i < w->n_changes; i++)
        put(f, "current_change", (double[]){w->change[i].t, w->change[i].vx, w->change[i].vy}, 3);
    if (w->gradient[0] != 0 || w->gradient[1] != 0 || w->gradient[2] != 0 || w->gradient[3] != 0)
        put(f, "current_gradient", w->gradient, 4);
    if (w->gust_sigma > 0)
        put(f, "current_turbulence", (double[]){w->gust_sigma, w->gust_tau}, 2);
    fputs("[run]\n", f);
    put(f, "max_time", (double[]){3 * nominal + 60}, 1);
    fputs("hold_cycles = 0\n[controller]\nmax_time_ms = 0\n", f);
}
