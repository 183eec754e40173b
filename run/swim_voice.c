/* A run's lines, handed to its command. */
#include "swim_voice.h"

#include <stdarg.h>
#include <stdio.h>

void swim_voice_say(const swim_voice *v, swim_say_kind kind, const char *fmt, ...)
{
    if (!v || !v->say)
        return;
    char text[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    v->say(v->user, kind, text);
}
