// “Lantern glow” © 2026, café – written on Windows
float4 Glow = float4(1.0, 0.8, 0.4, 1.0); // résumé of the colour
float4 GlowPS(float4 color : COLOR0) : COLOR0 { return color * Glow; }
technique Glow { pass P0 { PixelShader = compile ps_2_0 GlowPS(); } }
