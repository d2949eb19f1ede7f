// A parameter declaration without its ';'.
float4x4 worldViewProj : WORLDVIEWPROJECTION
float4 tint;

float4 VS(float4 p : POSITION) : POSITION { return mul(p, worldViewProj); }
float4 PS() : COLOR { return tint; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
