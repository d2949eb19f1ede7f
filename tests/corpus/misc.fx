// Odds and ends of real effects: bool, int and half parameters (stored as
// floats, as D3D9 does; an int parameter indexes an array), a typedef, a
// forward declaration, helper functions with out parameters, attributes on
// statements, semicolons after blocks, a string parameter, and #line.
float4x4 worldViewProj : WORLDVIEWPROJECTION;
bool useTint = true;
int bandCount = 4;
half3 tint = half3(1.0, 0.9, 0.8);
int2 gridSize = int2(8, 8);
float4 palette[4];
string description = "ignored by the compiler";

typedef float4 Colour;

Colour Shade(float3 normal);

void SplitUV(float2 uv, out float u, out float v)
{
    u = uv.x;
    v = uv.y;
}

struct VSOut
{
    float4 Position : POSITION0;
    float3 Normal : TEXCOORD0;
    float2 UV : TEXCOORD1;
};

VSOut MiscVS(float4 position : POSITION0, float3 normal : NORMAL0, float2 uv : TEXCOORD0)
{
    VSOut output = (VSOut)0;
    output.Position = mul(position, worldViewProj);
    output.Normal = normal;
    output.UV = uv * gridSize;
    return output;
};

#line 100
float4 MiscPS(VSOut input) : COLOR0
{
    float u, v;
    SplitUV(frac(input.UV), u, v);
    Colour c = Shade(input.Normal);
    [branch] if (useTint)
    {
        c.rgb *= tint;
    }
    c.rgb = floor(c.rgb * bandCount) / bandCount;
    c.rgb *= palette[bandCount - 1].rgb;
    return c * float4(u, v, 1, 1);
}

Colour Shade(float3 normal)
{
    return Colour(saturate(normal.zzz), 1);
}

technique Misc
{
    pass P0
    {
        VertexShader = compile vs_2_0 MiscVS();
        PixelShader = compile ps_2_0 MiscPS();
    }
}
