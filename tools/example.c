/* The README's C usage example: sample a natural-motion reference on the recurrence path. */
#include <stdio.h>
#include "geoslew/natural.h"

int main(void)
{
    gs_natural_cfg_t cfg = {0.0109f, 0.05f, {0.01f, -0.004f, 0.006f}, {1.0f, 0.0f, 0.0f, 0.0f}};
    gs_natural_t nm;
    gs_real_t q[4 * 5], w[3 * 5];
    gs_status_t st = gs_natural_init(&nm, &cfg);
    if (st == GS_OK) { st = gs_natural_sample_grid(&nm, 0.0f, 25.0f, 5u, q, w); }
    if (st != GS_OK) { fprintf(stderr, "geoslew: %s\n", gs_status_str(st)); return 1; }
    for (unsigned k = 0u; k < 5u; ++k) {
        printf("t=%5.1f q=[% .6f % .6f % .6f % .6f]\n", (double)(25.0f * (float)k),
               (double)q[4 * k], (double)q[4 * k + 1], (double)q[4 * k + 2], (double)q[4 * k + 3]);
    }
    return 0;
}
