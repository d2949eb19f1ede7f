struct VSOut
{
    float4 Position : POSITION;
    float2 UV : TEXCOORD0;
};

VSOut WriterVS(float4 p : POSITION, float2 uv : TEXCOORD0)
{
    VSOut o;
    o.Position = p;
    o.UV = uv;
    return o;
}

float4 ReaderPS(float2 uv : TEXCOORD0, float3 normal : TEXCOORD3) : COLOR
{
    return float4(uv, normal.xy);
}

technique T { pass P { VertexShader = compile vs_2_0 WriterVS(); PixelShader = compile ps_2_0 ReaderPS(); } }
