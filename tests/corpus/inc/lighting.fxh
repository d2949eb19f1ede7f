// Lighting helpers; included from the source root with #include <inc/lighting.fxh>.
#include <inc/common.fxh>

float3 lightDirection = float3(0.0, -1.0, 0.0);
float4 lightColor = float4(1, 1, 1, 1);

float4 Lambert(float3 normal)
{
    return lightColor * saturate(dot(normalize(normal), -lightDirection));
}
