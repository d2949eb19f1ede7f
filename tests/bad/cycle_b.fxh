// Part of the include_cycle case: includes cycle_a.fxh back.
#include "cycle_a.fxh"
