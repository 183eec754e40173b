/* libFuzzer harness: scenario text through inih and the scenario checks.
 * Beyond not crashing, an error must be one non-empty line. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "swim_scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    static swim_scenario sc;
    swim_ini ini;
    swim_error err = {{0}};
    swim_ini_init(&ini);
    swim_status st = swim_ini_read_string(&ini, "fuzz.ini", text, &err);
    if (st == SWIM_OK)
        st = swim_scenario_from_ini(&ini, &sc, &err);
    if (st != SWIM_OK && (err.msg[0] == '\0' || strchr(err.msg, '\n')))
        abort();
    swim_ini_free(&ini);
    free(text);
    return 0;
}
