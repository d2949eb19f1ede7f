void Halve(inout float4 c) { c *= 0.5; }
float4 PS(float2 uv : TEXCOORD0) : COLOR0
{
    float4 c = 1;
    Halve(c);
    Halve(0.25);
    return c;
}
technique T { pass P { PixelShader = compile ps_2_0 PS(); } }
