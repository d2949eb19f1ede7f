// The accordion-fin paper lantern: paper folded in horizontal pleats like an
// accordion blind, lit from inside by a candle.  XNA effect, Shader Model 2.0,
// the same parameters and vertex shader as the faceted lamp (lamp.fx) plus
// the fins' own.
//
// What changes against the faceted lamp:
// * The hotspot is anisotropic: light travels along the folds, so distance
//   across the lamp (perpendicular to its axis) counts less by
//   hotspotStretch, stretching the bright spot around the lamp and across
//   the fins.
// * The fin pattern shades the paper: each pleat has a side turned to the
//   flame and one turned away, a triangle wave over the pleats along v.

float4x4 world : WORLD;
float4x4 viewProjection : VIEWPROJECTION;
float3 worldLightPos;
float3 cameraPos : CAMERAPOSITION;
float lightPower;
float lightBrightness;
float4 lightColor;
float4 lampColor;
float finCount;        // pleats from the top of the lamp (v = 0) to the bottom (v = 1)
float finDepth;        // 0: flat paper, 1: the far side of each pleat is black
float hotspotStretch;  // 1: round hotspot as the faceted lamp; > 1 stretched around the lamp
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

VertexShaderOutput FinVS(VertexShaderInput input)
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

float4 FinPS(VertexShaderOutput input) : COLOR0
{
    float3 lightDelta = input.WorldPos.xyz - worldLightPos;
    // The lamp's axis in world space: its local +y through the world matrix.
    float3 axis = normalize(mul(float4(0, 1, 0, 0), world).xyz);
    // Anisotropic distance: the part across the axis is shrunk by hotspotStretch.
    float along = dot(lightDelta, axis);
    float3 across = lightDelta - along * axis;
    float stretched = length(across / hotspotStretch + along * axis);
    // Distance falloff of the hotspot, as the faceted lamp, on the stretched distance.
    float lightIntensity = 1 - saturate(pow(stretched, lightPower) * lightBrightness);
    // The pleats: 1 on the side facing the flame, 1 - finDepth on the far side.
    float pleat = abs(2 * frac(input.TexCoord.y * finCount) - 1);
    float fin = 1 - finDepth * pleat;
    float4 paper = tex2D(smp0, input.TexCoord);
    // View-dependent hotspot through the folded paper, plus the paper's own
    // glow, which the folds shade less (a quarter of the pleat contrast).
    float view = dot(input.ViewDir, normalize(lightDelta));
    float4 color = (view * lightIntensity * fin * paper * lightColor)
                 + (.5 * lampColor) * paper * (0.75 + 0.25 * fin);
    return color;
}

technique FinLamp
{
    pass P0
    {
        VertexShader = compile vs_2_0 FinVS();
        PixelShader = compile ps_2_0 FinPS();
    }
}
