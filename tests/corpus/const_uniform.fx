// An uninitialised `const` global is a parameter the application sets (fxc),
// so it must stay in the uniform block; an initialised one is a constant.
float4x4 worldViewProj : WORLDVIEWPROJECTION;
const float4 highlight;              // uninitialised: a uniform
const float exposure;                // uninitialised: a uniform
const float half_ = 0.5;             // initialised: folded into the code
uniform const float3 shadowTint;     // spelled with both qualifiers

float4 ConstVS(float4 position : POSITION0) : POSITION0
{
    return mul(position, worldViewProj);
}

float4 ConstPS() : COLOR0
{
    return float4(highlight.rgb * exposure * half_ + shadowTint, highlight.a);
}

technique Const
{
    pass P0
    {
        VertexShader = compile vs_2_0 ConstVS();
        PixelShader = compile ps_2_0 ConstPS();
    }
}
