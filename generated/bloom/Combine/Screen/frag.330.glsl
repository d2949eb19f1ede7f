#version 330

layout(std140) uniform Globals
{
    float bloomThreshold;
    vec2 sampleOffsets[15];
    float sampleWeights[15];
    float bloomIntensity;
    float baseIntensity;
    float bloomSaturation;
    float baseSaturation;
} globals;

uniform sampler2D sceneSampler;
uniform sampler2D bloomSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _158 = texture(sceneSampler, v_TEXCOORD0);
    vec3 _163 = _158.xyz;
    vec3 _174 = texture(bloomSampler, v_TEXCOORD0).xyz;
    o_COLOR0 = vec4((clamp(mix(vec3(dot(_163, vec3(0.2125999927520751953125, 0.715200006961822509765625, 0.072200000286102294921875))), _163, vec3(globals.baseSaturation)) * globals.baseIntensity, vec3(0.0), vec3(1.0)) - vec3(1.0)) * (vec3(1.0) - clamp(mix(vec3(dot(_174, vec3(0.2125999927520751953125, 0.715200006961822509765625, 0.072200000286102294921875))), _174, vec3(globals.bloomSaturation)) * globals.bloomIntensity, vec3(0.0), vec3(1.0))) + vec3(1.0), _158.w);
}

