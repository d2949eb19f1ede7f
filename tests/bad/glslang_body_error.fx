float4 tint;

float4 VS(float4 p : POSITION) : POSITION
{
    return p;
}

float4 PS() : COLOR
{
    float4 c = tint;
    c.rgb *= brightness;
    return c;
}

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
