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

uniform highp sampler2D sceneSampler;

in highp vec2 v_TEXCOORD0;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    o_COLOR0 = clamp((texture(sceneSampler, v_TEXCOORD0) - vec4(globals.bloomThreshold)) / vec4(1.0 - globals.bloomThreshold), vec4(0.0), vec4(1.0));
}

