// Pixel-shader-only passes: SpriteBatch effects keep SpriteBatch's vertex shader,
// so lantern gives them its built-in sprite vertex shader (frontend/builtins.py).
sampler TextureSampler : register(s0);

float4 Tint = float4(1.0, 0.5, 0.25, 1.0);

// Reads COLOR0 and TEXCOORD0 as plain parameters.
float4 TintPS(float4 color : COLOR0, float2 uv : TEXCOORD0) : COLOR0
{
    return tex2D(TextureSampler, uv) * color * Tint;
}

// Reads only the vertex colour: the built-in shader then writes only COLOR0.
float4 ColourPS(float4 color : COLOR0) : COLOR0
{
    return color * Tint;
}

struct SpriteInput
{
    float4 Color : COLOR0;
    float2 TexCoord : TEXCOORD0;
};

// A struct input, and ps_3_0 (the built-in shader is then vs_3_0).
float4 GreyPS(SpriteInput input) : COLOR0
{
    float4 c = tex2D(TextureSampler, input.TexCoord) * input.Color;
    float grey = dot(c.rgb, float3(0.299, 0.587, 0.114));
    return float4(grey, grey, grey, c.a);
}

// SpriteBatch's own vertex shader, written out as XNA samples do: inout parameters.
float4x4 MatrixTransform;

void SpriteVS(inout float4 color : COLOR0, inout float2 texCoord : TEXCOORD0,
              inout float4 position : POSITION0)
{
    position = mul(position, MatrixTransform);
}

technique Tinted { pass P0 { PixelShader = compile ps_2_0 TintPS(); } }
technique Colour { pass P0 { PixelShader = compile ps_2_0 ColourPS(); } }
technique Grey { pass P0 { PixelShader = compile ps_3_0 GreyPS(); } }
technique Written
{
    pass P0
    {
        VertexShader = compile vs_2_0 SpriteVS();
        PixelShader = compile ps_2_0 ColourPS();
    }
}
