float4 VS(float4 p : POSITION) : SV_Position { return p; }
float4 PS() : SV_Target { return 1; }

technique10 T
{
    pass P
    {
        SetVertexShader(CompileShader(vs_4_0, VS()));
    }
}
