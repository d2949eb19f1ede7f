#version 330
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

layout(binding = 0, std140) uniform Globals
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

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _134 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    gl_Position = _134;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = exp((-globals.fogDensity) * _134.z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

