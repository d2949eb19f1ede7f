float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR0X { return 1; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
