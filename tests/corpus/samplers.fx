// Every sampler_state form lantern accepts, and cube maps.

float4x4 worldViewProj : WORLDVIEWPROJECTION;
float3 eyePosition;

texture diffuseMap <string ResourceName = "diffuse.png";>;
texture2D detailMap;
texture normalMap;
textureCUBE environmentMap <string ResourceType = "CUBE";>;
texture lookupMap;

// Texture = <T>, per-filter states, wrap/mirror addressing.
sampler2D diffuseSampler = sampler_state
{
    Texture = <diffuseMap>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Point;
    AddressU = Wrap;
    AddressV = Mirror;
};

// Texture = (T), the combined Filter state, border addressing and colour,
// anisotropy and mip controls; an explicit register in the initialiser form.
sampler2D detailSampler : register(s2) = sampler_state
{
    Texture = (detailMap);
    Filter = MIN_MAG_MIP_LINEAR;
    AddressU = Border;
    AddressV = Border;
    AddressW = Clamp;
    BorderColor = float4(1.0, 0.0, 1.0, 1.0);
    MaxAnisotropy = 4;
    MipLODBias = -0.5;
    MaxMipLevel = 2;
};

// The block form, with an explicit register.
sampler normalSampler : register(s0)
{
    Texture = <normalMap>;
    MinFilter = Anisotropic;
    MagFilter = Point;
    MipFilter = Linear;
    AddressU = Clamp;
    AddressV = Clamp;
    BorderColor = 0xFF102030;
    MaxAnisotropy = 8;
};

// A cube map, addressed in all three dimensions.
samplerCUBE environmentSampler = sampler_state
{
    Texture = <environmentMap>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = None;
    AddressU = Clamp;
    AddressV = Clamp;
    AddressW = Clamp;
};

// Plain `sampler` whose dimension comes from the lookup functions that use it.
sampler lookupSampler = sampler_state
{
    texture = <lookupMap>;
    filter = MIN_MAG_MIP_POINT;
    addressu = MIRRORONCE;
    addressv = WRAP;
};

struct VSIn
{
    float4 Position : POSITION;
    float3 Normal : NORMAL;
    float2 UV : TEXCOORD0;
};

struct VSOut
{
    float4 Position : POSITION;
    float2 UV : TEXCOORD0;
    float3 Normal : TEXCOORD1;
    float3 View : TEXCOORD2;
};

VSOut MainVS(VSIn input)
{
    VSOut output;
    output.Position = mul(input.Position, worldViewProj);
    output.UV = input.UV;
    output.Normal = input.Normal;
    output.View = input.Position.xyz - eyePosition;
    return output;
}

float4 MainPS(VSOut input) : COLOR0
{
    float4 diffuse = tex2D(diffuseSampler, input.UV);
    float4 detail = tex2D(detailSampler, input.UV * 8.0);
    float3 normal = normalize(input.Normal + tex2D(normalSampler, input.UV).xyz * 2.0 - 1.0);
    float3 reflected = reflect(normalize(input.View), normal);
    float4 environment = texCUBE(environmentSampler, reflected);
    float4 lookup = tex2D(lookupSampler, float2(diffuse.r, 0.5));
    return diffuse * detail + environment * 0.25 + lookup * 0.1;
}

technique Sampled
{
    pass P0
    {
        VertexShader = compile vs_2_0 MainVS();
        PixelShader = compile ps_2_0 MainPS();
    }
}
