// Explicit constant (c) and sampler (s) registers, including the
// profile-qualified forms register(vs, c6) and register(ps, s1).  Sampler
// registers decide the bindings; c registers are recorded in the manifest,
// while the uniform block keeps declaration order at std140 offsets.

float4x4 worldViewProj : WORLDVIEWPROJECTION : register(c0);
float4 fogColor : register(c4);
float fogDensity : register( c5 );
float4 ambient : register(vs, c6);
float4 unregistered;

texture baseTexture;
texture maskTexture;

sampler baseSampler : register(s3) = sampler_state
{
    Texture = <baseTexture>;
    MinFilter = Point;
    MagFilter = Point;
};

sampler2D maskSampler : register(ps, s1) = sampler_state
{
    Texture = <maskTexture>;
};

sampler2D freeSampler = sampler_state
{
    Texture = <baseTexture>;
    AddressU = Clamp;
};

void FogVS(float4 position : POSITION0,
           float2 uv : TEXCOORD0,
           out float4 oPosition : POSITION0,
           out float2 oUV : TEXCOORD0,
           out float oFog : TEXCOORD1)
{
    oPosition = mul(position, worldViewProj);
    oUV = uv;
    oFog = exp(-fogDensity * oPosition.z);
}

float4 FogPS(float2 uv : TEXCOORD0, float fog : TEXCOORD1) : COLOR0
{
    float4 base = tex2D(baseSampler, uv) * tex2D(maskSampler, uv).a + tex2D(freeSampler, uv) * ambient;
    return lerp(fogColor, base + unregistered, saturate(fog));
}

technique Fogged
{
    pass P0
    {
        VertexShader = compile vs_2_0 FogVS();
        PixelShader = compile ps_2_0 FogPS();
    }
}
