// Matrices across stages.  A float4x4 vertex input takes four consecutive
// registers, one row each (hardware instancing: the per-instance transform
// arrives as TEXCOORD1..4); a float3x3 varying spans TEXCOORD3..5.
float4x4 ViewProjection;

struct InstanceInput
{
    float4 Position : POSITION0;
    float4x4 Instance : TEXCOORD1;   // rows in TEXCOORD1, 2, 3, 4
};

struct VSOut
{
    float4 Position : POSITION0;
    float3x3 Basis : TEXCOORD3;      // rows in TEXCOORD3, 4, 5
    float2 UV : TEXCOORD0;
};

VSOut InstancedVS(InstanceInput input)
{
    VSOut o;
    float4 world = mul(input.Position, input.Instance);
    o.Position = mul(world, ViewProjection);
    o.Basis = (float3x3)input.Instance;
    o.UV = input.Position.xy;
    return o;
}

float4 BasisPS(float3x3 basis : TEXCOORD3, float2 uv : TEXCOORD0) : COLOR0
{
    // Elements off the diagonal: rows taken for columns would change the colour.
    return float4(basis[0].y, basis[1].x, basis[2].y, 1.0);
}

technique Instanced
{
    pass P0
    {
        VertexShader = compile vs_3_0 InstancedVS();
        PixelShader = compile ps_3_0 BasisPS();
    }
}
