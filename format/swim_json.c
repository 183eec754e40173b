#include "swim_json.h"

#include <stdlib.h>

swim_status swim_json_emit(FILE *f, cJSON *o, const char *path, swim_error *err)
{
    char *text = cJSON_Print(o);
    cJSON_Delete(o);
    if (!text) {
        swim_error_set(err, path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    fputs(text, f);
    fputc('\n', f);
    free(text);
    return SWIM_OK;
}
