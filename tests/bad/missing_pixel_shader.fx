float4 VS(float4 p : POSITION) : POSITION { return p; }

technique T
{
    pass P
    {
        VertexShader = compile vs_2_0 VS();
        ZEnable = true;
    }
}
