// Two samplers on s0 is fine across techniques, not inside one pass.
sampler Scene : register(s0);
sampler Overlay : register(s0);
float4 PS(float2 uv : TEXCOORD0) : COLOR0 { return tex2D(Scene, uv) + tex2D(Overlay, uv); }
technique T { pass P { PixelShader = compile ps_2_0 PS(); } }
