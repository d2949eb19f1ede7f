// Entry points that return through out parameters, position included, and a
// pixel shader whose colour is an out parameter too.
float4x4 worldViewProj : WORLDVIEWPROJECTION;
float4 tint = float4(1, 1, 1, 1);

void OutVS(in float4 position : POSITION0,
           in float3 normal : NORMAL0,
           out float4 clip : POSITION,
           out float3 oNormal : TEXCOORD0,
           out float4 oColor : COLOR0)
{
    clip = mul(position, worldViewProj);
    oNormal = normal;
    oColor = float4(normal * 0.5 + 0.5, 1);
}

void OutPS(float3 normal : TEXCOORD0, float4 color : COLOR0, out float4 result : COLOR0)
{
    result = color * tint * saturate(normal.z);
}

technique OutParams
{
    pass P0
    {
        VertexShader = compile vs_2_0 OutVS();
        PixelShader = compile ps_2_0 OutPS();
    }
}
