#define A 1
#if A
float4 tint;
#ifdef B
#endif
