// Constructs glslang 12 cannot take as written, rewritten in the unit
// (toolchain/translate/rewrite.py, toolchain/translate/names.py).
float4x4 View;
float4x4 Bones[4];
float4 LightColor = float4(1.0, 0.9, 0.8, 1.0);

struct SkinIn
{
    float4 Position : POSITION0;
    float4 Indices : BLENDINDICES0;   // floats, as D3D9 skinning streams them
};

struct SkinOut
{
    float4 Position : POSITION0;
    float3 Eye : TEXCOORD0;
};

SkinOut SkinVS(SkinIn input)
{
    SkinOut o;
    float4 p = mul(input.Position, Bones[input.Indices.x]);   // a float array index
    o.Position = p;
    // Scattered matrix swizzles: the camera position and the view's third column,
    // 0-based and 1-based, negated too (glslang crashes on that one).
    o.Eye = View._m30_m31_m32 - (-View._41_42_43) * 0.5 + View._m02_m12_m22;
    return o;
}

// A function named main: the unit's entry point is called main too.
float4 main(float3 eye : TEXCOORD0) : COLOR0
{
    return float4(saturate(eye), 1.0) * LightColor;
}

technique Skinned
{
    pass P0
    {
        VertexShader = compile vs_2_0 SkinVS();
        PixelShader = compile ps_2_0 main();
    }
}
