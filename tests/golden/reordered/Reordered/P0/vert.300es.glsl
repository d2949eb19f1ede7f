#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 3) in vec4 a_COLOR0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec4 v_COLOR0;
out float v_TEXCOORD3;

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    vec4 _194 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    gl_Position = _194;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    v_TEXCOORD3 = _194.z / _194.w;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

