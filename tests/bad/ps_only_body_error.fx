// A syntax error inside the body of a PS-only effect's pixel shader.
sampler TextureSampler : register(s0);
float4 PS(float2 uv : TEXCOORD0) : COLOR0
{
    float4 c = tex2D(TextureSampler, uv)
    return c;
}
technique T { pass P { PixelShader = compile ps_2_0 PS(); } }
