float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR { return 1; }

technique T
{
    pass P
    {
        VertexShader = compile vs_4_0 VS();
        PixelShader = compile ps_5_0 PS();
    }
}
