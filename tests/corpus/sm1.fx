// Shader Model 1 profiles: vs_1_1 with ps_1_1 and ps_1_4.
float4x4 worldViewProj : WORLDVIEWPROJECTION;
float4 materialColor = float4(1, 1, 1, 1);
texture baseTexture;
sampler baseSampler = sampler_state
{
    Texture = <baseTexture>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Linear;
};

struct VSOut
{
    float4 Position : POSITION;
    float4 Diffuse : COLOR0;
    float2 UV : TEXCOORD0;
};

VSOut LegacyVS(float4 position : POSITION, float4 diffuse : COLOR0, float2 uv : TEXCOORD0)
{
    VSOut output;
    output.Position = mul(position, worldViewProj);
    output.Diffuse = diffuse * materialColor;
    output.UV = uv;
    return output;
}

float4 Legacy11PS(float4 diffuse : COLOR0, float2 uv : TEXCOORD0) : COLOR
{
    return tex2D(baseSampler, uv) * diffuse;
}

float4 Legacy14PS(VSOut input) : COLOR
{
    float4 t = tex2D(baseSampler, input.UV);
    return lerp(input.Diffuse, t, t.a);
}

technique SM11
{
    pass P0
    {
        VertexShader = compile vs_1_1 LegacyVS();
        PixelShader = compile ps_1_1 Legacy11PS();
    }
}

technique SM14
{
    pass P0
    {
        VertexShader = compile vs_1_1 LegacyVS();
        PixelShader = compile ps_1_4 Legacy14PS();
    }
}
