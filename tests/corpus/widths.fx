// Stage interface widths: the vertex shader writes a float2 TEXCOORD0 and the
// pixel shader reads a float4.  Legal D3D9: the missing components read as 0
// and w as 1.  lantern pads with a warning (FX3022).
void NarrowVS(float4 p : POSITION, out float4 oP : POSITION, out float2 oUV : TEXCOORD0)
{
    oP = p;
    oUV = float2(0.25, 0.75);
}

float4 WidePS(float4 uv : TEXCOORD0) : COLOR0
{
    return uv;   // (0.25, 0.75, 0, 1)
}

technique Widths
{
    pass P0
    {
        VertexShader = compile vs_2_0 NarrowVS();
        PixelShader = compile ps_2_0 WidePS();
    }
}
