float4 VS(float4 p : POSITION, float4 w : PSIZE) : POSITION { return p * w; }
float4 PS() : COLOR { return 1; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
