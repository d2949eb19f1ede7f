struct VSOut
{
    float4 Position : POSITION;
    float4 Extra : BLAH0;
};

VSOut VS(float4 p : POSITION)
{
    VSOut o;
    o.Position = p;
    o.Extra = p;
    return o;
}

float4 PS() : COLOR { return 1; }

technique T { pass P { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
