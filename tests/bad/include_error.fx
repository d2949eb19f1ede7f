// A syntax error inside an included file names the included file.
#include "broken.fxh"
