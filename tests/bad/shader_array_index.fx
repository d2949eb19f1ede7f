// A shader array indexed past its end.
float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR { return 1; }
VertexShader Shaders[2] = { compile vs_2_0 VS(), compile vs_2_0 VS() };
technique T { pass P { VertexShader = (Shaders[2]); PixelShader = compile ps_2_0 PS(); } }
