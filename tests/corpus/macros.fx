// Object-like and function-like macros, stringising and pasting, and every
// conditional directive.
#define QUALITY 2
#define USE_DETAIL
#define SCALE 0.5
#define SQUARE(x) ((x) * (x))
#define MIX(a, b, t) lerp((a), (b), (t))
#define GLUE(a, b) a##b
#define PARAM(name, type) type name
#define STR(x) #x

float4x4 worldViewProj : WORLDVIEWPROJECTION;
PARAM(tint, float4) <string Spelled = STR(MIX(a, b));> = float4(1, 1, 1, 1);
float GLUE(detail, Strength) = SCALE;

#if QUALITY > 2
#error quality 3 is not written yet
#elif QUALITY == 2
#define SAMPLES 4
#else
#define SAMPLES 1
#endif

#ifdef USE_DETAIL
static const float detailWeight = 1.0;
#else
static const float detailWeight = 0.0;
#endif

#ifndef UNDEFINED_THING
#define HAS_FALLBACK 1
#endif

#if defined(HAS_FALLBACK) && !defined(UNDEFINED_THING) && (SAMPLES * 2 == 8)
#define BRANCH_OK 1
#else
#define BRANCH_OK 0
#endif

#undef SCALE
#ifdef SCALE
#error SCALE should be undefined
#endif

struct VSOut
{
    float4 Position : POSITION0;
    float2 UV : TEXCOORD0;
};

VSOut MacroVS(float4 position : POSITION0, float2 uv : TEXCOORD0)
{
    VSOut output;
    output.Position = mul(position, worldViewProj);
    output.UV = uv * SAMPLES;
    return output;
}

float4 MacroPS(VSOut input) : COLOR0
{
    float d = SQUARE(input.UV.x + input.UV.y) * detailStrength * detailWeight;
    float4 c = MIX(tint, float4(d, d, d, 1), 0.25);
#if BRANCH_OK
    c.a = 1.0;
#else
    c.a = 0.0;
#endif
    return c;
}

technique GLUE(Mac, ros)
{
    pass P0
    {
        VertexShader = compile vs_2_0 MacroVS();
        PixelShader = compile ps_2_0 MacroPS();
    }
}
