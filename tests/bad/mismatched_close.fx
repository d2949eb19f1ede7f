float4 VS(float4 p : POSITION) : POSITION
{
    return (p.x + 1]);
}
