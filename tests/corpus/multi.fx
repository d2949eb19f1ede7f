// Several techniques and passes, anonymous techniques and passes, annotations
// on parameters, techniques and passes, and render states.

float4x4 worldViewProj : WORLDVIEWPROJECTION <string UIName = "World View Projection";>;
float4 tint <string UIName = "Tint"; string UIWidget = "Color";> = float4(1, 0.5, 0.25, 1);
float glow <float UIMin = 0.0; float UIMax = 4.0; float UIStep = 0.1;> = 1.5;
int passCount <string Hidden = "yes";> = 2;

struct VSIn
{
    float4 Position : POSITION0;
    float2 UV : TEXCOORD0;
};

struct VSOut
{
    float4 Position : POSITION0;
    float2 UV : TEXCOORD0;
};

VSOut MainVS(VSIn input)
{
    VSOut output;
    output.Position = mul(input.Position, worldViewProj);
    output.UV = input.UV;
    return output;
}

float4 FlatPS(VSOut input) : COLOR0
{
    return tint;
}

float4 GlowPS(VSOut input) : COLOR0
{
    return float4(tint.rgb * glow * input.UV.x, tint.a);
}

technique Standard <string Category = "Lit"; int Version = 2;>
{
    pass Base <string Mode = "Opaque";>
    {
        ZEnable = true;
        ZWriteEnable = true;
        CullMode = CCW;
        VertexShader = compile vs_2_0 MainVS();
        PixelShader = compile ps_2_0 FlatPS();
    }
    pass Glow <float Weight = 0.5;>
    {
        AlphaBlendEnable = true;
        SrcBlend = One;
        DestBlend = One;
        ZWriteEnable = false;
        VertexShader = compile vs_2_0 MainVS();
        PixelShader = compile ps_2_0 GlowPS();
    }
}

technique
{
    pass
    {
        VertexShader = compile vs_2_0 MainVS();
        PixelShader = compile ps_2_0 FlatPS();
    }
    pass
    {
        VertexShader = compile vs_2_0 MainVS();
        PixelShader = compile ps_2_0 GlowPS();
    }
}

technique GlowOnly
{
    pass <string Note = "anonymous pass with annotations";>
    {
        VertexShader = compile vs_2_0 MainVS();
        PixelShader = compile ps_2_0 GlowPS();
    }
}
