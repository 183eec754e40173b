/* What a run says as it goes, for the command that runs it to print: the
 * run composes each line, the command gives it its prefix and its stream
 * (cli/ holds the messages' form, run/ their content). */
#ifndef SWIM_VOICE_H
#define SWIM_VOICE_H

#include "swim_map.h"

typedef enum {
    SWIM_SAY_NOTE,      /* on the way: "identifying the map ...", a note on the outputs */
    SWIM_SAY_WARNING,   /* a plant's or a scenario's warning */
    SWIM_SAY_CYCLE,     /* a live drive's line a cycle */
    SWIM_SAY_DONE       /* the one line at the end of a run */
} swim_say_kind;

typedef struct {
    void (*say)(void *user, swim_say_kind kind, const char *text); /* NULL: silent */
    swim_map_progress progress;         /* a map's identification (NULL: none) */
    void *user;
} swim_voice;

/* One line through the voice (v or its say may be NULL). */
void swim_voice_say(const swim_voice *v, swim_say_kind kind, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif
