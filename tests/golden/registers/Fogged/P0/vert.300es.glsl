#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 fogColor;
    float fogDensity;
    vec4 ambient;
    vec4 unregistered;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out float v_TEXCOORD1;

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    vec4 _134 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    gl_Position = _134;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = exp((-globals.fogDensity) * _134.z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

