// Struct-typed parameters, arrays of structs, shared/uniform/extern modifiers and
// static const arrays with initialisers.
struct Light
{
    float3 Position;
    float Radius;
    float4 Color;
};

shared Light Lights[2];
extern uniform Light Key;
uniform float Ambient = 0.1;
static const float Weights[3] = { 0.25, 0.5, 0.25 };
static const float3 Offsets[] = { float3(0, 0, 0), float3(1, 0, 0) };   // sized by its items

float4 LightsPS(float2 uv : TEXCOORD0) : COLOR0
{
    float4 c = Key.Color * Key.Radius + Ambient;
    for (int i = 0; i < 2; i++)
    {
        c += Lights[i].Color * Weights[i + 1] * (Lights[i].Radius + Offsets[i].x);
    }
    return c;
}

technique Lit { pass P0 { PixelShader = compile ps_2_0 LightsPS(); } }
