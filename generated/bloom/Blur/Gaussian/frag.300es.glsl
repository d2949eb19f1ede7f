#version 300 es
precision mediump float;
precision highp int;

layout(std140) uniform Globals
{
    highp float bloomThreshold;
    highp vec2 sampleOffsets[15];
    highp float sampleWeights[15];
    highp float bloomIntensity;
    highp float baseIntensity;
    highp float bloomSaturation;
    highp float baseSaturation;
} globals;

uniform highp sampler2D sourceSampler;

in highp vec2 v_TEXCOORD0;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    highp vec4 _127;
    _127 = vec4(0.0);
    for (int _126 = 0; _126 < 15; )
    {
        _127 += (texture(sourceSampler, v_TEXCOORD0 + globals.sampleOffsets[_126]) * globals.sampleWeights[_126]);
        _126++;
        continue;
    }
    o_COLOR0 = _127;
}

