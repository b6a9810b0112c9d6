/* The FMI functions as flexring-fmu defines them (include/flexring_fmu.h, made by cbindgen
 * from src/fmi2.rs) against the standard's declarations (fmi2Functions.h of fmpy's c-code/):
 * a declaration that differs in any argument or result type is a compile error.
 * scripts/test.sh compiles it with -fsyntax-only. */
#include "fmi2Functions.h"
#include "flexring_fmu.h"
