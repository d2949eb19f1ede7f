// The short forms: a pixel shader taking a bare TEXCOORD0 and returning a
// float4 : COLOR, a vertex shader returning only its position, and a vertex
// shader with scalar and vector parameters.
float2 scroll = float2(0.1, 0.0);
texture image;
sampler imageSampler = sampler_state { Texture = <image>; };

float4 QuadVS(float4 position : POSITION) : POSITION
{
    return position;
}

void UvVS(float4 position : POSITION, float2 uv : TEXCOORD0,
          out float4 oPosition : POSITION, out float2 oUV : TEXCOORD0)
{
    oPosition = position;
    oUV = uv + scroll;
}

float4 PS(float2 uv : TEXCOORD0) : COLOR
{
    return tex2D(imageSampler, uv);
}

float4 SolidPS() : COLOR
{
    return float4(scroll, 0, 1);
}

float GreyPS(float2 uv : TEXCOORD0) : COLOR0
{
    return dot(tex2D(imageSampler, uv).rgb, float3(0.3, 0.59, 0.11));
}

technique Textured
{
    pass P0
    {
        VertexShader = compile vs_2_0 UvVS();
        PixelShader = compile ps_2_0 PS();
    }
}

technique Solid
{
    pass P0
    {
        VertexShader = compile vs_2_0 QuadVS();
        PixelShader = compile ps_2_0 SolidPS();
    }
}

technique Grey
{
    pass P0
    {
        VertexShader = compile vs_2_0 UvVS();
        PixelShader = compile ps_2_0 GreyPS();
    }
}
