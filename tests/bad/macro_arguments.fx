#define MIX(a, b, t) lerp(a, b, t)
float4 tint = MIX(1, 2);
