#include "fmi3Functions.h"
#include "flexring_fmu3.h"
