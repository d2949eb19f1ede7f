// Shader arrays selected by a parameter (FNA/XNA stock effects): one variant per
// value of the selector, named <pass>_<Selector><value>; and compile arguments
// bound to uniform parameters, sampler and vector arguments included.
float4x4 WorldViewProj;
float4 Tint = float4(1, 1, 1, 1);
sampler DiffuseSampler : register(s0);
sampler DetailSampler : register(s1);

float4 PlainVS(float4 p : POSITION0) : POSITION0 { return mul(p, WorldViewProj); }

void TexturedVS(float4 p : POSITION0, float2 uv : TEXCOORD0,
                out float4 oP : POSITION0, out float2 oUV : TEXCOORD0)
{
    oP = mul(p, WorldViewProj);
    oUV = uv;
}

float4 FlatPS(uniform bool tinted) : COLOR0
{
    return tinted ? Tint : float4(1, 1, 1, 1);
}

float4 TexturedPS(float2 uv : TEXCOORD0, uniform sampler2D s, uniform float2 scale) : COLOR0
{
    return tex2D(s, uv * scale) * Tint;
}

VertexShader VSArray[2] =
{
    compile vs_2_0 PlainVS(),
    compile vs_2_0 TexturedVS(),
};

PixelShader PSArray[4] =
{
    compile ps_2_0 FlatPS(false),
    compile ps_2_0 FlatPS(true),
    compile ps_2_0 TexturedPS(DiffuseSampler, float2(1, 1)),
    compile ps_2_0 TexturedPS(DetailSampler, float2(4, 4)),
};

int VSIndices[4] = { 0, 0, 1, 1 };
int PSIndices[4] = { 0, 1, 2, 3 };
int ShaderIndex = 0;

PixelShader Single = compile ps_2_0 FlatPS(true);

Technique Stock
{
    Pass
    {
        VertexShader = (VSArray[VSIndices[ShaderIndex]]);
        PixelShader = (PSArray[PSIndices[ShaderIndex]]);
    }
}

Technique Named
{
    Pass P0
    {
        VertexShader = (VSArray[0]);
        PixelShader = (Single);
    }
}
