// Part of the include_cycle case.
#include "cycle_b.fxh"
