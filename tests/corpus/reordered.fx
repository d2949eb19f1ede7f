// The pixel shader's input struct declares its fields in another order than
// the vertex shader's output struct (and leaves one out): the varyings must
// still meet by semantic, not by declaration order.
float4x4 worldViewProj : WORLDVIEWPROJECTION;

struct VertexOutput
{
    float4 Position : POSITION0;
    float2 UV : TEXCOORD0;
    float3 Normal : TEXCOORD1;
    float4 Tint : COLOR0;
    float Depth : TEXCOORD3;
};

struct PixelInput
{
    float Depth : TEXCOORD3;
    float4 Tint : COLOR0;
    float3 Normal : TEXCOORD1;
    float2 UV : TEXCOORD0;
};

VertexOutput ReorderVS(float4 position : POSITION0, float3 normal : NORMAL0,
                       float2 uv : TEXCOORD0, float4 color : COLOR0)
{
    VertexOutput output;
    output.Position = mul(position, worldViewProj);
    output.UV = uv;
    output.Normal = normal;
    output.Tint = color;
    output.Depth = output.Position.z / output.Position.w;
    return output;
}

float4 ReorderPS(PixelInput input) : COLOR0
{
    return float4(input.UV, input.Normal.z, input.Depth) * input.Tint;
}

technique Reordered
{
    pass P0
    {
        VertexShader = compile vs_2_0 ReorderVS();
        PixelShader = compile ps_2_0 ReorderPS();
    }
}
