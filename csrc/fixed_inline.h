/* Internal Q30 arithmetic shared by the integer kernels (csrc/gsmath.c) and the fixed-point
 * coning stepper (csrc/coning.c); float32 builds only, not installed. Relies on >> of a
 * negative signed integer being an arithmetic shift (see csrc/gsmath.c). */
#ifndef GEOSLEW_FIXED_INLINE_H
#define GEOSLEW_FIXED_INLINE_H

#include "geoslew/gsmath.h"

/** v 2^-30 rounded to nearest (ties up): a Q60 product or sum of products back to Q30. */
static inline int32_t gsx_round30(int64_t v) { return (int32_t)((v + (INT64_C(1) << 29)) >> 30); }

/** a b in Q30, rounded. */
static inline int32_t gsx_mul(int32_t a, int32_t b) { return gsx_round30((int64_t)a * b); }

/** a b + c d in Q30, rounded once. */
static inline int32_t gsx_mul2(int32_t a, int32_t b, int32_t c, int32_t d)
{
    return gsx_round30((int64_t)a * b + (int64_t)c * d);
}

#endif /* GEOSLEW_FIXED_INLINE_H */
