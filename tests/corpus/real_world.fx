// Constructs real effects use, each once: constant buffers in an SM2/SM3 effect
// (MonoGame accepts them), the comma operator in an initialiser, POSITION1 inputs,
// NORMAL / TANGENT / BINORMAL / COLOR1 as interpolators, VPOS and VFACE,
// dynamic indexing inside vector parameters (GLSL 120 flattens the block),
// determinant (not in GLSL 120), a sampler named after a GLSL keyword, and an
// undefined function-like macro in #if.
cbuffer PerFrame : register(b0)
{
    float4x4 WorldViewProj;
    float3 Gains;
};

float2 Center = (0.5, 0.5);     // the comma operator: 0.5, splatted (a warning)
float Channel = 1;

sampler smooth : register(s0);  // "smooth" is a GLSL keyword

#if foo(1)                      // not a macro: 0, with a warning
#error unreachable
#endif

struct MorphIn
{
    float4 Position : POSITION0;
    float4 Target : POSITION1;
    float3 Normal : NORMAL0;
    float4 Tangent : TANGENT0;
};

struct MorphOut
{
    float4 Position : POSITION0;
    float3 Normal : NORMAL0;
    float4 Tangent : TANGENT0;
    float3 Binormal : BINORMAL0;
    float4 Tint : COLOR1;
};

MorphOut MorphVS(MorphIn input)
{
    MorphOut o;
    float4 p = lerp(input.Position, input.Target, Center.x);
    o.Position = mul(p, WorldViewProj);
    o.Normal = input.Normal;
    o.Tangent = input.Tangent;
    o.Binormal = cross(input.Normal, input.Tangent.xyz);
    o.Tint = float4(Gains, determinant((float3x3)WorldViewProj));
    return o;
}

float4 MorphPS(float3 n : NORMAL0, float4 t : TANGENT0, float3 b : BINORMAL0,
               float4 tint : COLOR1, float2 pixel : VPOS, float face : VFACE) : COLOR0
{
    int i = (int)Channel;
    float g = Gains[i];             // a dynamic subscript inside a float3 parameter
    float4 c = tex2D(smooth, pixel / 64.0) * g;
    return c + float4(n + t.xyz + b, tint.a) * (face > 0 ? 1.0 : 0.5);
}

technique Morph
{
    pass P0
    {
        VertexShader = compile vs_3_0 MorphVS();
        PixelShader = compile ps_3_0 MorphPS();
    }
}
