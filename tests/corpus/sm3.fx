// Shader Model 3: vs_3_0 / ps_3_0 with a loop bounded by an int parameter, a
// texture lookup in the vertex shader (tex2Dlod), explicit-LOD and biased
// lookups in the pixel shader, and ddx/ddy.
float4x4 worldViewProj : WORLDVIEWPROJECTION;
float4 lightPositions[4];
float4 lightColors[4];
int lightCount = 2;
float heightScale = 0.1;
texture heightMap;
sampler2D heightSampler = sampler_state
{
    Texture = <heightMap>;
    MinFilter = Point;
    MagFilter = Point;
    MipFilter = None;
};

struct VSOut
{
    float4 Position : POSITION0;
    float3 World : TEXCOORD0;
    float3 Normal : TEXCOORD1;
    float2 UV : TEXCOORD2;
};

VSOut DisplaceVS(float4 position : POSITION0, float3 normal : NORMAL0, float2 uv : TEXCOORD0)
{
    VSOut output;
    float height = tex2Dlod(heightSampler, float4(uv, 0, 0)).r;
    float4 displaced = position + float4(normal * height * heightScale, 0);
    output.Position = mul(displaced, worldViewProj);
    output.World = displaced.xyz;
    output.Normal = normal;
    output.UV = uv;
    return output;
}

float4 ManyLightsPS(VSOut input) : COLOR0
{
    float3 n = normalize(input.Normal);
    float4 sum = float4(0, 0, 0, 1);
    for (int i = 0; i < lightCount; i++)
    {
        float3 toLight = lightPositions[i].xyz - input.World;
        float falloff = 1.0 / (1.0 + dot(toLight, toLight));
        sum.rgb += lightColors[i].rgb * saturate(dot(n, normalize(toLight))) * falloff;
    }
    float2 slope = float2(ddx(input.UV.x), ddy(input.UV.y));
    sum.rgb += tex2Dbias(heightSampler, float4(input.UV, 0, 1)).rgb * length(slope);
    sum.rgb += tex2Dlod(heightSampler, float4(input.UV, 0, 2)).rgb * 0.1;
    return sum;
}

technique SM3
{
    pass P0
    {
        VertexShader = compile vs_3_0 DisplaceVS();
        PixelShader = compile ps_3_0 ManyLightsPS();
    }
}
