[[vk::binding(0, 0)]] cbuffer Globals : register(b0) {
float4x4 world;
float4x4 viewProjection;
float4 tint;
float gain;
};
[[vk::binding(1, 0)]] sampler2D smp0 : register(s0);
void main([[vk::location(0)]] in float2 v_TEXCOORD0 : TEXCOORD0, [[vk::location(1)]] in float3 v_TEXCOORD1 : TEXCOORD1,
          out float4 o_COLOR0 : SV_Target0)
{
  o_COLOR0 = tex2D(smp0, v_TEXCOORD0) * tint * gain + float4(frac(v_TEXCOORD1) * 0.0, 0);
}
