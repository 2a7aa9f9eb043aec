/* geoslew flight image (issue 10, flash budget): the flight module gs_fsw and only what it
 * links, as a spacecraft would fly it. The on-board software around it (sensor and actuator
 * drivers, the command handler) is represented by one RAM exchange block, gs_flight_io, that
 * the surrounding code fills between control cycles; gs_target_wait stands for the wait on
 * the control-cycle timer. Built by tools/target/image.mk (flight.elf, flight.map) with the
 * same core flags, optimisation and -Wl,--gc-sections as the PIL image; its flash is what
 * tests/test_flight_image.py asserts from the linker map. Not used by the PIL harness. */
#include "geoslew/fsw.h"

/** Exchange block of the flight image: what the surrounding software hands to the module. */
typedef struct {
    uint32_t request;          /**< 1: (re)initialise with cfg, 2: reset, 3: command, else step */
    int32_t status;            /**< gs_status_t of the last call */
    gs_fsw_cfg_t cfg;          /**< configuration (request 1) */
    gs_fsw_cmd_t cmd;          /**< manoeuvre command (request 3) */
    gs_fsw_in_t in;            /**< sensor inputs of the control step */
    gs_fsw_out_t out;          /**< torque command and telemetry of the control step */
} gs_flight_io_t;

__attribute__((used)) gs_flight_io_t gs_flight_io;
static gs_fsw_t g_fsw;

void gs_target_wait(void);
int main(void);

int main(void)
{
    for (;;) {
        gs_target_wait();
        switch (gs_flight_io.request) {
        case 1u: gs_flight_io.status = (int32_t)gs_fsw_init(&g_fsw, &gs_flight_io.cfg); break;
        case 2u: gs_flight_io.status = (int32_t)gs_fsw_reset(&g_fsw); break;
        case 3u: gs_flight_io.status = (int32_t)gs_fsw_command(&g_fsw, &gs_flight_io.cmd); break;
        default: gs_flight_io.status = (int32_t)gs_fsw_step(&g_fsw, &gs_flight_io.in, &gs_flight_io.out); break;
        }
    }
}
