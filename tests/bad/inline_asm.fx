// A pass whose pixel shader is inline SM1 assembly.
float4 VS(float4 p : POSITION) : POSITION { return p; }

technique Legacy
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = asm
        {
            ps_1_1
            mov r0, v0
        };
    }
}
