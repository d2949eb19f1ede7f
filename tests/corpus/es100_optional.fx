// GLSL ES 100 is optional per pass.  A float3 times a float4x4 (HLSL truncates
// the matrix) is a non-square product, lowered to mat4 for ES 100; two render
// targets have no ES 100 form, so that pass skips ES 100 with a warning and a
// manifest entry (skipped_dialects).
float4x4 World;

void LitVS(float4 p : POSITION0, float3 n : NORMAL0,
           out float4 oP : POSITION0, out float3 oN : TEXCOORD0)
{
    oP = mul(p, World);
    oN = mul(n, World).xyz;    // float3 x float4x4: a float3x4 product
}

float4 NormalPS(float3 n : TEXCOORD0) : COLOR0 { return float4(n * 0.5 + 0.5, 1.0); }

struct Targets
{
    float4 Color : COLOR0;
    float4 Glow : COLOR1;
};

Targets SplitPS(float3 n : TEXCOORD0)
{
    Targets o;
    o.Color = float4(n, 1.0);
    o.Glow = float4(0.5, 0.5, 0.5, 1.0);
    return o;
}

technique Normals
{
    pass P0 { VertexShader = compile vs_2_0 LitVS(); PixelShader = compile ps_2_0 NormalPS(); }
}

technique Split
{
    pass P0 { VertexShader = compile vs_2_0 LitVS(); PixelShader = compile ps_2_0 SplitPS(); }
}
