#if defined(USE_FOG
float4 fogColor;
#endif
