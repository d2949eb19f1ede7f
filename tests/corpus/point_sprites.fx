// Point sprites: a PSIZE output is the point size (gl_PointSize, SPIR-V PointSize).
float4x4 WorldViewProjection;
float PointScale = 8.0;

struct PointOut
{
    float4 Position : POSITION0;
    float Size : PSIZE0;
    float4 Color : COLOR0;
};

PointOut PointVS(float4 p : POSITION0, float4 c : COLOR0)
{
    PointOut o;
    o.Position = mul(p, WorldViewProjection);
    o.Size = PointScale * c.a;
    o.Color = c;
    return o;
}

float4 PointPS(float4 c : COLOR0) : COLOR0 { return c; }

technique Points
{
    pass P0
    {
        VertexShader = compile vs_2_0 PointVS();
        PixelShader = compile ps_2_0 PointPS();
    }
}
