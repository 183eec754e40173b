/* What a part of a run (a controller kind, a plant) says of itself in the
 * run's summary: named numbers, texts and groups of them, in order. The
 * part fills a report; io writes it (summary.json), so a part needs to know
 * nothing of files and the summary nothing of the parts. */
#ifndef SWIM_REPORT_H
#define SWIM_REPORT_H

#define SWIM_REPORT_MAX 96

typedef enum { SWIM_FIG_NUMBER = 0, SWIM_FIG_TEXT, SWIM_FIG_BEGIN, SWIM_FIG_END } swim_figure_kind;

/* Names and texts are borrowed: they must outlive the report's writing. */
typedef struct {
    swim_figure_kind kind;
    const char *name;
    double number;
    const char *text;
} swim_figure;

typedef struct {
    swim_figure fig[SWIM_REPORT_MAX];
    int n;
    int dropped;            /* figures that found the report full */
} swim_report;

void swim_report_init(swim_report *r);
void swim_report_number(swim_report *r, const char *name, double value);
void swim_report_text(swim_report *r, const char *name, const char *text);
/* A group of the figures up to its end (a JSON object). */
void swim_report_begin(swim_report *r, const char *name);
void swim_report_end(swim_report *r);
/* The number called name at the top level, or the default. */
double swim_report_get(const swim_report *r, const char *name, double otherwise);

#endif
