// Effect-layer keywords in the case other writers use (TECHNIQUE, Pass,
// VertexShader = COMPILE ...), sampler states in odd case, and the file
// suffix spelled .Fx.
float4x4 WorldViewProj : WorldViewProjection;
Texture DiffuseTexture;
Sampler DiffuseSampler = Sampler_State
{
    TEXTURE = <DiffuseTexture>;
    minfilter = LINEAR;
    MAGFILTER = linear;
    AddressU = CLAMP;
    addressV = clamp;
};

struct VS_OUTPUT
{
    float4 Position : POSITION;
    float2 TexCoord : TexCoord0;
};

VS_OUTPUT CaseVS(float4 Position : Position, float2 TexCoord : texcoord)
{
    VS_OUTPUT Out;
    Out.Position = mul(Position, WorldViewProj);
    Out.TexCoord = TexCoord;
    return Out;
}

float4 CasePS(VS_OUTPUT In) : Color
{
    return tex2D(DiffuseSampler, In.TexCoord);
}

Technique Upper
{
    Pass First
    {
        VertexShader = COMPILE vs_2_0 CaseVS();
        PixelShader = Compile PS_2_0 CasePS();
    }
}

TECHNIQUE lower
{
    PASS second
    {
        vertexshader = compile VS_2_0 CaseVS();
        pixelshader = compile ps_2_0 CasePS();
    }
}
