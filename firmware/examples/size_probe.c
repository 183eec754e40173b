/* The smallest program that runs the runtime: built with and without
 * WITH_RUNTIME, the difference of the two sizes is what the runtime and the
 * table cost on the board (make firmware prints it). */
#include "swim_fw.h"
#include "swim_table.h"
static const swim_fw_table_q15 table = SWIM_TABLE_INIT;
static swim_fw fw;
volatile int16_t sink, src;
int main(void)
{
#ifdef WITH_RUNTIME
    swim_fw_init(&fw, &table, SWIM_TABLE_AMPLITUDE_Q15, src, 1);
    for (;;)
        sink = swim_fw_tick(&fw, src);
#else
    (void)table;
    (void)fw;
    for (;;)
        sink = src;
#endif
}
