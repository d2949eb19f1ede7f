float4 VS(float4 p : POSITION) : POSITION
{
    if (p.x > 0)
    {
        p.y = 1;
    return p;
}

float4 PS() : COLOR { return 1; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
