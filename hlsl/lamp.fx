// The faceted paper lantern (chochin / toro nagashi lamp), lit from inside by a candle.
// XNA 4.0 effect, Shader Model 2.0.  This file is the source of truth: every
// shader in generated/ is produced from it by `lantern build`.

float4x4 world : WORLD;
float4x4 viewProjection : VIEWPROJECTION;
float3 worldLightPos;               // the candle, in world space
float3 cameraPos : CAMERAPOSITION;
float lightPower;                   // how fast the hotspot falls off with distance
float lightBrightness;              // scales the falloff: larger = smaller hotspot
float4 lightColor;                  // the candle flame
float4 lampColor;                   // the paper's own tint
texture paperTexture;

sampler smp0 = sampler_state
{
    Texture = <paperTexture>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = None;
    AddressU = Wrap;
    AddressV = Wrap;
};

struct VertexShaderInput
{
    float3 Pos : POSITION0;
    float2 TexCoord : TEXCOORD0;
};

struct VertexShaderOutput
{
    float4 Position : POSITION0;
    float2 TexCoord : TEXCOORD0;
    float4 WorldPos : TEXCOORD1;
    float3 ViewDir : TEXCOORD2;
};

VertexShaderOutput LampVS(VertexShaderInput input)
{
    VertexShaderOutput output;
    float4 worldPos = mul(float4(input.Pos, 1), world);
    worldPos = worldPos / worldPos.w;
    output.WorldPos = worldPos;
    output.TexCoord = input.TexCoord;
    output.ViewDir = normalize(cameraPos - worldPos.xyz);
    output.Position = mul(worldPos, viewProjection);
    return output;
}

float4 LampPS(VertexShaderOutput input) : COLOR0
{
    float3 lightDelta = input.WorldPos.xyz - worldLightPos;
    // Distance falloff of the candle's hotspot: 1 near the flame, 0 once
    // pow(distance, lightPower) * lightBrightness reaches 1.
    float lightIntensity = 1 - (saturate(pow(length(lightDelta), lightPower) * lightBrightness));
    float3 worldLightDir = normalize(lightDelta);
    float4 paper = tex2D(smp0, input.TexCoord);
    // View-dependent hotspot: brightest where the flame is behind the paper
    // as seen from the eye (dot of view direction and light direction),
    // plus the paper's own glow: half the lamp colour, through the paper.
    float4 color = (dot(input.ViewDir, worldLightDir) * lightIntensity * paper * lightColor) + (.5 * lampColor) * paper;
    return color;
}

technique Lamp
{
    pass P0
    {
        VertexShader = compile vs_2_0 LampVS();
        PixelShader = compile ps_2_0 LampPS();
    }
}

// Light picked up from the scene: the paper also glows, subtly, with the
// colour of one other light (moonlight, say).  Off by default, and only the
// LampSceneLight technique adds it: technique Lamp above stays exactly the
// seed's equation.
float4 sceneLightColor = float4(0, 0, 0, 0);
float3 sceneLightDir = float3(0, -1, 0);    // the direction the scene light travels, world space

float4 LampSceneLightPS(VertexShaderOutput input) : COLOR0
{
    float4 paper = tex2D(smp0, input.TexCoord);
    // Translucent paper is lit from any side, most where the light passes
    // through it towards the eye.
    float through = 0.5 + 0.5 * dot(normalize(input.ViewDir), normalize(sceneLightDir));
    return LampPS(input) + float4(sceneLightColor.rgb * paper.rgb * through, 0);
}

technique LampSceneLight
{
    pass P0
    {
        VertexShader = compile vs_2_0 LampVS();
        PixelShader = compile ps_2_0 LampSceneLightPS();
    }
}
