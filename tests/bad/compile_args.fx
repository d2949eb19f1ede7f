float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS(uniform float gain) : COLOR { return gain; }

technique T
{
    pass TooMany
    {
        VertexShader = compile vs_2_0 VS(1.0);
        PixelShader = compile ps_2_0 PS(1.0, 2.0);
    }
    pass TooFew
    {
        VertexShader = compile vs_2_0 VS();
        PixelShader = compile ps_2_0 PS();
    }
}
