// Registers shared between techniques: legal, as fxc compiles each pass on its own.
// Only two samplers that one pass uses on one register are an error.
sampler SceneSampler : register(s0);
sampler MaskSampler : register(s1);
sampler OverlaySampler : register(s0);   // s0 again: no pass uses it with SceneSampler

float Strength : register(c0) = 0.5;
float Fade : register(c0) = 0.25;        // c0 again: another technique's constant

float4 MaskPS(float2 uv : TEXCOORD0) : COLOR0
{
    return tex2D(SceneSampler, uv) * tex2D(MaskSampler, uv).r * Strength;
}

float4 OverlayPS(float2 uv : TEXCOORD0) : COLOR0
{
    return tex2D(OverlaySampler, uv) * Fade;
}

technique Mask { pass P0 { PixelShader = compile ps_2_0 MaskPS(); } }
technique Overlay { pass P0 { PixelShader = compile ps_2_0 OverlayPS(); } }
