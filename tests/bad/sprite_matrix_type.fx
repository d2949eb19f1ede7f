// MatrixTransform is the sprite vertex shader's float4x4.
float3x3 MatrixTransform;
float4 PS(float4 c : COLOR0) : COLOR0 { return c; }
technique T { pass P { PixelShader = compile ps_2_0 PS(); } }
