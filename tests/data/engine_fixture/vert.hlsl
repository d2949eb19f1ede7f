[[vk::binding(0, 0)]] cbuffer Globals : register(b0) {
float4x4 world;
float4x4 viewProjection;
float4 tint;
float gain;
};
[[vk::binding(1, 0)]] sampler2D smp0 : register(s0);
void main([[vk::location(0)]] in float3 a_POSITION0 : POSITION0, [[vk::location(8)]] in float2 a_TEXCOORD0 : TEXCOORD0,
          [[vk::location(0)]] out float2 v_TEXCOORD0 : TEXCOORD0, [[vk::location(1)]] out float3 v_TEXCOORD1 : TEXCOORD1,
          out float4 lantern_position : SV_Position)
{
  float4 wp = mul(float4(a_POSITION0, 1), world);
  v_TEXCOORD0 = a_TEXCOORD0;
  v_TEXCOORD1 = wp.xyz;
  lantern_position = mul(wp, viewProjection);
}
