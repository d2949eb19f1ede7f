// Profiles from SM1 to SM3 and MonoGame's feature-level-9 profiles, macros and
// #if inside technique and pass blocks, capitalised keywords, anonymous passes.
#define PS_PROFILE ps_2_b
float4x4 WorldViewProj;

float4 VS(float4 p : POSITION0) : POSITION0 { return mul(p, WorldViewProj); }
float4 VS4(float4 p : POSITION0) : SV_POSITION { return mul(p, WorldViewProj); }
float4 PS() : COLOR0 { return float4(0.5, 0.25, 1.0, 1.0); }
float4 PS4() : SV_TARGET { return float4(0.25, 0.5, 1.0, 1.0); }

Technique SM1
{
    Pass
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_1_4 PS();
    }
}

technique SM2x
{
#if defined(PS_PROFILE)
    pass A { VertexShader = compile vs_2_0 VS(); PixelShader = compile PS_PROFILE PS(); }
#else
    pass A { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
#endif
    pass B
    {
#ifdef __LANTERN__
        VertexShader = compile vs_2_0 VS();
#endif
        PixelShader = compile ps_2_a PS();
    }
}

technique Level9
{
    pass P0
    {
        VertexShader = compile vs_4_0_level_9_1 VS4();
        PixelShader = compile ps_4_0_level_9_3 PS4();
    }
}
