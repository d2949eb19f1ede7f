// FX Composer / SAS annotations and string-valued states: parsed, kept in the
// manifest as annotations, never an error.
float Script : STANDARDSGLOBAL <
    string UIWidget = "none";
    string ScriptClass = "scene";
    string ScriptOrder = "postprocess";
    string ScriptOutput = "color";
    string Script = "Technique=Glow;";
> = 0.8;

texture SceneMap : RENDERCOLORTARGET <
    float2 ViewPortRatio = { 1.0, 1.0 };
    int MipLevels = 1;
    string Format = "A8R8G8B8";
    string UIWidget = "None";
>;

sampler SceneSampler = sampler_state
{
    Texture = <SceneMap>;
    MinFilter = Linear;
    MagFilter = Linear;
    AddressU = Clamp;
    AddressV = Clamp;
};

float GlowStrength <
    string UIName = "Glow " "strength";   // concatenated string literals
    float UIMin = 0.0;
    float UIMax = 2.0;
> = 1.5;

float4 GlowPS(float2 uv : TEXCOORD0) : COLOR0
{
    return tex2D(SceneSampler, uv) * GlowStrength;
}

technique Glow <
    string Script = "RenderColorTarget0=SceneMap;"
                    "ClearSetColor=ClearColor;"
                    "Clear=Color;"
                    "ScriptExternal=color;"
                    "Pass=Glow;";
>
{
    pass Glow < string Script = "RenderColorTarget0=;" "Draw=Buffer;"; >
    {
        PixelShader = compile ps_2_0 GlowPS();
    }
}
