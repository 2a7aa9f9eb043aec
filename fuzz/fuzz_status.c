/* types.h / status.c: gs_status_str on any integer: a constant NUL-terminated string,
 * never NULL, the same pointer on every call, and a specific text for every documented
 * status (GS_OK, the negative errors) while any other value reads "unknown status". */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    const char *unknown = gs_status_str((gs_status_t)-100000);
    FZ_CHECK(unknown != 0, "NULL for an unknown status");
    do {
        const int32_t v = fz_i32(&f);
        const char *s = gs_status_str((gs_status_t)v);
        FZ_CHECK(s != 0, "NULL string for %d", (int)v);
        FZ_CHECK(memchr(s, 0, 256) != 0, "string of %d not terminated within 256 bytes", (int)v);
        FZ_CHECK(s == gs_status_str((gs_status_t)v), "string of %d not constant", (int)v);
        if (v <= 0 && v >= -14) {
            FZ_CHECK(strcmp(s, unknown) != 0, "documented status %d has no text", (int)v);
        }
        if (v == 0) { FZ_CHECK(strcmp(s, "ok") == 0, "GS_OK text '%s'", s); }
        if (v < -64 || v > 64) { FZ_CHECK(strcmp(s, unknown) == 0, "status %d named '%s'", (int)v, s); }
    } while (fz_more(&f));
    return 0;
}
