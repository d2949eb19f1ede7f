// COLOR0 and COLOR1 varyings (vs_2_0 clamps them, vs_3_0 does not), COLOR
// vertex inputs, FOG, and a pixel shader writing depth as well as colour.
float4x4 worldViewProj : WORLDVIEWPROJECTION;
float4 specularColor = float4(1, 1, 1, 1);

struct VSIn
{
    float4 Position : POSITION0;
    float4 Diffuse : COLOR0;
    float4 Specular : COLOR1;
};

struct VSOut
{
    float4 Position : POSITION0;
    float4 Diffuse : COLOR0;
    float4 Specular : COLOR1;
    float Fog : FOG;
};

VSOut ColorVS(VSIn input)
{
    VSOut output;
    output.Position = mul(input.Position, worldViewProj);
    output.Diffuse = input.Diffuse * 2.0;
    output.Specular = input.Specular * specularColor;
    output.Fog = saturate(output.Position.z / 100.0);
    return output;
}

struct PSOut
{
    float4 Color : COLOR0;
    float Depth : DEPTH;
};

PSOut ColorPS(float4 diffuse : COLOR0, float4 specular : COLOR1, float fog : FOG)
{
    PSOut output;
    output.Color = lerp(diffuse + specular, float4(0.5, 0.5, 0.5, 1), fog);
    output.Depth = fog;
    return output;
}

float4 DiffusePS(float4 diffuse : COLOR0) : COLOR0
{
    return diffuse;
}

technique SM2
{
    pass P0
    {
        VertexShader = compile vs_2_0 ColorVS();
        PixelShader = compile ps_2_0 ColorPS();
    }
}

technique SM3
{
    pass P0
    {
        VertexShader = compile vs_3_0 ColorVS();
        PixelShader = compile ps_3_0 DiffusePS();
    }
}
