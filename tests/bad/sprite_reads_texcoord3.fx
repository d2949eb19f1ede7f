// A PS-only pass gets the sprite vertex shader, which writes COLOR0 and TEXCOORD0.
sampler TextureSampler : register(s0);
float4 PS(float2 uv : TEXCOORD0, float4 extra : TEXCOORD3) : COLOR0
{
    return tex2D(TextureSampler, uv) * extra;
}
technique T { pass P { PixelShader = compile ps_2_0 PS(); } }
