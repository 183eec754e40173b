/* Reports: a part's figures, in order, for the run's summary. */
#include "swim_report.h"

#include <string.h>

void swim_report_init(swim_report *r)
{
    r->n = 0;
    r->dropped = 0;
}

static void add(swim_report *r, swim_figure_kind kind, const char *name, double v,
                const char *text)
{
    /* room is kept for the ends of the groups already begun */
    int open = 0;
    for (int i = 0; i < r->n; i++)
        open += r->fig[i].kind == SWIM_FIG_BEGIN ? 1 : r->fig[i].kind == SWIM_FIG_END ? -1 : 0;
    int need = kind == SWIM_FIG_BEGIN ? 2 : 1;
    if (kind != SWIM_FIG_END && r->n + need + open > SWIM_REPORT_MAX) {
        r->dropped++;
        return;
    }
    if (kind == SWIM_FIG_END && open == 0)
        return;
    r->fig[r->n++] = (swim_figure){kind, name, v, text};
}

void swim_report_number(swim_report *r, const char *name, double value)
{
    add(r, SWIM_FIG_NUMBER, name, value, NULL);
}

void swim_report_text(swim_report *r, const char *name, const char *text)
{
    add(r, SWIM_FIG_TEXT, name, 0, text ? text : "");
}

void swim_report_begin(swim_report *r, const char *name)
{
    add(r, SWIM_FIG_BEGIN, name, 0, NULL);
}

void swim_report_end(swim_report *r)
{
    add(r, SWIM_FIG_END, NULL, 0, NULL);
}

double swim_report_get(const swim_report *r, const char *name, double otherwise)
{
    int depth = 0;
    for (int i = 0; i < r->n; i++) {
        const swim_figure *f = &r->fig[i];
        if (f->kind == SWIM_FIG_BEGIN)
            depth++;
        else if (f->kind == SWIM_FIG_END)
            depth--;
        else if (depth == 0 && f->kind == SWIM_FIG_NUMBER && strcmp(f->name, name) == 0)
            return f->number;
    }
    return otherwise;
}
