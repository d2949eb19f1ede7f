// A float4x3 palette entry: GLSL ES 100 has no non-square matrices.
float4x3 bone;

float4 VS(float4 p : POSITION) : POSITION { return float4(mul(p, bone), 1); }
float4 PS() : COLOR { return 1; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
