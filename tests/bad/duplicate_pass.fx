// Two passes named P (the second anonymous pass is named pass1 by position,
// which a named pass already uses).
float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR { return 1; }

technique T
{
    pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
    pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
}

technique U
{
    pass pass1 { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
    pass { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
}
