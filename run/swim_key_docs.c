/* The key reference (swim help keys, docs/scenario-keys.md, the man page):
 * every part's keys, section by section, with their defaults read from a
 * scenario of defaults, so that it cannot drift from what the reader
 * reads. */
#include <stdlib.h>
#include <string.h>

#include "swim_scenario_parts.h"

static int already(const swim_key_doc *d, int n, const char *section, const char *key)
{
    for (int i = 0; i < n; i++)
        if (strcmp(d[i].section, section) == 0 && strcmp(d[i].key, key) == 0)
            return 1;
    return 0;
}

/* One part's keys: its custom ones, then its table's. */
static int part_docs(const swim_bound_part *b, const swim_scenario *sc, swim_key_doc *out, int n,
                     int max)
{
    const swim_section_part *p = b->part;
    for (size_t c = 0; c < p->n_custom && n < max; c++)
        if (!already(out, n, p->section, p->custom[c].key))
            swim_section_doc_custom(p->section, &p->custom[c], &out[n++]);
    const void *obj = b->as_robot ? NULL : (const char *)sc + b->offset;
    for (size_t k = 0; p->keys && k < p->keys->count && n < max; k++)
        if (!already(out, n, p->section, p->keys->key[k].key))
            swim_section_doc_key(p->section, &p->keys->key[k], obj, &out[n++]);
    return n;
}

/* The controller kinds' keys of a section, each named with its kind. */
static int kind_docs(const char *section, const swim_scenario *sc, swim_key_doc *out, int n,
                     int max)
{
    for (int t = 0; t < SWIM_CTRL_KINDS; t++) {
        const swim_controller_type *type = swim_controller_types[t];
        for (int p = 0; p < type->n_parts; p++) {
            const swim_section_part *part = type->parts[p].part;
            if (strcmp(part->section, section) != 0)
                continue;
            const char *obj = (const char *)swim_ctrl_settings_of((swim_ctrl_settings *)&sc->ctrl,
                                                                  type) + type->parts[p].offset;
            for (size_t k = 0; k < part->keys->count && n < max; k++)
                if (!already(out, n, section, part->keys->key[k].key)) {
                    swim_section_doc_key(section, &part->keys->key[k], obj, &out[n]);
                    out[n++].kind = type->name;
                }
        }
    }
    return n;
}

int swim_scenario_key_docs(const char *section, swim_key_doc *out, int max)
{
    swim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return -1;
    swim_scenario_defaults(sc, "");
    swim_robot_preset("paper", &sc->robot); /* what [robot] starts from */
    int n = 0;
    for (size_t i = 0; i < swim_scenario_n_sections; i++) {
        const swim_scenario_section *s = &swim_scenario_sections[i];
        if (section && strcmp(section, s->name) != 0)
            continue;
        for (size_t k = 0; k < swim_scenario_n_parts; k++)
            if (strcmp(swim_scenario_parts[k].part->section, s->name) == 0)
                n = part_docs(&swim_scenario_parts[k], sc, out, n, max);
        if (s->kinds)
            n = kind_docs(s->name, sc, out, n, max);
    }
    free(sc);
    return n;
}
