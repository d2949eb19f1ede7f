// #include relative to this file and relative to the source root (<...>),
// nested includes, include guards and #pragma once.
#include "inc/common.fxh"
#include <inc/lighting.fxh>
#include "inc/common.fxh"

VSOut LitVS(VSIn input)
{
    VSOut output;
    output.Position = ToClip(input.Position);
    output.UV = input.UV;
    output.Normal = mul(input.Normal, (float3x3)world);
    return output;
}

float4 LitPS(VSOut input) : COLOR0
{
    return Lambert(input.Normal) * float4(input.UV, 1, 1);
}

technique Lit
{
    pass P0
    {
        VertexShader = compile vs_2_0 LitVS();
        PixelShader = compile ps_2_0 LitPS();
    }
}
