// compile ps_2_0 F(true, 2.0): compile arguments bound to the entry's
// `uniform` parameters, defaults for the ones a pass leaves out.
float4x4 worldViewProj : WORLDVIEWPROJECTION;
float4 baseColor = float4(0.8, 0.6, 0.4, 1.0);

struct VSOut
{
    float4 Position : POSITION0;
    float3 Normal : TEXCOORD0;
};

VSOut ShadeVS(float4 position : POSITION0, float3 normal : NORMAL0,
              uniform float inflate, uniform bool flipNormal)
{
    VSOut output;
    output.Position = mul(position + float4(normal * inflate, 0), worldViewProj);
    output.Normal = flipNormal ? -normal : normal;
    return output;
}

float4 ShadePS(VSOut input, uniform bool lit, uniform float power, uniform int bands = 3) : COLOR0
{
    float3 n = normalize(input.Normal);
    float light = lit ? pow(saturate(n.y), power) : 1.0;
    light = floor(light * bands) / bands;
    return baseColor * light;
}

technique Variants
{
    pass Lit
    {
        VertexShader = compile vs_2_0 ShadeVS(0.0, false);
        PixelShader = compile ps_2_0 ShadePS(true, 2.0);
    }
    pass Unlit
    {
        VertexShader = compile vs_2_0 ShadeVS(0.05, true);
        PixelShader = compile ps_2_0 ShadePS(false, 1.0, 8);
    }
}
