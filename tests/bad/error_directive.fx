#define QUALITY 3
#if QUALITY > 2
#error QUALITY 3 needs Shader Model 3
#endif
