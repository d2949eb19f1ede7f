// static const arrays and loops over them (a 5-tap blur).
float2 texelSize = float2(1.0 / 256.0, 1.0 / 256.0);
texture source;

sampler2D sourceSampler = sampler_state
{
    Texture = <source>;
    MinFilter = Linear;
    MagFilter = Linear;
    AddressU = Clamp;
    AddressV = Clamp;
};

static const int TAPS = 5;
static const float weights[5] = { 0.0625, 0.25, 0.375, 0.25, 0.0625 };
static const float2 offsets[TAPS] =
{
    float2(-2.0, 0.0),
    float2(-1.0, 0.0),
    float2(0.0, 0.0),
    float2(1.0, 0.0),
    float2(2.0, 0.0),
};
const float gain = 1.0;  // initialised: a compile-time constant, not a parameter
static float3 luma = float3(0.299, 0.587, 0.114);

void QuadVS(float4 position : POSITION0, float2 uv : TEXCOORD0,
            out float4 oPosition : POSITION0, out float2 oUV : TEXCOORD0)
{
    oPosition = position;
    oUV = uv;
}

float4 BlurPS(float2 uv : TEXCOORD0) : COLOR0
{
    float4 sum = 0;
    for (int i = 0; i < TAPS; i++)
    {
        sum += tex2D(sourceSampler, uv + offsets[i] * texelSize) * weights[i];
    }
    return sum * gain;
}

float4 GreyPS(float2 uv : TEXCOORD0) : COLOR0
{
    float4 sum = 0;
    [unroll] for (int i = 0; i < TAPS; ++i)
        sum += tex2D(sourceSampler, uv + offsets[i].yx * texelSize) * weights[i];
    float g = dot(sum.rgb, luma);
    return float4(g, g, g, sum.a);
}

technique Blur
{
    pass Horizontal
    {
        VertexShader = compile vs_2_0 QuadVS();
        PixelShader = compile ps_2_0 BlurPS();
    }
    pass Vertical
    {
        VertexShader = compile vs_2_0 QuadVS();
        PixelShader = compile ps_2_0 GreyPS();
    }
}
