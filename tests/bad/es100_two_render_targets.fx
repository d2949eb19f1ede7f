// Two render targets: GLSL ES 100 has one.
float4 VS(float4 p : POSITION) : POSITION { return p; }

struct PSOut
{
    float4 Color : COLOR0;
    float4 Glow : COLOR1;
};

PSOut PS()
{
    PSOut o;
    o.Color = 1;
    o.Glow = 0.5;
    return o;
}

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
