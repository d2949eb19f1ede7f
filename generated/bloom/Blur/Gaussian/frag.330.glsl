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

uniform sampler2D sourceSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _127;
    _127 = vec4(0.0);
    for (int _126 = 0; _126 < 15; )
    {
        _127 += (texture(sourceSampler, v_TEXCOORD0 + globals.sampleOffsets[_126]) * globals.sampleWeights[_126]);
        _126++;
        continue;
    }
    o_COLOR0 = _127;
}

