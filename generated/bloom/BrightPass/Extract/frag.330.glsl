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

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = clamp((texture(sceneSampler, v_TEXCOORD0) - vec4(globals.bloomThreshold)) / vec4(1.0 - globals.bloomThreshold), vec4(0.0), vec4(1.0));
}

