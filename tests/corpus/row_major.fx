// row_major and column_major matrix parameters, a matrix array (skinning
// palette), float3x3 and the matrix<> / vector<> template spellings.
// (Non-square matrices such as float4x3 have no GLSL ES 100 equivalent.)
row_major float4x4 worldViewProj : WORLDVIEWPROJECTION;
column_major float4x4 world : WORLD;
row_major float4x4 bones[4];
float3x3 normalMatrix;
matrix<float, 4, 4> viewMatrix;
vector<float, 4> lightDir = float4(0, 0, 1, 0);

struct VSIn
{
    float4 Position : POSITION0;
    float3 Normal : NORMAL0;
    float4 Weights : BLENDWEIGHT0;
    float4 Indices : BLENDINDICES0;
};

struct VSOut
{
    float4 Position : POSITION0;
    float3 Normal : TEXCOORD0;
    float4 View : TEXCOORD1;
};

VSOut SkinVS(VSIn input)
{
    VSOut output;
    float3 skinned = 0;
    for (int i = 0; i < 4; i++)
    {
        skinned += mul(input.Position, bones[(int)input.Indices[i]]).xyz * input.Weights[i];
    }
    float4 p = float4(skinned, 1);
    output.Position = mul(p, worldViewProj);
    output.Normal = mul(input.Normal, normalMatrix);
    output.View = mul(mul(p, world), viewMatrix);
    return output;
}

float4 SkinPS(VSOut input) : COLOR0
{
    return float4(saturate(dot(normalize(input.Normal), lightDir.xyz)).xxx, 1) + input.View * 0.001;
}

technique Skinned
{
    pass P0
    {
        VertexShader = compile vs_2_0 SkinVS();
        PixelShader = compile ps_2_0 SkinPS();
    }
}
