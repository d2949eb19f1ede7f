// Included relative to inc/common.fxh, which includes it.
#ifndef TRANSFORMS_FXH
#define TRANSFORMS_FXH

float4x4 world : WORLD;
float4x4 viewProjection : VIEWPROJECTION;

float4 ToClip(float4 position)
{
    return mul(mul(position, world), viewProjection);
}

#endif
