// The pixel shader reads TEXCOORD0 as a float4; the vertex shader writes a float2.
void VS(float4 p : POSITION, out float4 oP : POSITION, out float2 oUV : TEXCOORD0)
{
    oP = p;
    oUV = p.xy;
}

float4 PS(float4 uv : TEXCOORD0) : COLOR { return uv; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
