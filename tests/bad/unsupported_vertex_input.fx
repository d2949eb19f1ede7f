// PSIZE is a D3D9 vertex input usage (it gets a free location); BLAH is no usage at all.
float4 VS(float4 p : POSITION, float4 w : PSIZE, float4 q : BLAH) : POSITION { return p * w * q; }
float4 PS() : COLOR { return 1; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
