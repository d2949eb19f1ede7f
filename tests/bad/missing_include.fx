// The included file does not exist.
#include "does_not_exist.fxh"

technique T { pass P { } }
